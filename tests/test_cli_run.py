"""`pi2kcca-cli run` end to end at a small size: every file is written, the summary
matches the histories (recomputed here from history.csv), an interrupted run resumes to
the same summary, and results do not depend on --workers."""
from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from conftest import CONFIGS, EXPERIMENT_CONFIGS, METHODS, PAPER_CONFIGS
from pi2kcca.cli import main

SMALL = ["--seeds", "2", "--updates", "4", "--methods", ",".join(METHODS)]


def run_cli(config: Path, out: Path, *extra: str) -> int:
    return main(["run", str(config), "--out", str(out), "--quiet", *SMALL, *extra])


def read_costs(history_csv: Path) -> np.ndarray:
    with history_csv.open(newline="") as file:
        return np.array([float(row["cost"]) for row in csv.DictReader(file)])


def result_files(out: Path) -> dict[str, bytes]:
    """Every file whose content must be reproducible (plots and timings excluded)."""
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*"))
            if p.is_file() and p.suffix in {".csv", ".json", ".md", ".yaml"} and p.name != "config.yaml"}


@pytest.fixture(scope="module")
def scara_out(tmp_path_factory) -> Path:
    """scara_via_one at 2 seeds × 4 updates, two workers (shared by several tests)."""
    out = tmp_path_factory.mktemp("scara") / "results"
    assert run_cli(CONFIGS / "scara_via_one.yaml", out, "--workers", "2") == 0
    return out


@pytest.mark.parametrize("name", EXPERIMENT_CONFIGS + PAPER_CONFIGS)
def test_each_experiment_runs_and_writes_every_file(name, tmp_path, capsys):
    out = tmp_path / "results"
    assert run_cli(CONFIGS / name, out, "--workers", "2") == 0
    assert "reached the lowest median final cost" in capsys.readouterr().out
    expected = ["config.yaml", "demonstration.npz", "summary.json", "summary.md",
                "plots/learning_curves.png", "plots/joint_trajectories.png", "plots/tool_path.png"]
    for top in expected + ["plots/pcm.png"]:
        assert (out / top).is_file(), top
    for method in METHODS:
        for seed in range(2):
            folder = out / "runs" / method / f"seed_{seed}"
            assert sorted(p.name for p in folder.iterdir()) == ["final.npz", "history.csv", "history.npz"]
            assert read_costs(folder / "history.csv").shape == (5,)
    assert not list(out.rglob(".partial-*"))


def test_summary_matches_the_histories(scara_out):
    summary = json.loads((scara_out / "summary.json").read_text())
    for run in summary["runs"]:
        cost = read_costs(scara_out / "runs" / run["method"] / f"seed_{run['seed']}" / "history.csv")
        assert run["initial_cost"] == cost[0] and run["final_cost"] == cost[-1]
        assert run["reduction_rate"] == pytest.approx(1 - cost[-1] / cost[0], rel=1e-12)
    for method, numbers in summary["per_method"].items():
        finals = [r["final_cost"] for r in summary["runs"] if r["method"] == method]
        rates = [r["reduction_rate"] for r in summary["runs"] if r["method"] == method]
        assert numbers["final_cost"]["mean"] == pytest.approx(np.mean(finals), rel=1e-12)
        assert numbers["final_cost"]["median"] == pytest.approx(np.median(finals), rel=1e-12)
        assert numbers["final_cost"]["std"] == pytest.approx(np.std(finals, ddof=1), rel=1e-12)
        assert numbers["reduction_rate"]["mean"] == pytest.approx(np.mean(rates), rel=1e-12)


def test_via_error_is_the_tool_distance_at_the_via_time(scara_out):
    summary = json.loads((scara_out / "summary.json").read_text())
    run = summary["runs"][0]
    with np.load(scara_out / "runs" / run["method"] / f"seed_{run['seed']}" / "final.npz") as final:
        step = int(np.argmin(np.abs(final["time"] - 0.3)))
        expected = 1000 * np.linalg.norm(final["tool"][step] - [0.164, 0.112, 0.0])
    assert run["via_errors"][0] == pytest.approx(expected, rel=1e-12)


def test_resumed_run_gives_the_same_summary(scara_out, tmp_path):
    resumed = tmp_path / "resumed"
    shutil.copytree(scara_out, resumed)
    shutil.rmtree(resumed / "runs" / METHODS[-1] / "seed_1")
    (resumed / "summary.json").unlink()
    assert run_cli(CONFIGS / "scara_via_one.yaml", resumed, "--workers", "1") == 0
    assert result_files(resumed) == result_files(scara_out)


