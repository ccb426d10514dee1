"""The report's figures, inspected as matplotlib objects: units on every axis, static
joints left out and named, start/goal/via-time markers where the data puts them, the PCM
taken from a run that has one, and the exploration modes counted per update."""
from __future__ import annotations

import re

import matplotlib.pyplot as plt
import numpy as np
import pytest

from conftest import CONFIGS
from pi2kcca.cli import main
from pi2kcca.plots import coinciding_pairs, draw_figures, label, median_run, mode_shares, pcm_run, static_joints
from pi2kcca.report import joint_units
from pi2kcca.run_store import RunRecord, load_demonstration
from pi2kcca.summary import load_finished_runs, load_saved_config, via_step

UNIT = re.compile(r"\[[^\]]+\]$")


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def results(tmp_path_factory, config: str, *extra: str):
    out = tmp_path_factory.mktemp("plots") / "results"
    assert main(["run", str(CONFIGS / config), "--out", str(out), "--quiet", "--workers", "1", *extra]) == 0
    saved = load_saved_config(out)
    demonstration = load_demonstration(out)
    return out, load_finished_runs(out, saved), demonstration, saved


@pytest.fixture(scope="module")
def ur5(tmp_path_factory):
    """UR5 with thresholds that let PI²-KCCA record and guide (3 seeds × 15 updates)."""
    return results(tmp_path_factory, "sensitivity/ur5_via_one_trate_0.1.yaml",
                   "--seeds", "3", "--updates", "15", "--methods", "pi2-cma,pi2-kcca")


@pytest.fixture(scope="module")
def scara(tmp_path_factory):
    return results(tmp_path_factory, "scara_via_two.yaml", "--seeds", "2", "--updates", "5")


def drawn(folder):
    _, runs, demonstration, config = folder
    return draw_figures(runs, demonstration, config, joint_units(config, demonstration["position"].shape[1]))


@pytest.mark.parametrize("name", ["ur5", "scara"])
def test_every_axis_of_every_figure_has_a_unit(name, request):
    figures = drawn(request.getfixturevalue(name))
    assert {"learning_curves.png", "joint_trajectories.png", "tool_path.png"} <= set(figures)
    for file, (fig, _, _) in figures.items():
        for ax in fig.axes:
            if not ax.axison:
                continue
            if ax.get_label() == "<colorbar>":
                labels = [ax.get_ylabel()]
            else:
                labels = [ax.get_xlabel(), ax.get_ylabel()] + ([ax.get_zlabel()] if hasattr(ax, "get_zlabel") else [])
            if not labels[0]:  # stacked panels label the shared time axis once, at the bottom
                labels[0] = next(s.get_xlabel() for s in ax.get_shared_x_axes().get_siblings(ax) if s.get_xlabel())
            for text in labels:
                assert UNIT.search(text), f"{file}: axis label {text!r} has no [unit]"


def test_scara_units_come_from_the_urdf_and_static_joints_are_named(scara):
    _, runs, demonstration, config = scara
    assert joint_units(config, 4) == ["rad", "rad", "rad", "m"]  # q4 is prismatic
    fig, _, caption = drawn(scara)["joint_trajectories.png"]
    assert [ax.get_ylabel() for ax in fig.axes] == ["q1 [rad]", "q2 [rad]"]
    assert "q3 = 0.000 rad" in caption and "q4 = 0.000 m" in caption


def test_a_moving_prismatic_joint_is_drawn_in_metres(scara):
    _, runs, demonstration, config = scara
    moved = dict(demonstration, position=demonstration["position"].copy())
    moved["position"][:, 3] = np.linspace(0.0, 0.05, len(moved["position"]))
    fig, _, caption = draw_figures(runs, moved, config, joint_units(config, 4))["joint_trajectories.png"]
    assert [ax.get_ylabel() for ax in fig.axes] == ["q1 [rad]", "q2 [rad]", "q4 [m]"]
    assert "q3 = 0.000 rad" in caption and "q4" not in caption.split("Not drawn")[1]


