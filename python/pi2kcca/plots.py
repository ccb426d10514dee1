"""The report's figures (matplotlib, Agg backend; imported only by the report):

- ``learning_curves.png``: noise-free cost against rollouts, median and interquartile band
  across seeds per method, log scale (paper Figs. 3, 6, 9);
- ``joint_trajectories.png``: each joint over time, demonstration and each method's
  median run (Figs. 4, 7, 10);
- ``tool_path.png``: the tool point's path with the via-points and where each method's
  median run is at each via time (Figs. 5, 8, 11);
- ``pcm.png``: the last pseudo covariance matrix of PI²-KCCA's median run.

The "median run" of a method is its run with the median final cost (the lower of the two
middle ones for an even count), so the pictures show a typical run, not the best.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .run_store import RunRecord  # noqa: E402
from .statistics import curve_band  # noqa: E402
from .summary import METHOD_LABELS, via_step  # noqa: E402

_COLOURS = {"pi2": "tab:blue", "pi2-cma": "tab:orange", "pi2bb": "tab:purple", "pi2-kcca": "tab:green",
            "pi2-kcca-shuffled": "tab:olive"}
_FLAT_PATH = 1e-4  # m: a tool path whose height varies less than this is drawn in the plane
_DPI = 120


def median_run(runs: list[RunRecord]) -> RunRecord:
    order = np.argsort([run.cost[-1] for run in runs], kind="stable")
    return runs[order[(len(runs) - 1) // 2]]


def write_plots(out: Path, runs: dict[str, list[RunRecord]], demonstration: dict[str, np.ndarray],
                config: dict[str, Any]) -> list[Path]:
    """Writes every figure that the data allows into out/plots; returns their paths."""
    folder = out / "plots"
    folder.mkdir(exist_ok=True)
    runs = {method: method_runs for method, method_runs in runs.items() if method_runs}
    typical = {method: median_run(method_runs) for method, method_runs in runs.items()}
    written = [_save(_learning_curves(runs), folder / "learning_curves.png"),
               _save(_joint_trajectories(typical, demonstration, config), folder / "joint_trajectories.png")]
    if "tool" in demonstration:
        written.append(_save(_tool_path(typical, demonstration, config), folder / "tool_path.png"))
    if "pi2-kcca" in typical:
        written.append(_save(_pcm(typical["pi2-kcca"]), folder / "pcm.png"))
    return written


def _save(fig: plt.Figure, path: Path) -> Path:
    fig.tight_layout()
    partial = path.with_name(f".partial-{path.name}")
    fig.savefig(partial, dpi=_DPI, format="png")
    plt.close(fig)
    partial.replace(path)
    return path


def _learning_curves(runs: dict[str, list[RunRecord]]) -> plt.Figure:
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for method, method_runs in runs.items():
        band = curve_band(np.array([run.cost for run in method_runs]))
        x = method_runs[0].rollouts
        colour = _COLOURS[method]
        ax.plot(x, band.median, color=colour, label=f"{METHOD_LABELS[method]} (median of {len(method_runs)})")
        ax.fill_between(x, band.q25, band.q75, color=colour, alpha=0.25, linewidth=0)
    ax.set_yscale("log")
    ax.set_xlabel("rollouts")
    ax.set_ylabel("noise-free cost")
    ax.set_title("Learning curves: median and interquartile range across seeds")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    return fig


def _joint_trajectories(typical: dict[str, RunRecord], demonstration: dict[str, np.ndarray],
                        config: dict[str, Any]) -> plt.Figure:
    dofs = demonstration["position"].shape[1]
    fig, axes = plt.subplots(dofs, 1, figsize=(7, 1.7 * dofs + 0.8), sharex=True, squeeze=False)
    for j, ax in enumerate(axes[:, 0]):
        for via in config["task"]["via_points"]:
            ax.axvline(via["time"], color="red", linestyle=":", linewidth=1)
        ax.plot(demonstration["time"], demonstration["position"][:, j], "k--", label="demonstration")
        for method, run in typical.items():
            ax.plot(run.final["time"], run.final["position"][:, j], color=_COLOURS[method],
                    label=f"{METHOD_LABELS[method]} (median run)")
        ax.set_ylabel(f"q{j + 1}")
    axes[0, 0].legend(loc="best", fontsize="small")
    axes[0, 0].set_title("Joint trajectories (red dotted: via times)")
    axes[-1, 0].set_xlabel("time [s]")
    return fig


def _tool_path(typical: dict[str, RunRecord], demonstration: dict[str, np.ndarray],
               config: dict[str, Any]) -> plt.Figure:
    paths = [demonstration["tool"]] + [run.final["tool"] for run in typical.values()]
    flat = max(np.ptp(path[:, 2]) for path in paths) < _FLAT_PATH
    fig = plt.figure(figsize=(6.5, 6))
    ax = fig.add_subplot(111) if flat else fig.add_subplot(111, projection="3d")
    coords = (lambda p: (p[..., 0], p[..., 1])) if flat else (lambda p: (p[..., 0], p[..., 1], p[..., 2]))
    ax.plot(*coords(demonstration["tool"]), "k--", label="demonstration")
    cartesian = [via for via in config["task"]["via_points"] if via["space"] == "cartesian"]
    for method, run in typical.items():
        ax.plot(*coords(run.final["tool"]), color=_COLOURS[method], label=f"{METHOD_LABELS[method]} (median run)")
        at_via = np.array([run.final["tool"][via_step(v["time"], config["dmp"]["dt"])] for v in cartesian])
        if at_via.size:
            ax.plot(*coords(at_via), "o", color=_COLOURS[method], markersize=6)
    if cartesian:
        targets = np.array([via["target"] for via in cartesian])
        ax.plot(*coords(targets), "x", color="red", markersize=11, markeredgewidth=2.5,
                label="via-points (dots: tool at the via times)")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if flat:
        ax.set_aspect("equal", adjustable="datalim")
    else:
        ax.set_zlabel("z [m]")
    ax.set_title("Tool path")
    ax.legend(loc="best", fontsize="small")
    return fig


def _pcm(run: RunRecord) -> plt.Figure:
    fig, ax = plt.subplots(figsize=(5, 4.3))
    recorded = [pcm for pcm in run.arrays["pcm"] if np.any(np.isfinite(pcm))]
    if not recorded:
        ax.text(0.5, 0.5, "no PCM was recorded\n(Trate never exceeded trate_max)",
                ha="center", va="center", transform=ax.transAxes)
        ax.set_axis_off()
        return fig
    pcm = recorded[-1]
    image = ax.imshow(pcm, cmap="viridis")
    fig.colorbar(image, ax=ax)
    labels = [f"q{j + 1}" for j in range(pcm.shape[0])]
    ax.set_xticks(range(len(labels)), labels)
    ax.set_yticks(range(len(labels)), labels)
    for (i, j), value in np.ndenumerate(pcm):
        ax.text(j, i, f"{value:.2f}", ha="center", va="center", color="w", fontsize="small")
    ax.set_title(f"PI²-KCCA pseudo covariance matrix (seed {run.seed}, last recorded)")
    return fig
