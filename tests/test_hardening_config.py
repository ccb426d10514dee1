"""Config input that `validate` used to accept (or crash on) while `run` then failed:
every case is refused by the config layer with exit code 2 and one line naming the file
and the key path."""
from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from conftest import CONFIGS, METHODS
from pi2kcca.cli import main

BASE = CONFIGS / "scara_via_one.yaml"


def variant(tmp_path: Path, keys: tuple, value) -> Path:
    """scara_via_one.yaml (URDF path made absolute) with the value at `keys` replaced."""
    data = yaml.safe_load(BASE.read_text())
    data["robot"]["urdf"] = str(CONFIGS.parent / "robots" / "scara.urdf")
    data["learner"]["methods"] = METHODS
    node = data
    for key in keys[:-1]:
        node = node[key]
    node[keys[-1]] = value
    path = tmp_path / "variant.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def validate(path: Path, capsys) -> str:
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert str(path) in err
    return err


@pytest.mark.parametrize("keys, value, message", [
    (("dmp", "duration"), math.inf, "dmp.duration: input should be a finite number"),
    (("dmp", "duration"), 1e300, "dmp.dt: gives duration/dt = 1e+303 steps, more than the 1000000 allowed"),
    (("dmp", "dt"), 1e-9, "dmp.dt: gives duration/dt = 5e+08 steps"),
    (("dmp", "dt"), 1e-8, "dmp.dt: gives duration/dt = 5e+07 steps"),
    (("demonstration", "start", "joints"), [math.nan, 0, 0, 0], "demonstration.start.joints[0]: input should be a finite number"),
    (("demonstration", "goal", "joints"), [1e300, 0, 0, 0], "demonstration.goal.joints[0]: input should be less than or equal to 1000000"),
    (("dmp", "alpha_z"), 1e6, "dmp.alpha_z: 1e+06 is too stiff for dt/duration = 0.002"),
    (("dmp", "alpha_z"), 1e7, "dmp.alpha_z: input should be less than or equal to 1000000"),
    (("learner", "sigma"), 1e300, "learner.sigma[0]: input should be less than or equal to 1000000"),
    (("task", "via_points", 0, "target"), [1e308, 0, 0], "task.via_points[0].target[0]: input should be less than"),
    (("task", "via_points", 0, "target"), [math.nan, 0, 0], "task.via_points[0].target[0]: input should be a finite number"),
    (("learner", "kcca"), {"n_max": 3}, "learner.kcca.n_max: input should be greater than or equal to 7"),
    (("task", "goal_weight"), 1e300, "task.goal_weight: input should be less than or equal to 1000000000000000"),
    (("seeds",), 10**9, "seeds: input should be less than or equal to 100000"),
])
def test_out_of_range_values_are_refused_by_validate(tmp_path, capsys, keys, value, message):
    if keys[:2] == ("demonstration", "goal"):
        # The SCARA experiment's goal is Cartesian; a joint goal is what the case needs.
        path = variant(tmp_path, ("demonstration", "goal"), {"space": "joint", "joints": value})
    else:
        path = variant(tmp_path, keys, value)
    assert message in validate(path, capsys)


def test_a_run_beyond_the_memory_budget_is_refused(tmp_path, capsys):
    # 10000 rollouts × 501 steps × 4 DOFs × 10 basis functions of per-step noise: 1.6 GB
    # of noise alone, beyond the 2 GB budget with the rest of a run.
    path = variant(tmp_path, ("learner", "rollouts"), 10_000)
    data = yaml.safe_load(path.read_text())
    data["learner"]["noise"] = "per_step"
    path.write_text(yaml.safe_dump(data))
    assert "learner: one run would hold about 2.24 GB" in validate(path, capsys)


def test_template_documents_the_kcca_minimum():
    assert "n_max: 100                # most noise samples kept for KCCA (7 … 5000" in (CONFIGS / "template.yaml").read_text()


def test_utf16_and_latin1_files_are_refused(tmp_path, capsys):
    text = BASE.read_text().replace("../robots", str(CONFIGS.parent / "robots"))
    utf16 = tmp_path / "utf16.yaml"
    utf16.write_bytes(text.encode("utf-16"))
    assert "line 1: not UTF-8 text (byte 0xFF)" in validate(utf16, capsys)
    latin1 = tmp_path / "latin1.yaml"
    latin1.write_bytes(text.encode().replace(b"name: scara_via_one", b"name: sc\xe4ra"))
    line = text[:text.index("name: scara_via_one")].count("\n") + 1
    assert f"line {line}: not UTF-8 text (byte 0xE4)" in validate(latin1, capsys)


def test_deep_nesting_is_refused(tmp_path, capsys):
    path = tmp_path / "deep.yaml"
    path.write_text("name: " + "[" * 5000 + "]" * 5000 + "\n")
    assert "nested more than 50 levels deep" in validate(path, capsys)


def test_a_huge_file_is_refused_before_parsing(tmp_path, capsys):
    path = tmp_path / "huge.yaml"
    with path.open("w") as file:
        file.write("unknown: [" + "1, " * 3_000_000 + "1]\n")
    assert "bytes, more than the 1048576 allowed" in validate(path, capsys)


def test_a_path_with_a_nul_byte_is_refused(capsys):
    assert main(["validate", str(BASE) + "\0.junk"]) == 2
    assert "the path contains a NUL byte" in capsys.readouterr().err


def csv_config(tmp_path: Path, rows: list[str]) -> Path:
    (tmp_path / "demo.csv").write_text("\n".join(rows) + "\n")
    data = yaml.safe_load(BASE.read_text())
    data["robot"]["urdf"] = str(CONFIGS.parent / "robots" / "scara.urdf")
    data["demonstration"] = {"kind": "csv", "csv": str(tmp_path / "demo.csv")}
    path = tmp_path / "csv.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_a_csv_with_nan_names_the_row_and_column(tmp_path, capsys):
    rows = ["q1,q2,q3,q4"] + ["0,0,0,0"] * 501
    rows[200] = "0,nan,0,0"
    err = validate(csv_config(tmp_path, rows), capsys)
    # rows[200] is the file's line 201 (line 1 names the columns).
    assert "demonstration.csv: " in err and "demo.csv: line 201, column 2: nan is not a finite number within ±1e+06" in err


def test_a_csv_of_the_wrong_length_says_so(tmp_path, capsys):
    err = validate(csv_config(tmp_path, ["0,0,0,0"] * 400), capsys)
    assert "must hold 501 rows (duration/dt + 1), has 400" in err


def test_a_csv_that_is_not_utf8_is_refused(tmp_path, capsys):
    path = csv_config(tmp_path, ["0,0,0,0"] * 501)
    (tmp_path / "demo.csv").write_bytes(b"q\xe4,q2,q3,q4\n" + b"0,0,0,0\n" * 501)
    assert "not UTF-8 text (byte 0xE4)" in validate(path, capsys)
