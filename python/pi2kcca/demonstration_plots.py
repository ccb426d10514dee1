"""The figure of several demonstrations (matplotlib; drawn by ``plots.draw_figures``):
per joint each demonstration, their mean ± one standard deviation, and the movement of
the DMP fitted to all of them."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def demonstration_spread(demonstration: dict[str, np.ndarray]) -> tuple[plt.Figure, str, str]:
    """(figure, title, caption) of a results folder's several demonstrations."""
    time, demos = demonstration["time"], demonstration["demonstrations"]
    mean, spread = demonstration["position"], demonstration["spread"]
    dofs = mean.shape[1]
    fig, axes = plt.subplots(dofs, 1, figsize=(7, 1.9 * dofs), sharex=True, squeeze=False)
    for j, ax in enumerate(axes[:, 0]):
        for demo in demos:
            ax.plot(time, demo[:, j], color="0.6", linewidth=0.7)
        ax.fill_between(time, mean[:, j] - spread[:, j], mean[:, j] + spread[:, j], color="tab:gray",
                        alpha=0.3, linewidth=0, label="mean ± std")
        ax.plot(time, mean[:, j], "k--", label=f"mean of {len(demos)} demonstrations")
        ax.plot(time, demonstration["fitted"][:, j], color="tab:red", label="fitted DMP")
        ax.set_ylabel(f"q{j + 1}")
    axes[0, 0].legend(loc="best", fontsize="small")
    axes[-1, 0].set_xlabel("time [s]")
    fig.tight_layout()
    largest = ", ".join(f"q{j + 1} {s:.3g}" for j, s in enumerate(spread.max(axis=0)))
    return (fig, f"{len(demos)} demonstrations and the DMP fitted to them",
            f"Each demonstration (grey), their mean ± one standard deviation per step, and the "
            f"movement of the one DMP fitted to all of them (LWR on the stacked forcing targets). "
            f"Largest spread per joint: {largest}.")
