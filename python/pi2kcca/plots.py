"""The report's figures (matplotlib, Agg backend; imported only by the report). Each comes
with a caption that says what a reader cannot see at a glance (curves that coincide,
joints left out, which run a panel shows):

- ``learning_curves.png``: noise-free cost against rollouts, median and interquartile band
  across seeds per method, log scale (paper Figs. 3, 6, 9);
- ``joint_trajectories.png``: each joint that moves, over time, demonstration and each
  method's median run (Figs. 4, 7, 10); joints that stay put are named in the caption;
- ``tool_path.png``: the tool point's path with start, goal, via-points, and where the
  demonstration and each method's median run are at each via time, with a zoom on each
  via-point (Figs. 5, 8, 11); in task space also the tool's orientation as small axis
  triads along the paths and the via poses' target frames;
- ``pcm.png``: a pseudo covariance matrix of PI²-KCCA, from a run that recorded one;
- ``exploration_modes.png``: how many PI²-KCCA runs recorded or were guided at each update;
- ``demonstrations.png``: with several demonstrations, each of them, their spread and the
  DMP fitted to them (``demonstration_plots``).

The "median run" of a method is its run with the median final cost (the lower of the two
middle ones for an even count), so the pictures show a typical run, not the best.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .formatting import count, number  # noqa: E402
from .demonstration_plots import demonstration_spread  # noqa: E402
from .run_store import RunRecord  # noqa: E402
from .statistics import curve_band  # noqa: E402
from .summary import METHOD_LABELS, rotation_angle, via_step  # noqa: E402

# Colour, line style and marker per method, so that curves and markers stay apart in
# print, in grey scale and where they overlap.
_STYLE = {"pi2": ("tab:blue", "-", "o"), "pi2-cma": ("tab:orange", "--", "s"),
          "pi2bb": ("tab:purple", "-.", "^"), "pi2-kcca": ("tab:green", ":", "D"),
          "pi2-kcca-shuffled": ("tab:olive", (0, (3, 1, 1, 1, 1, 1)), "P")}
_FALLBACK_STYLE = ("tab:gray", "-", "v")
_FLAT_PATH = 1e-4     # m: a tool path whose height varies less than this is drawn in the plane
_STATIC_JOINT = 1e-9  # rad or m: a joint that varies less than this in every curve is static
_COINCIDE = 1e-3      # relative: median curves closer than this are said to coincide
_ZOOM_MIN_MM = 0.5    # smallest half-width of a via-point zoom panel
_TRIADS = 6           # orientation triads along each path (task space), evenly spaced in time
_TRIAD_LENGTH = 0.06  # their axis length, as a fraction of the largest extent of the paths
_AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")  # x, y, z
_DPI = 120


@dataclass(frozen=True)
class Figure:
    path: Path
    title: str
    caption: str


def label(method: str) -> str:
    return METHOD_LABELS.get(method, method)


def style(method: str) -> tuple[str, str, str]:
    return _STYLE.get(method, _FALLBACK_STYLE)


def median_run(runs: list[RunRecord]) -> RunRecord:
    order = np.argsort([run.cost[-1] for run in runs], kind="stable")
    return runs[order[(len(runs) - 1) // 2]]


def draw_figures(runs: dict[str, list[RunRecord]], demonstration: dict[str, np.ndarray], config: dict[str, Any],
                 joint_units: list[str]) -> dict[str, tuple[plt.Figure, str, str]]:
    """Every figure the data allows, in reading order: file name → (figure, title,
    caption). ``joint_units`` holds "rad" or "m" per joint."""
    runs = {method: method_runs for method, method_runs in runs.items() if method_runs}
    typical = {method: median_run(method_runs) for method, method_runs in runs.items()}
    figures = {"learning_curves.png": _learning_curves(runs),
               "joint_trajectories.png": _joint_trajectories(typical, demonstration, config, joint_units)}
    if "tool" in demonstration:
        figures["tool_path.png"] = _tool_path(typical, demonstration, config)
    if "demonstrations" in demonstration:
        figures["demonstrations.png"] = demonstration_spread(demonstration)
    if "pi2-kcca" in runs:
        figures["pcm.png"] = _pcm(runs["pi2-kcca"], config)
        figures["exploration_modes.png"] = _exploration_modes(runs["pi2-kcca"])
    return figures


def write_plots(out: Path, runs: dict[str, list[RunRecord]], demonstration: dict[str, np.ndarray],
                config: dict[str, Any], joint_units: list[str]) -> list[Figure]:
    """Writes every figure of draw_figures into out/plots; returns them in reading order."""
    folder = out / "plots"
    folder.mkdir(exist_ok=True)
    return [_save(folder / name, *drawn)
            for name, drawn in draw_figures(runs, demonstration, config, joint_units).items()]


def _save(path: Path, fig: plt.Figure, title: str, caption: str) -> Figure:
    partial = path.with_name(f".partial-{path.name}")
    fig.savefig(partial, dpi=_DPI, format="png", bbox_inches="tight")
    plt.close(fig)
    partial.replace(path)
    return Figure(path, title, caption)


def coinciding_pairs(curves: dict[str, np.ndarray]) -> list[tuple[str, str]]:
    """Pairs of methods whose curves differ by less than _COINCIDE (relative) everywhere."""
    names = list(curves)
    pairs = []
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            x, y = curves[a], curves[b]
            scale = np.maximum(np.abs(x), np.abs(y))
            if x.shape == y.shape and np.all(np.abs(x - y) <= _COINCIDE * np.where(scale > 0, scale, 1)):
                pairs.append((a, b))
    return pairs


def _coincidence_sentence(pairs: list[tuple[str, str]], what: str) -> str:
    if not pairs:
        return ""
    named = "; ".join(f"{label(a)} and {label(b)}" for a, b in pairs)
    return (f" The {what} of {named} coincide (within {number(100 * _COINCIDE, 2)} %); they are drawn "
            "with different line styles so that both stay visible.")


def _learning_curves(runs: dict[str, list[RunRecord]]) -> tuple[plt.Figure, str, str]:
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    medians = {}
    for i, (method, method_runs) in enumerate(runs.items()):
        band = curve_band(np.array([run.cost for run in method_runs]))
        medians[method] = band.median
        x = method_runs[0].rollouts
        colour, line, marker = style(method)
        every = max(1, len(x) // 10)
        ax.plot(x, band.median, color=colour, linestyle=line, marker=marker, markevery=(i * every // 4, every),
                markerfacecolor="none", linewidth=1.8, label=f"{label(method)} (median of {len(method_runs)})")
        ax.fill_between(x, band.q25, band.q75, color=colour, alpha=0.18, linewidth=0)
    ax.set_yscale("log")
    ax.set_xlabel("rollouts [count]")
    ax.set_ylabel("noise-free cost J (eq. 4) [dimensionless]")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    caption = ("Noise-free cost after each update against the rollouts spent: median across seeds (line) "
               "and interquartile range (band), log scale." + _coincidence_sentence(coinciding_pairs(medians),
                                                                                    "median curves"))
    return fig, "Learning curves", caption


def static_joints(curves: list[np.ndarray]) -> list[int]:
    """Joints (columns) whose value changes by less than _STATIC_JOINT in every curve."""
    dofs = curves[0].shape[1]
    return [j for j in range(dofs) if all(np.ptp(curve[:, j]) < _STATIC_JOINT for curve in curves)]


def _joint_trajectories(typical: dict[str, RunRecord], demonstration: dict[str, np.ndarray],
                        config: dict[str, Any], joint_units: list[str]) -> tuple[plt.Figure, str, str]:
    curves = [demonstration["position"]] + [run.final["position"] for run in typical.values()]
    static = static_joints(curves)
    moving = [j for j in range(curves[0].shape[1]) if j not in static] or [0]
    vias = config["task"]["via_points"]
    fig, axes = plt.subplots(len(moving), 1, figsize=(7.5, 1.9 * len(moving) + 0.9), sharex=True, squeeze=False)
    for ax, j in zip(axes[:, 0], moving):
        for via in vias:
            ax.axvline(via["time"], color="red", linestyle=":", linewidth=1)
            if via["space"] == "joint":
                ax.plot(via["time"], via["target"][j], "+", color="red", markersize=12, markeredgewidth=2, zorder=5)
        ax.plot(demonstration["time"], demonstration["position"][:, j], color="black", linestyle=(0, (5, 2)),
                linewidth=1.4, label="demonstration")
        for method, run in typical.items():
            colour, line, _ = style(method)
            ax.plot(run.final["time"], run.final["position"][:, j], color=colour, linestyle=line, linewidth=1.6,
                    label=f"{label(method)} (median run)")
        ax.set_ylabel(f"q{j + 1} [{joint_units[j]}]")
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(loc="best", fontsize="small")
    axes[-1, 0].set_xlabel("time [s]")
    caption = "Joint trajectories of the demonstration and of each method's median run; red dotted lines: via times."
    if any(via["space"] == "joint" for via in vias):
        caption += " Red crosses: joint-space via targets."
    if static:
        still = ", ".join(f"q{j + 1} = {number(curves[0][0, j])} {joint_units[j]}" for j in static)
        caption += (f" Not drawn: {count(len(static), 'joint')} that stay put in the demonstration and in "
                    f"every run shown ({still}).")
    caption += _coincidence_sentence(
        coinciding_pairs({m: r.final["position"] for m, r in typical.items()}), "joint trajectories")
    return fig, "Joint trajectories", caption


def _tool_path(typical: dict[str, RunRecord], demonstration: dict[str, np.ndarray],
               config: dict[str, Any]) -> tuple[plt.Figure, str, str]:
    demo_tool = demonstration["tool"]
    paths = [demo_tool] + [run.final["tool"] for run in typical.values()]
    flat = max(np.ptp(path[:, 2]) for path in paths) < _FLAT_PATH
    dt = config["dmp"]["dt"]
    cartesian = [(i, via) for i, via in enumerate(config["task"]["via_points"]) if via["space"] == "cartesian"]
    fig = plt.figure(figsize=(7.5, 6.2 + (2.9 if cartesian else 0)))
    grid = fig.add_gridspec(2 if cartesian else 1, max(1, len(cartesian)),
                            height_ratios=[2.2, 1] if cartesian else [1])
    ax = fig.add_subplot(grid[0, :]) if flat else fig.add_subplot(grid[0, :], projection="3d")
    coords = (lambda p: (p[..., 0], p[..., 1])) if flat else (lambda p: (p[..., 0], p[..., 1], p[..., 2]))
    ax.plot(*coords(demo_tool), color="black", linestyle=(0, (5, 2)), linewidth=1.4, label="demonstration")
    for method, run in typical.items():
        colour, line, _ = style(method)
        ax.plot(*coords(run.final["tool"]), color=colour, linestyle=line, linewidth=1.6,
                label=f"{label(method)} (median run)")
    ax.plot(*coords(demo_tool[:1]), "o", color="black", markersize=8, label="start", zorder=6)
    ax.plot(*coords(demo_tool[-1:]), "*", color="black", markersize=13, label="goal", zorder=6)
    for k, (i, via) in enumerate(cartesian):
        ax.plot(*coords(np.array([via["target"]])), "+", color="red", markersize=16, markeredgewidth=2.2,
                zorder=4, label="via-point" if k == 0 else None)
        _mark_at_via(ax, coords, typical, demo_tool, via, dt, legend=k == 0)
    oriented = "tool_orientation" in demonstration
    if oriented:
        _orientation_triads(ax, coords, typical, demonstration, config, paths)
    _axis_labels(ax, flat)
    ax.legend(loc="best", fontsize="small", ncol=2)
    misses = []
    for k, (i, via) in enumerate(cartesian):
        zoom = fig.add_subplot(grid[1, k])
        misses.append(_via_zoom(zoom, typical, demo_tool, i, via, dt, legend=k == 0))
    caption = ("Tool path of the demonstration and of each method's median run, with the start (dot), the goal "
               "(star) and the via-points (red +); at each via time the demonstration (open black circle) and "
               "each method (open marker in its colour) are marked where they are.")
    if oriented:
        caption += (f" Small axis triads (x red, y green, z blue) show the tool's orientation at {_TRIADS} evenly "
                    "spaced times and at each via pose's time along the demonstration (faint) and each median run, "
                    "and thick ones the target orientation of each via pose." + _orientation_misses(typical, demonstration, config))
    if cartesian:
        caption += (" Lower panels: the neighbourhood of each via-point in mm, offsets from the target"
                    + (" (top view: x and y only)" if not flat else "") + ". " + " ".join(misses))
    caption += _coincidence_sentence(coinciding_pairs({m: r.final["tool"] for m, r in typical.items()}),
                                     "tool paths")
    return fig, "Tool path", caption


def _triad(ax: Any, coords: Any, position: np.ndarray, quaternion: np.ndarray, length: float,
           width: float, alpha: float) -> None:
    from scipy.spatial.transform import Rotation

    axes = Rotation.from_quat(quaternion).as_matrix()
    for k, colour in enumerate(_AXIS_COLOURS):
        ax.plot(*coords(np.array([position, position + length * axes[:, k]])), color=colour, linewidth=width,
                alpha=alpha, zorder=5)


def _orientation_triads(ax: Any, coords: Any, typical: dict[str, RunRecord], demonstration: dict[str, np.ndarray],
                        config: dict[str, Any], paths: list[np.ndarray]) -> None:
    """Triads along the demonstration and each median run, and at each via pose's target."""
    stacked = np.concatenate(paths)
    length = _TRIAD_LENGTH * float(np.max(np.ptp(stacked, axis=0)))
    via_steps = [via_step(v["time"], config["dmp"]["dt"]) for v in config["task"]["via_points"]
                 if v.get("orientation") is not None]
    steps = np.linspace(0, len(demonstration["tool"]) - 1, _TRIADS).round().astype(int).tolist() + via_steps
    for n in steps:
        _triad(ax, coords, demonstration["tool"][n], demonstration["tool_orientation"][n], length, 1.0, 0.45)
        for run in typical.values():
            _triad(ax, coords, run.final["tool"][n], run.final["tool_orientation"][n], length, 1.2, 0.9)
    for via in config["task"]["via_points"]:
        if via.get("orientation") is not None:
            _triad(ax, coords, np.asarray(via["target"]), np.asarray(via["orientation"]), 1.6 * length, 2.6, 1.0)