def test_static_joints_are_those_constant_in_every_curve():
    still = np.zeros((5, 3))
    moving = still.copy()
    moving[:, 1] = np.arange(5)
    assert static_joints([still, still]) == [0, 1, 2]
    assert static_joints([still, moving]) == [0, 2]


def test_tool_path_marks_start_goal_and_each_position_at_the_via_times(scara):
    _, runs, demonstration, config = scara
    fig, _, caption = drawn(scara)["tool_path.png"]
    main_axes, *zooms = fig.axes
    legend = [text.get_text() for text in main_axes.get_legend().get_texts()]
    for entry in ["start", "goal", "via-point", "demonstration at via time", "demonstration"]:
        assert entry in legend
    start = [line for line in main_axes.get_lines() if line.get_label() == "start"][0]
    np.testing.assert_allclose(start.get_xydata()[0], demonstration["tool"][0, :2])
    vias = config["task"]["via_points"]
    assert len(zooms) == len(vias)
    for zoom, via in zip(zooms, vias):
        step = via_step(via["time"], config["dmp"]["dt"])
        lines = {line.get_label(): line.get_xydata()[0] for line in zoom.get_lines()}
        for method, method_runs in runs.items():
            expected = 1000 * (median_run(method_runs).final["tool"][step] - via["target"])
            np.testing.assert_allclose(lines[f"{label(method)} at via time"], expected[:2], rtol=1e-12)
    assert "Misses at via-point 2" in caption


def test_coinciding_curves_are_found():
    a = np.array([1.0, 2.0, 4.0])
    curves = {"pi2-cma": a, "pi2-kcca": a * (1 + 1e-5), "pi2": a * 1.5}
    assert coinciding_pairs(curves) == [("pi2-cma", "pi2-kcca")]


def fake_run(seed: int, final_cost: float, pcm: np.ndarray, modes: list[str]) -> RunRecord:
    return RunRecord("pi2-kcca", seed, {"cost": np.array([10.0, final_cost])}, modes, {}, {"pcm": pcm})


def test_pcm_comes_from_the_median_of_the_runs_that_recorded_one():
    none = np.full((2, 2, 2), np.nan)
    some = none.copy()
    some[1] = [[0.5, 0.2], [0.2, 0.4]]
    runs = [fake_run(0, 1.0, none, ["random"] * 2), fake_run(1, 5.0, some, ["record"] * 2),
            fake_run(2, 3.0, some, ["record"] * 2), fake_run(3, 4.0, some, ["record"] * 2),
            fake_run(4, 0.5, none, ["random"] * 2)]
    run, recorded = pcm_run(runs)
    assert (run.seed, recorded) == (3, 3)  # final costs 3, 4, 5 among those with a PCM
    assert pcm_run(runs[:1]) == (None, 0)


def test_pcm_figure_names_its_run_and_its_blank_cells(ur5):
    _, runs, _, config = ur5
    fig, _, caption = drawn(ur5)["pcm.png"]
    run, recorded = pcm_run(runs["pi2-kcca"])
    assert run is not None, "the sensitivity config should record a PCM within 15 updates"
    assert f"seed {run.seed}" in caption and f"{recorded} of 3 runs" in caption
    assert "n/e" in caption and "not estimated" in caption
    colour_bar = [ax for ax in fig.axes if ax.get_label() == "<colorbar>"][0]
    assert "ρ" in colour_bar.get_ylabel()


def test_mode_shares_count_the_runs_per_update():
    runs = [fake_run(0, 1, np.zeros((3, 1, 1)), ["record", "guided", "random"]),
            fake_run(1, 1, np.zeros((3, 1, 1)), ["record", "random", "guided"])]
    shares = mode_shares(runs)
    np.testing.assert_array_equal(shares["record"], [1.0, 0.0, 0.0])
    np.testing.assert_array_equal(shares["guided"], [0.0, 0.5, 0.5])
