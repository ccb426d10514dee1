"""Regression tests of URDF input that used to crash the process or leak a Python
exception of the wrong type. Cases that crashed run in a subprocess, so that a
regression fails the test instead of killing pytest."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import pi2kcca
from conftest import CONFIGS, REPO

SCARA = (REPO / "robots" / "scara.urdf").read_text()


def scara_with_a_cycle() -> str:
    """The SCARA with base_link's child joint hung on tool0: link1 → … → tool0 → link1."""
    return SCARA.replace('<parent link="base_link"/>', '<parent link="tool0"/>', 1)


def serial_chain(joints: int) -> str:
    links = "".join(f"<link name='l{i}'/>" for i in range(joints + 1))
    chain = "".join(f"<joint name='j{i}' type='revolute'><parent link='l{i}'/><child link='l{i + 1}'/>"
                    f"<axis xyz='0 0 1'/><limit lower='-1' upper='1' velocity='1' effort='0'/></joint>"
                    for i in range(joints))
    return f"<robot name='r'>{links}{chain}</robot>"


def in_subprocess(code: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=300)


LOAD = """
import sys, pi2kcca
try:
    pi2kcca.Robot.from_urdf(sys.argv[1], base=sys.argv[2] or None)
except pi2kcca.UrdfError as exc:
    print("UrdfError:", exc)
"""


@pytest.mark.parametrize("name, text, base, message", [
    ("cycle", scara_with_a_cycle(), "link1", "the links form a cycle through link 'link1'"),
    ("long", serial_chain(12_000), "", "links, more than the 10000 a model may have"),
])
def test_cycles_and_huge_chains_are_a_urdf_error_not_a_crash(tmp_path, name, text, base, message):
    path = tmp_path / f"{name}.urdf"
    path.write_text(text)
    done = in_subprocess(LOAD, str(path), base)
    assert done.returncode == 0, done.stderr
    assert message in done.stdout


def test_a_config_with_a_cyclic_urdf_fails_validate_with_exit_2(tmp_path):
    (tmp_path / "cycle.urdf").write_text(scara_with_a_cycle())
    config = (CONFIGS / "scara_via_one.yaml").read_text()
    config = config.replace("../robots/scara.urdf", str(tmp_path / "cycle.urdf")).replace("base: base_link", "base: link1")
    (tmp_path / "config.yaml").write_text(config)
    done = subprocess.run([sys.executable, "-m", "pi2kcca.cli", "validate", str(tmp_path / "config.yaml")],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 2, done.stderr
    assert done.stderr.count("\n") == 1 and "the links form a cycle" in done.stderr


def test_names_that_are_not_utf8_are_a_urdf_error(tmp_path):
    path = tmp_path / "latin1.urdf"
    path.write_bytes(SCARA.replace("base_link", "b\xe4se_link").encode("latin-1"))
    with pytest.raises(pi2kcca.UrdfError, match=r"link name 'b\\xE4se_link' is not UTF-8 text"):
        pi2kcca.Robot.from_urdf(path)


def test_utf8_names_load_and_show(tmp_path):
    robot = pi2kcca.Robot.from_urdf_string(SCARA.replace("base_link", "bäse_link"))
    assert robot.base_link == "bäse_link" and "bäse_link" in repr(robot)


@pytest.mark.parametrize("path, message", [
    ("/dev/zero", "not a regular file"),
    (str(REPO / "robots"), "not a regular file"),
    (str(REPO / "robots" / "scara.urdf") + "\0.junk", "NUL byte"),
])
def test_devices_folders_and_nul_paths_are_refused(path, message):
    with pytest.raises(pi2kcca.UrdfError, match=message):
        pi2kcca.Robot.from_urdf(path)


def test_a_file_beyond_the_size_limit_is_refused_before_parsing(tmp_path):
    path = tmp_path / "huge.urdf"
    with path.open("w") as file:
        file.write(SCARA)
        file.truncate(17 << 20)  # sparse: 17 MiB without writing them
    with pytest.raises(pi2kcca.UrdfError, match="too large for a URDF"):
        pi2kcca.Robot.from_urdf(path)


def test_a_limit_with_lower_above_upper_is_refused():
    text = SCARA.replace('lower="-2.6" upper="2.6"', 'lower="2.6" upper="-2.6"')
    with pytest.raises(pi2kcca.UrdfError, match="joint 'q2' has limit lower = 2.6.* above upper"):
        pi2kcca.Robot.from_urdf_string(text)


def test_fk_that_would_overflow_is_an_invalid_argument():
    # Two prismatic joints along x at 1e308 each: the tool point would be inf.
    slide = "<axis xyz='1 0 0'/><limit lower='-1' upper='1' velocity='1' effort='0'/>"
    robot = pi2kcca.Robot.from_urdf_string(
        "<robot name='r'><link name='a'/><link name='b'/><link name='c'/>"
        f"<joint name='s1' type='prismatic'><parent link='a'/><child link='b'/>{slide}</joint>"
        f"<joint name='s2' type='prismatic'><parent link='b'/><child link='c'/>{slide}</joint></robot>")
    for call in (robot.fk, robot.fk_frame, robot.jacobian):
        with pytest.raises(pi2kcca.InvalidArgument, match="too large"):
            call([1e308, 1e308])
    with pytest.raises(pi2kcca.InvalidArgument, match="too large"):
        robot.fk_batch([[1.0, 2.0], [1e308, 1e308]])
    assert robot.fk([1.0, 2.0]).tolist() == [3.0, 0.0, 0.0]