def _orientation_misses(typical: dict[str, RunRecord], demonstration: dict[str, np.ndarray],
                        config: dict[str, Any]) -> str:
    """A sentence per via pose: how far each median run's orientation is from its target."""
    sentences = []
    for i, via in enumerate(config["task"]["via_points"]):
        if via.get("orientation") is None:
            continue
        step = via_step(via["time"], config["dmp"]["dt"])
        misses = [("the demonstration", demonstration["tool_orientation"][step])]
        misses += [(label(m), run.final["tool_orientation"][step]) for m, run in typical.items()]
        text = ", ".join(f"{name} {number(float(np.degrees(rotation_angle(q, via['orientation']))), 3)}°"
                         for name, q in misses)
        sentences.append(f" Orientation misses at via-point {i + 1}: {text}.")
    return "".join(sentences)


def _mark_at_via(ax: Any, coords: Any, typical: dict[str, RunRecord], demo_tool: np.ndarray,
                 via: dict[str, Any], dt: float, legend: bool) -> None:
    step = via_step(via["time"], dt)
    ax.plot(*coords(demo_tool[step:step + 1]), "o", markerfacecolor="none", markeredgecolor="black",
            markersize=10, markeredgewidth=1.5, zorder=7, label="demonstration at via time" if legend else None)
    for method, run in typical.items():
        colour, _, marker = style(method)
        ax.plot(*coords(run.final["tool"][step:step + 1]), marker, markerfacecolor="none", markeredgecolor=colour,
                markersize=9, markeredgewidth=1.6, zorder=8)


