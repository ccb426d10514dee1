"""`pi2kcca-cli sweep`: the sweep file is validated like a config (exit 2, one line naming
the file and key, every point checked before any run), points expand as a grid or as
given, each point's folder is an ordinary results folder equal to a plain `run` of the
point's config, results do not depend on workers or task size, and an interrupted
sweep resumes to the same runs."""
from __future__ import annotations

import shutil

import pytest
import yaml

from conftest import CONFIGS
from pi2kcca import run_store
from pi2kcca.cli import main
from pi2kcca.config import load_config
from pi2kcca.experiment import run_experiment
from pi2kcca.run_tasks import TARGET_TASK_SECONDS, TASKS_PER_WORKER, runs_per_task
from pi2kcca.sweep import point_dir, run_sweep
from pi2kcca.sweep_config import load_sweep, split_key_path
from sweep_helpers import assert_same_runs, run_contents, write_sweep


def test_a_grid_expands_to_every_combination_in_order(tmp_path):
    sweep = load_sweep(write_sweep(tmp_path))
    assert [p.values for p in sweep.points] == [
        {"learner.sigma": 5.0, "learner.kcca.trate_max": 0.3}, {"learner.sigma": 5.0, "learner.kcca.trate_max": 0.4},
        {"learner.sigma": 10.0, "learner.kcca.trate_max": 0.3}, {"learner.sigma": 10.0, "learner.kcca.trate_max": 0.4}]
    assert [p.name for p in sweep.points] == ["sigma=5.0,trate_max=0.3", "sigma=5.0,trate_max=0.4",
                                              "sigma=10.0,trate_max=0.3", "sigma=10.0,trate_max=0.4"]
    base = load_config(CONFIGS / "scara_via_one.yaml")
    for point in sweep.points:
        config = point.config
        assert config.learner.sigma == [point.values["learner.sigma"]]
        assert config.learner.kcca.trate_max == point.values["learner.kcca.trate_max"]
        assert (config.learner.methods, config.seeds, config.learner.updates) == (["pi2-cma", "pi2-kcca"], 2, 4)
        # Everything not varied is the base config's.
        assert config.task == base.task and config.dmp == base.dmp and config.robot == base.robot
        assert config.learner.kcca.trate_min == base.learner.kcca.trate_min
    assert sweep.runs == 4 * 2 * 2


def test_explicit_points_and_list_items_by_index(tmp_path):
    points = [{"learner.kcca.trate_max": 0.1, "learner.kcca.trate_min": 0.05},
              {"task.via_points[0].weight": 1e6}]
    sweep = load_sweep(write_sweep(tmp_path, grid=None, points=points))
    assert [p.values for p in sweep.points] == points
    assert sweep.points[0].config.learner.kcca.trate_min == 0.05
    assert sweep.points[1].config.task.via_points[0].weight == 1e6
    assert sweep.points[1].config.learner.kcca.trate_max == 0.4  # the base's
    assert split_key_path("task.via_points[0].weight") == ["task", "via_points", 0, "weight"]


