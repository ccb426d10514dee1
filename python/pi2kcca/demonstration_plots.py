"""The figure of several demonstrations (matplotlib; imported only by the report):
``demonstrations.png``, per joint each demonstration, their mean ± one standard
deviation, and the movement of the DMP fitted to all of them."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

_DPI = 120


def write_demonstration_plots(folder: Path, demonstration: dict[str, np.ndarray]) -> list[Path]:
    """Writes demonstrations.png when the results hold several demonstrations."""
    if "demonstrations" not in demonstration:
        return []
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
    axes[0, 0].set_title(f"{len(demos)} demonstrations: largest spread per joint "
                         + ", ".join(f"{s:.3g}" for s in spread.max(axis=0)))
    axes[-1, 0].set_xlabel("time [s]")
    fig.tight_layout()
    path = folder / "demonstrations.png"
    partial = path.with_name(f".partial-{path.name}")
    fig.savefig(partial, dpi=_DPI, format="png")
    plt.close(fig)
    partial.replace(path)
    return [path]