def _via_zoom(ax: Any, typical: dict[str, RunRecord], demo_tool: np.ndarray, index: int,
              via: dict[str, Any], dt: float, legend: bool) -> str:
    """A panel of offsets (mm, x and y) from the via target at the via time; returns a
    sentence with the misses."""
    step = via_step(via["time"], dt)
    target = np.asarray(via["target"])
    ax.axhline(0, color="red", linewidth=0.6, alpha=0.5)
    ax.axvline(0, color="red", linewidth=0.6, alpha=0.5)
    ax.plot(0, 0, "+", color="red", markersize=16, markeredgewidth=2.2, zorder=4)
    offsets = {"demonstration": 1000 * (demo_tool[step] - target)}
    for method, run in typical.items():
        colour, _, marker = style(method)
        offsets[method] = 1000 * (run.final["tool"][step] - target)
        ax.plot(*offsets[method][:2], marker, markerfacecolor="none", markeredgecolor=colour, markersize=9,
                markeredgewidth=1.6, zorder=8, label=f"{label(method)} at via time")
    # The window fits the methods; a demonstration far outside is named, not drawn.
    reach = max([_ZOOM_MIN_MM] + [float(np.max(np.abs(o[:2]))) for m, o in offsets.items() if m != "demonstration"])
    reach *= 1.3
    demo = offsets["demonstration"]
    if np.max(np.abs(demo[:2])) <= reach:
        ax.plot(*demo[:2], "o", markerfacecolor="none", markeredgecolor="black", markersize=10,
                markeredgewidth=1.5, zorder=7, label="demonstration at via time")
    else:
        ax.text(0.03, 0.04, f"demonstration: {number(float(np.linalg.norm(demo)), 3)} mm away",
                transform=ax.transAxes, fontsize="x-small")
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_aspect("equal")
    if legend:
        ax.legend(loc="best", fontsize="x-small", framealpha=0.8)
    ax.set_title(f"via-point {index + 1} at {via['time']:g} s", fontsize="small")
    ax.set_xlabel("Δx [mm]")
    ax.set_ylabel("Δy [mm]")
    ax.grid(True, alpha=0.3)
    misses = ", ".join(f"{'the demonstration' if name == 'demonstration' else label(name)} "
                       f"{number(float(np.linalg.norm(o)), 3)} mm" for name, o in offsets.items())
    return f"Misses at via-point {index + 1}: {misses}."


