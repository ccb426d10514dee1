"""Property cases over mutated files (run by test_hypothesis_files.py, each in a
subprocess): URDFs with numbers, names, parents and bytes changed load as a Robot whose
kinematics are finite or raise UrdfError; configs with values changed make `validate`
exit 0 or 2 with one line, and a config that validates also runs."""
from __future__ import annotations

import contextlib
import io
import re
import tempfile
from pathlib import Path

import numpy as np
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

import pi2kcca
from pi2kcca.cli import main
from properties.api_cases import EXAMPLES, SETTINGS, finite, numbers

REPO = Path(__file__).resolve().parents[2]
URDFS = [(REPO / "robots" / f"{name}.urdf").read_bytes() for name in ("scara", "ur5")]
NUMBER = re.compile(rb"-?\d+(\.\d+)?(e-?\d+)?")
LINK_NAME = re.compile(rb'link="([^"]+)"')


@st.composite
def mutated_urdf(draw) -> bytes:
    """A packaged URDF with a few of: a number replaced by a hostile one, a parent link
    renamed (cycles, orphans), a byte replaced (non-UTF-8, broken XML), a cut."""
    text = draw(st.sampled_from(URDFS))
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["number", "parent", "byte", "cut", "duplicate"]))
        if kind == "number":
            spots = list(NUMBER.finditer(text))
            spot = spots[draw(st.integers(0, len(spots) - 1))]
            value = draw(st.sampled_from([b"nan", b"inf", b"-inf", b"1e308", b"-1e308", b"1e-320", b"",
                                          b"abc", str(draw(numbers)).encode()]))
            text = text[:spot.start()] + value + text[spot.end():]
        elif kind == "parent":
            links = LINK_NAME.findall(text)
            parents = list(re.finditer(rb'<parent link="([^"]+)"', text))
            if parents:
                spot = parents[draw(st.integers(0, len(parents) - 1))]
                new = draw(st.sampled_from(links))
                text = text[:spot.start(1)] + new + text[spot.end(1):]
        elif kind == "byte":
            at = draw(st.integers(0, len(text) - 1))
            text = text[:at] + bytes([draw(st.integers(0, 255))]) + text[at + 1:]
        elif kind == "cut":
            text = text[:draw(st.integers(0, len(text)))]
        else:  # a joint element repeated: duplicate names, two parents for one child
            joints = list(re.finditer(rb"<joint .*?</joint>", text, re.S))
            if joints:
                joint = joints[draw(st.integers(0, len(joints) - 1))]
                text = text[:joint.end()] + joint.group() + text[joint.end():]
    return text


@SETTINGS
@given(text=mutated_urdf(), base=st.none() | st.sampled_from(["base_link", "link1", "tool0", "base", "x"]),
       q=st.lists(numbers, min_size=0, max_size=7))
def urdf_mutations(text, base, q):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "robot.urdf"
        path.write_bytes(text)
        try:
            robot = pi2kcca.Robot.from_urdf(path, base=base)
        except pi2kcca.UrdfError as exc:
            assert "\n" not in str(exc)
            return
    repr(robot), robot.base_link, robot.tip_link, robot.joint_names  # all text, no decode error
    finite(robot.fk(np.zeros(robot.n_joints)))
    assert np.all(robot.limits.lower <= robot.limits.upper)
    try:
        finite(robot.fk(q), robot.jacobian(q))
    except pi2kcca.InvalidArgument:
        pass


CONFIG = yaml.safe_load((REPO / "configs" / "scara_via_one.yaml").read_text())
CONFIG["robot"]["urdf"] = str(REPO / "robots" / "scara.urdf")
CONFIG["learner"]["updates"] = 2
CONFIG["seeds"] = 1


def key_paths(node, prefix=()):
    if isinstance(node, dict):
        for key, value in node.items():
            yield prefix + (key,)
            yield from key_paths(value, prefix + (key,))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield prefix + (i,)
            yield from key_paths(value, prefix + (i,))


PATHS = list(key_paths(CONFIG))
values = st.one_of(numbers, st.integers(-10**12, 10**12), st.none(), st.booleans(), st.text(max_size=8),
                   st.lists(numbers, max_size=5), st.dictionaries(st.text(max_size=4), numbers, max_size=2))


@st.composite
def mutated_config(draw) -> dict:
    data = yaml.safe_load(yaml.safe_dump(CONFIG))
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(PATHS))
        node = data
        try:
            for key in path[:-1]:
                node = node[key]
            node[path[-1]] = draw(values)
        except (KeyError, IndexError, TypeError):  # an earlier mutation replaced a parent
            pass
    return data


def cli(*argv: str) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(list(argv))
    return code, err.getvalue()


@SETTINGS
@given(data=mutated_config())
def config_mutations(data):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "config.yaml"
        path.write_text(yaml.safe_dump(data))
        code, err = cli("validate", str(path))
        assert code in (0, 2), err
        assert err.count("\n") == (1 if code == 2 else 0), err


# A run takes about a second: fewer cases, each checking that what validates also runs.
@settings(SETTINGS, max_examples=max(5, EXAMPLES // 10))
@given(data=mutated_config())
def validated_configs_run(data):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "config.yaml"
        path.write_text(yaml.safe_dump(data))
        if cli("validate", str(path))[0] != 0:
            return
        code, err = cli("run", str(path), "--out", str(Path(folder) / "out"), "--quiet", "--workers", "1",
                        "--seeds", "1", "--updates", "2")
        assert code == 0, err


PROPERTIES = [urdf_mutations, config_mutations, validated_configs_run]
