"""Figures of a sweep (matplotlib, Agg; imported only by the sweep's report):
``plots/final_cost_vs_<parameter>.png`` for each varied parameter, one panel per method:
median final cost against the parameter's value with its bootstrap interval, one line
per setting of the other varied parameters (those that do not move together with it),
shifted a little sideways (log scale)."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .summary import METHOD_LABELS  # noqa: E402

_DPI = 120
_DODGE = 0.012  # sideways shift between lines, as a fraction of the parameter's range


def write_sweep_plots(out: Path, summary: dict[str, Any]) -> list[Path]:
    folder = out / "plots"
    folder.mkdir(exist_ok=True)
    paths = []
    for parameter in summary["parameters"]:
        path = folder / f"final_cost_vs_{_file_part(parameter)}.png"
        _plot_parameter(path, parameter, summary)
        paths.append(path)
    return paths


def _file_part(parameter: str) -> str:
    return "".join(c if c.isalnum() or c in "._-" else "_" for c in parameter)


def _plot_parameter(path: Path, parameter: str, summary: dict[str, Any]) -> None:
    points = [p for p in summary["points"] if parameter in p["values"]]
    values = list(dict.fromkeys(_hashable(p["values"][parameter]) for p in points))
    numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)
    position = {v: (v if numeric else i) for i, v in enumerate(values)}
    methods = summary["methods"]
    fig, axes = plt.subplots(1, len(methods), figsize=(4.2 * len(methods), 3.6), sharey=True, squeeze=False)
    groups = _groups(points, parameter)
    span = (max(position.values()) - min(position.values())) or 1.0
    for ax, method in zip(axes[0], methods):
        for index, (label, group) in enumerate(groups.items()):
            rows = sorted((position[_hashable(p["values"][parameter])], p["methods"][method])
                          for p in group if method in p["methods"])
            if not rows:
                continue
            # Each line shifted a little sideways, so that lines which coincide (a method
            # the other parameters do not affect) stay visible.
            x = np.array([r[0] for r in rows], dtype=float) + _DODGE * span * (index - (len(groups) - 1) / 2)
            median = np.array([r[1]["median"] for r in rows])
            low = np.array([r[1]["ci_low"] for r in rows])
            high = np.array([r[1]["ci_high"] for r in rows])
            ax.errorbar(x, median, yerr=[median - low, high - median], marker="o", capsize=3, label=label)
        ax.set_title(METHOD_LABELS[method])
        ax.set_xlabel(parameter)
        ax.set_yscale("log")
        if not numeric:
            ax.set_xticks(range(len(values)), [str(v) for v in values])
        if len(groups) > 1:
            ax.legend(fontsize="small")
    axes[0][0].set_ylabel("final cost (median, 95 % bootstrap CI)")
    fig.suptitle(f"{summary['name']}: final cost against {parameter}")
    fig.tight_layout()
    fig.savefig(path, dpi=_DPI)
    plt.close(fig)


def _groups(points: list[dict[str, Any]], parameter: str) -> dict[str, list[dict[str, Any]]]:
    """Points by the values of the other varied parameters (legend label → points),
    leaving out those that move together with ``parameter`` (one value of theirs for
    each of its values, as in explicit points that set two thresholds as a pair)."""
    others = [key for key in points[0]["values"] if key != parameter and not _paired(points, parameter, key)]
    groups: dict[str, list[dict[str, Any]]] = {}
    for point in points:
        label = ", ".join(f"{key.rsplit('.', 1)[-1]}={point['values'].get(key)}" for key in others)
        groups.setdefault(label or "all", []).append(point)
    return groups


def _paired(points: list[dict[str, Any]], a: str, b: str) -> bool:
    pairs = {(_hashable(p["values"].get(a)), _hashable(p["values"].get(b))) for p in points}
    return len(pairs) == len({x for x, _ in pairs}) == len({y for _, y in pairs})


def _hashable(value: Any) -> Any:
    return tuple(value) if isinstance(value, list) else value