def _axis_labels(ax: Any, flat: bool) -> None:
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if flat:
        ax.set_aspect("equal", adjustable="datalim")
    else:
        ax.set_zlabel("z [m]")


def pcm_run(runs: list[RunRecord]) -> tuple[Optional[RunRecord], int]:
    """(the median run, by final cost, of the runs that recorded a PCM, or None; how many
    runs recorded one)."""
    recorded = [run for run in runs if np.any(np.isfinite(run.arrays["pcm"]))]
    return (median_run(recorded) if recorded else None), len(recorded)


def _pcm(runs: list[RunRecord], config: dict[str, Any]) -> tuple[plt.Figure, str, str]:
    fig, ax = plt.subplots(figsize=(6.2, 5.0))
    run, recorded = pcm_run(runs)
    kcca = config["learner"].get("kcca", {})
    if run is None:
        ax.set_axis_off()
        recorded_updates = sum(run.modes.count("record") for run in runs)
        why = (f"the cost never dropped by more than trate_max = {kcca.get('trate_max', 0.4)} in one update"
               if recorded_updates == 0 else
               f"they recorded noise in {count(recorded_updates, 'update')} in all, too few distinct rollouts for "
               "a KCCA fit with its held-out test (docs/design.md §2)")
        caption = f"None of the {count(len(runs), 'PI²-KCCA run')} has a PCM to draw: {why}."
        ax.text(0.5, 0.5, caption, ha="center", va="center", transform=ax.transAxes, wrap=True)
        return fig, "Pseudo covariance matrix", caption
    pcms = run.arrays["pcm"]
    last = max(u for u in range(len(pcms)) if np.any(np.isfinite(pcms[u])))
    pcm = pcms[last]
    image = ax.imshow(np.ma.masked_invalid(pcm), cmap="viridis", vmin=0.0, vmax=1.0)
    ax.set_facecolor("#e0e0e0")
    bar = fig.colorbar(image, ax=ax)
    bar.set_label("Γ (diagonal) and ρ (reference row/column) [dimensionless]")
    names = [f"q{j + 1}" for j in range(pcm.shape[0])]
    ax.set_xticks(range(len(names)), names)
    ax.set_yticks(range(len(names)), names)
    for (i, j), value in np.ndenumerate(pcm):
        text = "n/e" if np.isnan(value) else f"{value:.2f}"
        ax.text(j, i, text, ha="center", va="center", fontsize="small",
                color="dimgray" if np.isnan(value) else ("black" if value > 0.6 else "white"))
    ax.set_xlabel("joint [index]")
    ax.set_ylabel("joint [index]")
    caption = (f"The PCM (eq. 9) in force after update {last + 1} of PI²-KCCA's seed {run.seed}, the median run "
               f"(by final cost) of the {recorded} of {len(runs)} runs that recorded one. Diagonal: kernel "
               f"variance Γ of each joint's noise; reference row and column: regularised canonical correlation ρ "
               f"with the reference joint. Grey cells marked n/e are not estimated (pairs of two non-reference "
               f"joints; the paper's *).")
    return fig, "Pseudo covariance matrix", caption