@pytest.mark.parametrize("keys, where, words", [
    ({"grid": {"learner.sigmaa": [1.0]}}, "grid.learner.sigmaa", "learner.sigmaa is not a key of the base config"),
    ({"grid": {"task.via_points[3].weight": [1.0]}}, "grid.task.via_points[3].weight", "is not a key"),
    ({"grid": {"seeds": [3]}}, "grid.seeds", "cannot be varied"),
    ({"grid": {"first_seed": [3]}}, "grid.first_seed", "cannot be varied"),
    ({"seeds": {"first_seed": -1, "count": 2}}, "seeds.first_seed", "greater than or equal to 0"),
    ({"grid": {"learner.sigma": []}}, "grid.learner.sigma", "at least 1 item"),
    ({"grid": {"learner.sigma": [5.0, -1.0]}}, "grid.learner.sigma",
     "at learner.sigma=-1.0: learner.sigma[0]: input should be greater than 0"),
    ({"grid": {"learner.kcca.trate_max": [0.1]}}, "grid", "learner.kcca.trate_min: must not exceed"),
    ({"grid": None, "points": [{"learner.sigma": 5.0}, {"learner.sigma": 5.0}]}, "points[1]",
     "the same point as points[0]"),
    ({"grid": None}, "grid", "exactly one of grid"),
    ({"points": [{"learner.sigma": 5.0}]}, "grid", "exactly one of grid"),
    ({"base": "missing.yaml"}, "base", "file not found"),
    ({"methods": ["pi3"]}, "methods[0]", "input should be"),
    ({"updates": 0}, "updates", "greater than or equal to 1"),
    ({"seed": 3}, "seed", "unknown key"),
    ({"grid": {"learner.updates": [3, 5]}}, "grid.learner.updates", "also set by the sweep's key updates"),
])
def test_bad_sweep_files_exit_2_with_one_line_naming_file_and_key(tmp_path, capsys, keys, where, words):
    path = write_sweep(tmp_path, **keys)
    assert main(["sweep", str(path), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert err.startswith(f"pi2kcca-cli: error: {path}: {where}: ")
    assert words in err
    assert not (tmp_path / "out").exists()


def test_a_point_that_fails_to_build_stops_the_sweep_before_any_run(tmp_path, capsys):
    # Valid for the schema, but the SCARA has 4 joints: found when the point is built.
    path = write_sweep(tmp_path, grid={"learner.kcca.reference_joint": [0, 7]})
    assert main(["sweep", str(path), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "learner.kcca.reference_joint: must be below the number of DOFs (4)" in err
    assert not (tmp_path / "out").exists()


def test_dry_run_counts_points_and_runs_and_writes_nothing(tmp_path, capsys):
    path = write_sweep(tmp_path)
    assert main(["sweep", str(path), "--dry-run", "--workers", "2"]) == 0
    out = capsys.readouterr().out
    assert "4 points × 2 methods (pi2-cma, pi2-kcca) × 2 seeds (0 … 1) = 16 runs, 16 to do" in out
    assert "estimated time:" in out and "on 2 workers" in out
    assert out.count("4 to do") == 4
    assert not (tmp_path / "out").exists()


def test_runs_per_task_meets_the_time_target_unless_workers_would_idle():
    assert runs_per_task(10_000, 0.05, 2) == TARGET_TASK_SECONDS / 0.05
    assert runs_per_task(80, 0.05, 2) == 80 / (2 * TASKS_PER_WORKER)
    assert runs_per_task(3, 10.0, 8) == 1


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory):
    """The small sweep run through the CLI with 2 workers: (sweep, folder)."""
    folder = tmp_path_factory.mktemp("sweep")
    path = write_sweep(folder)
    assert main(["sweep", str(path), "--quiet", "--workers", "2"]) == 0
    return load_sweep(path), folder / "out"


def test_each_point_folder_is_the_results_folder_of_a_plain_run(local_sweep, tmp_path, capsys):
    sweep, out = local_sweep
    point = sweep.points[3]
    plain = run_experiment(point.config, out=tmp_path / "plain", workers=1, progress=False, report=False)
    folder = point_dir(out, point)
    runs = run_contents(folder, "runs/*/seed_*/*")
    assert len(runs) == 2 * 2 * 3
    assert_same_runs(runs, run_contents(plain, "runs/*/seed_*/*"))
    # The point folder is an ordinary results folder: report and table work on it.
    assert (folder / "summary.md").is_file() and (folder / "plots" / "learning_curves.png").is_file()
    assert main(["table", str(folder)]) == 0
    assert "PI²-KCCA" in capsys.readouterr().out


def test_results_do_not_depend_on_workers_or_task_size(local_sweep, tmp_path):
    sweep, out = local_sweep
    one = run_sweep(sweep, tmp_path / "one", workers=1, task_size=3, progress=False, report=False)
    assert_same_runs(run_contents(one), run_contents(out))


def test_an_interrupted_sweep_resumes_to_the_same_runs(local_sweep, tmp_path):
    sweep, out = local_sweep
    resumed = tmp_path / "resumed"
    shutil.copytree(out, resumed)
    # As a killed sweep leaves it: some runs missing, one half-written.
    first, last = point_dir(resumed, sweep.points[0]), point_dir(resumed, sweep.points[-1])
    shutil.rmtree(first / "runs" / "pi2-kcca")
    shutil.rmtree(run_store.run_dir(last, "pi2-cma", 1))
    (last / "runs" / "pi2-cma" / ".partial-seed_1-999").mkdir()
    kept = run_store.run_dir(last, "pi2-cma", 0) / "history.csv"
    kept_time = kept.stat().st_mtime_ns
    run_sweep(sweep, resumed, workers=2, progress=False, report=False)
    assert_same_runs(run_contents(resumed), run_contents(out))
    assert not list(resumed.rglob(".partial-*"))
    assert kept.stat().st_mtime_ns == kept_time  # finished runs are not redone


def test_a_folder_of_another_config_is_refused(local_sweep, tmp_path, capsys):
    sweep, out = local_sweep
    changed = write_sweep(tmp_path, updates=5, output=str(out))
    assert main(["sweep", str(changed), "--quiet"]) == 2
    assert "holds results of a different config (learner.updates: 4 there, 5 now)" in capsys.readouterr().err


def test_ray_backend_without_ray_is_one_clear_line(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(__import__("sys").modules, "ray", None)  # as if not installed
    path = write_sweep(tmp_path)
    assert main(["sweep", str(path), "--quiet", "--backend", "ray"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == 'pi2kcca-cli: error: --backend ray needs Ray, which is not installed: pip install "pi2kcca[ray]"'


def test_address_needs_the_ray_backend(tmp_path, capsys):
    assert main(["sweep", str(write_sweep(tmp_path)), "--address", "auto"]) == 2
    assert "--address: only with --backend ray" in capsys.readouterr().err


def test_sweep_json_lists_the_points(local_sweep):
    sweep, out = local_sweep
    saved = yaml.safe_load((out / "sweep.json").read_text())
    assert saved["parameters"] == ["learner.sigma", "learner.kcca.trate_max"]
    assert [p["name"] for p in saved["points"]] == [p.name for p in sweep.points]


def test_the_template_is_valid_and_documents_every_key():
    from pi2kcca.sweep_config import SeedsConfig, SweepConfig

    path = CONFIGS / "sweeps" / "template.yaml"
    assert len(load_sweep(path).points) == 4
    text = path.read_text()
    for key in list(SweepConfig.model_fields) + list(SeedsConfig.model_fields):
        assert f"\n{key}:" in text or f"  {key}:" in text or f"# {key}:" in text, key


def test_the_worked_example_is_valid():
    sweep = load_sweep(CONFIGS / "sweeps" / "scara_kcca_thresholds.yaml")
    assert sweep.runs == 9 * 2 * 30


def test_a_seed_gives_the_same_run_whatever_the_first_seed_of_its_sweep(local_sweep, tmp_path):
    sweep, out = local_sweep  # seeds 0 and 1
    later = load_sweep(write_sweep(tmp_path, seeds={"first_seed": 1, "count": 2}))
    assert later.points[0].config.seed_range == range(1, 3)
    shifted = run_sweep(later, tmp_path / "shifted", workers=1, progress=False, report=False)
    runs = run_contents(shifted)
    assert len(runs) == 4 * 2 * 2 * 3 and not [k for k in runs if "/seed_0/" in k]
    assert_same_runs({k: v for k, v in runs.items() if "/seed_1/" in k},
                     {k: v for k, v in run_contents(out).items() if "/seed_1/" in k})
