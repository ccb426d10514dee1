"""The CLI's rough edges: negative numbers as option values, fit-demo's own folder, the
table command on folders that are not (yet) results, counts that agree with their noun."""
from __future__ import annotations

import subprocess
import sys
import numpy as np
import pytest

from conftest import CONFIGS
from pi2kcca.cli import attach_negative_values, main
from test_robot import scara_tool_point


def test_robot_accepts_negative_joint_values(capsys):
    assert main(["robot", "scara", "--joints", "-0.5,0.3,0,-0.01"]) == 0
    out = capsys.readouterr().out
    point = [float(v) for v in out.split("tool point (m): ")[1].split()[:3]]
    np.testing.assert_allclose(point, scara_tool_point([-0.5, 0.3, 0, -0.01]), atol=1e-6)


def test_a_negative_value_joins_only_the_option_before_it():
    assert attach_negative_values(["robot", "ur5", "--joints", "-0.5,0", "--tip", "tool0"]) == \
        ["robot", "ur5", "--joints=-0.5,0", "--tip", "tool0"]
    assert attach_negative_values(["run", "x.yaml", "--seeds", "-3"]) == ["run", "x.yaml", "--seeds=-3"]
    assert attach_negative_values(["--joints=-1", "-.5"]) == ["--joints=-1", "-.5"]


def test_a_negative_seed_count_is_a_clear_error(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["run", str(CONFIGS / "scara_via_one.yaml"), "--seeds", "-3"])
    assert exit_info.value.code == 2
    assert "must be between 1 and" in capsys.readouterr().err


def test_fit_demo_writes_into_its_own_folder_by_default(tmp_path):
    done = subprocess.run([sys.executable, "-m", "pi2kcca.cli", "fit-demo"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in (tmp_path / "results" / "fit-demo").iterdir()) == ["dmp_fit.csv", "dmp_fit.png"]
    assert not (tmp_path / "results" / "demo").exists()


def test_fit_demo_help_names_its_default_folder(capsys):
    with pytest.raises(SystemExit):
        main(["fit-demo", "--help"])
    assert "results/fit-demo" in capsys.readouterr().out


@pytest.mark.parametrize("make, message", [
    (lambda root: root / "missing", "missing: no such folder"),
    (lambda root: root, "not a results folder (no config.yaml"),
])
def test_table_on_a_folder_without_results_says_what_is_missing(tmp_path, capsys, make, message):
    assert main(["table", str(make(tmp_path))]) == 2
    err = capsys.readouterr().err
    assert message in err and "report" not in err and err.count("\n") == 1


def test_table_on_a_folder_without_summary_suggests_report(tmp_path, capsys):
    (tmp_path / "config.yaml").write_text("seeds: 1\n")
    assert main(["table", str(tmp_path)]) == 2
    assert "no summary.json yet (`pi2kcca-cli report" in capsys.readouterr().err


def test_validate_counts_agree_with_their_nouns(capsys):
    assert main(["validate", str(CONFIGS / "scara_via_one.yaml")]) == 0
    out = capsys.readouterr().out
    assert "1 via-point," in out and "4 DOFs" in out and "30 seeds × 100 updates" in out