def mode_shares(runs: list[RunRecord]) -> dict[str, np.ndarray]:
    """Per update, the fraction of runs whose update was in each mode."""
    modes = np.array([run.modes for run in runs])
    return {name: np.mean(modes == name, axis=0) for name in ("record", "guided")}


def _exploration_modes(runs: list[RunRecord]) -> tuple[plt.Figure, str, str]:
    shares = mode_shares(runs)
    updates = np.arange(1, len(shares["record"]) + 1)
    fig, ax = plt.subplots(figsize=(7.5, 3.6))
    ax.step(updates, 100 * shares["record"], where="mid", color="tab:red", linewidth=1.6, label="record")
    ax.step(updates, 100 * shares["guided"], where="mid", color="tab:green", linestyle="--", linewidth=1.6,
            label="guided")
    ax.set_ylim(-3, 103)
    ax.set_xlabel("update [count]")
    ax.set_ylabel("PI²-KCCA runs in the mode [%]")
    ax.legend(loc="best")
    ax.grid(True, alpha=0.3)
    totals = {name: int(round(float(np.sum(share)) * len(runs))) for name, share in shares.items()}
    caption = (f"Share of the {count(len(runs), 'PI²-KCCA run')} whose update recorded its noise into the PCM "
               f"(record) or drew it through the PCM (guided); in all {count(totals['record'], 'recorded update')} "
               f"and {count(totals['guided'], 'guided update')} of {len(runs) * len(updates)}. The remaining updates "
               "explored with plain random noise.")
    return fig, "PI²-KCCA exploration modes over updates", caption