def test_results_do_not_depend_on_workers(scara_out, tmp_path):
    serial = tmp_path / "serial"
    assert run_cli(CONFIGS / "scara_via_one.yaml", serial, "--workers", "1") == 0
    assert result_files(serial) == result_files(scara_out)


def test_extending_seeds_and_methods_gives_one_fresh_run(scara_out, tmp_path, capsys):
    extended = tmp_path / "extended"
    first = ["run", str(CONFIGS / "scara_via_one.yaml"), "--out", str(extended), "--quiet", "--updates", "4"]
    assert main(first + ["--seeds", "1", "--methods", ",".join(METHODS[:2])]) == 0
    kept = {p: p.read_bytes() for p in (extended / "runs").rglob("history.csv")}
    inodes = {p.parent: p.parent.stat().st_ino for p in kept}
    assert main(first + ["--seeds", "2", "--methods", METHODS[-1]]) == 0  # more seeds, another method
    assert main(first + ["--seeds", "2", "--methods", ",".join(METHODS)]) == 0  # fills the gaps
    assert result_files(extended) == result_files(scara_out)
    assert {p: p.read_bytes() for p in kept} == kept  # finished runs were not redone
    assert {folder: folder.stat().st_ino for folder in inodes} == inodes
    saved = yaml.safe_load((extended / "config.yaml").read_text())
    assert saved["seeds"] == 2 and saved["learner"]["methods"] == list(METHODS)


def test_report_settings_do_not_make_a_different_config(scara_out, tmp_path):
    copy = tmp_path / "copy"
    shutil.copytree(scara_out, copy)
    config = yaml.safe_load((CONFIGS / "scara_via_one.yaml").read_text())
    config["report"] = {"via_tolerance_mm": 1e6}
    config["robot"]["urdf"] = str((CONFIGS / config["robot"]["urdf"]).resolve())
    path = tmp_path / "tolerant.yaml"
    path.write_text(yaml.safe_dump(config))
    assert main(["run", str(path), "--out", str(copy), "--quiet", *SMALL]) == 0
    summary = json.loads((copy / "summary.json").read_text())
    assert summary["convergence"] == []
    assert summary["runs"] == json.loads((scara_out / "summary.json").read_text())["runs"]


def test_rerun_with_a_different_config_is_refused(scara_out, capsys):
    before = result_files(scara_out)
    assert main(["run", str(CONFIGS / "scara_via_one.yaml"), "--out", str(scara_out), "--quiet",
                 *SMALL, "--updates", "5"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "different config (learner.updates: 4 there, 5 now)" in err
    assert result_files(scara_out) == before


def test_report_rebuilds_the_same_summary(scara_out, tmp_path, capsys):
    copy = tmp_path / "copy"
    shutil.copytree(scara_out, copy)
    shutil.rmtree(copy / "plots")
    (copy / "summary.md").unlink()
    assert main(["report", str(copy)]) == 0
    assert result_files(copy) == result_files(scara_out)
    assert (copy / "plots" / "learning_curves.png").is_file()
    assert "reached the lowest median final cost" in capsys.readouterr().out


def test_report_of_a_folder_without_results_exits_2(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    assert "not a results folder" in capsys.readouterr().err


def test_table_command_prints_one_row_per_folder(scara_out, capsys):
    assert main(["table", str(scara_out), str(scara_out)]) == 0
    out = capsys.readouterr().out
    rates = out.split("### ")[1].splitlines()
    assert rates[0].startswith("Mean reduction rate")
    assert [line.startswith("| scara_via_one | per_rollout | ") for line in rates[4:6]] == [True, True]
    assert "### PI²-KCCA and its shuffled control against PI²-CMA, paired by seed" in out


def test_a_seed_gives_the_same_run_whatever_the_first_seed(scara_out, tmp_path):
    later = tmp_path / "later"
    assert main(["run", str(CONFIGS / "scara_via_one.yaml"), "--out", str(later), "--quiet",
                 "--seeds", "1", "--first-seed", "1", "--updates", "4", "--methods", ",".join(METHODS)]) == 0
    summary = json.loads((later / "summary.json").read_text())
    assert summary["first_seed"] == 1 and {r["seed"] for r in summary["runs"]} == {1}
    for method in METHODS:
        folder = Path("runs") / method / "seed_1"
        for name in ("history.csv", "history.npz", "final.npz"):
            assert (later / folder / name).read_bytes() == (scara_out / folder / name).read_bytes(), name
    assert not (later / "runs" / METHODS[0] / "seed_0").exists()


def test_first_seed_must_be_a_non_negative_integer(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["run", str(CONFIGS / "scara_via_one.yaml"), "--first-seed", "-1"])
    assert exit_info.value.code == 2
    assert "argument --first-seed: must be between 0 and" in capsys.readouterr().err
