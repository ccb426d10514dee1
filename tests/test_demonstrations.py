"""Several demonstrations of one skill: the core's stacked fit from Python (checked
against the single fit and against the fit to the mean), the config's list form with
its key paths, and the results folder's spread and figure."""
from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

import pi2kcca
from conftest import CONFIGS
from pi2kcca.cli import main
from test_config import write_variant

DT = 0.001
START, GOAL = [0.0, 0.0, 0.0, 0.0], [0.7068, 1.1796, 0.0, 0.0]


def test_copies_fit_like_one_and_a_stack_like_its_mean():
    demo = pi2kcca.minimum_jerk(START, GOAL, 0.5, DT)
    once = pi2kcca.Dmp.fit(demo, DT)
    np.testing.assert_allclose(pi2kcca.Dmp.fit_demonstrations([demo] * 3, DT).weights, once.weights,
                               rtol=1e-12, atol=1e-12 * np.abs(once.weights).max())
    # Perturbations that keep start and goal: the stacked fit is the fit to their mean
    # (the forcing targets are linear in the demonstration).
    u = np.linspace(0, 1, demo.shape[0])[:, None]
    rng = np.random.default_rng(3)
    demos = [demo + rng.normal(0, 0.05, (1, 4)) * np.sin(np.pi * u) ** 2 for _ in range(5)]
    stacked = pi2kcca.Dmp.fit_demonstrations(demos, DT)
    mean_fit = pi2kcca.Dmp.fit(np.mean(demos, axis=0), DT)
    np.testing.assert_allclose(stacked.weights, mean_fit.weights, rtol=0, atol=1e-9 * np.abs(mean_fit.weights).max())


def test_time_normalised_stretches_onto_the_mean_length():
    short, long = (pi2kcca.minimum_jerk(START, GOAL, d, DT) for d in (0.4, 0.6))
    normalised = pi2kcca.time_normalised([short, long], DT)
    reference = pi2kcca.minimum_jerk(START, GOAL, 0.5, DT)
    for demo in normalised:
        assert demo.shape == reference.shape
        np.testing.assert_allclose(demo, reference, atol=1e-5)


def test_bad_demonstration_list_names_the_entry():
    demo = pi2kcca.minimum_jerk(START, GOAL, 0.5, DT)
    with pytest.raises(pi2kcca.InvalidArgument, match=r"demonstrations\[1\]"):
        pi2kcca.Dmp.fit_demonstrations([demo, demo[:, :2]], DT)
    with pytest.raises(pi2kcca.InvalidArgument, match="no demonstrations"):
        pi2kcca.Dmp.fit_demonstrations([], DT)


def several(data):
    single = data["demonstration"]
    varied = copy.deepcopy(single)
    varied["goal"]["joints"] = [0.72, 1.16, 0.0, 0.0]
    data["demonstration"] = [single, varied, copy.deepcopy(single)]


@pytest.mark.parametrize("change, expected", [
    (lambda data: (several(data), data["demonstration"][1].update(kind="spline")),
     "demonstration[1].kind: input should be 'minimum_jerk' or 'csv'"),
    (lambda data: (several(data), data["demonstration"][2].pop("goal")),
     "demonstration[2].goal: required when kind is minimum_jerk"),
    (lambda data: (several(data), data["demonstration"][1]["start"].update(joints=[0.0, 0.0])),
     "demonstration[1].start.joints: has 2 values, the robot has 4 joints"),
    (lambda data: data.update(demonstration=[]), "demonstration: list should have at least 1 item"),
])
def test_config_list_errors_name_the_entry(change, expected, tmp_path, capsys):
    path = write_variant(tmp_path, change)
    assert main(["validate", str(path)]) == 2
    assert f"{path}: {expected}" in capsys.readouterr().err


def test_experiment_with_several_demonstrations_reports_their_spread(tmp_path):
    path = write_variant(tmp_path, several)
    out = pi2kcca.run_experiment(path, methods=["pi2-cma"], seeds=1, updates=1, out=tmp_path / "out",
                                 progress=False)
    with np.load(out / "demonstration.npz") as saved:
        demos, spread = saved["demonstrations"], saved["spread"]
        np.testing.assert_allclose(saved["position"], demos.mean(axis=0))
        fitted = saved["fitted"]
    assert demos.shape == (3, 501, 4)
    np.testing.assert_allclose(spread, demos.std(axis=0))
    # Only the goal of q1, q2 varies: no spread at the start, nor on q3, q4.
    assert spread[0].max() == 0 and spread[:, 2:].max() == 0 and spread[-1, :2].min() > 0
    # The fitted DMP follows the mean demonstration (RMSE per joint as for a fit to one,
    # see test_dmp.cpp's ReproducesMinimumJerkDemonstration).
    assert np.sqrt(np.mean((fitted - demos.mean(axis=0)) ** 2, axis=0)).max() < 0.015
    assert (out / "plots" / "demonstrations.png").is_file()
    assert "demonstrations.png" in (out / "summary.md").read_text()
