"""Config loading and validation: the shipped configs are valid; each class of bad input
(unknown key, wrong type, out of range, missing file, unsolvable IK) exits with code 2 and
one line naming the file and the key."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from conftest import CONFIGS, EXPERIMENT_CONFIGS, METHODS, PAPER_CONFIGS
from pi2kcca.cli import main
from pi2kcca.config import ConfigError, load_config
from pi2kcca.experiment import build

SHIPPED = EXPERIMENT_CONFIGS + PAPER_CONFIGS + ["template.yaml", "sensitivity/scara_via_one_trate_0.1.yaml",
                                "sensitivity/ur5_via_one_trate_0.1.yaml"]


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_configs_build(name):
    config = load_config(CONFIGS / name).with_overrides(methods=METHODS)
    experiment = build(config, CONFIGS / name)
    assert experiment.demonstration.shape[1] == experiment.robot.n_joints


@pytest.mark.parametrize("name", SHIPPED)
def test_validate_command_accepts_shipped_configs(name, capsys):
    assert main(["validate", str(CONFIGS / name)]) == 0
    assert "valid" in capsys.readouterr().out


def test_ur5_start_and_goal_joints_reach_the_paper_points():
    experiment = build(load_config(CONFIGS / "ur5_via_one.yaml").with_overrides(methods=["pi2"]))
    tool = experiment.tool_path(experiment.demonstration[[0, -1]])["tool"]
    np.testing.assert_allclose(tool, [[0.08388, -0.17509, 0.60131], [0.09123, -0.63098, -0.29622]], atol=1e-6)


def test_paths_are_relative_to_the_config_and_numbers_read_as_yaml_1_2():
    config = load_config(CONFIGS / "scara_via_one.yaml")
    assert Path(config.robot.urdf) == (CONFIGS.parent / "robots" / "scara.urdf").resolve()
    assert config.task.via_points[0].weight == 1e8  # written "1e8" in the file
    assert config.learner.sigma == [10.0]
    assert config.learner.kcca.trate_max == 0.4  # default filled in


def write_variant(tmp_path: Path, change) -> Path:
    """scara_via_one.yaml with `change(data)` applied, beside a copy of its URDF path."""
    data = yaml.safe_load((CONFIGS / "scara_via_one.yaml").read_text())
    data["robot"]["urdf"] = str(CONFIGS.parent / "robots" / "scara.urdf")
    data["task"]["via_points"][0]["weight"] = 1e8
    data["learner"]["methods"] = METHODS
    change(data)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _set(keys, value):
    def change(data):
        node = data
        for key in keys[:-1]:
            node = node[key]
        node[keys[-1]] = value
    return change


BAD_CONFIGS = {
    "unknown key": (_set(["task", "via_points", 0, "colour"], "red"), "task.via_points[0].colour: unknown key"),
    "wrong type": (_set(["learner", "rollouts"], "ten"), "learner.rollouts: input should be a valid integer"),
    "out of range": (_set(["task", "via_points", 0, "time"], 0.7),
                     "task.via_points[0].time: must be within (0, duration] = (0, 0.5] s, got 0.7"),
    "zero via time": (_set(["task", "via_points", 0, "time"], 0.0),
                      "task.via_points[0].time: must be within (0, duration] = (0, 0.5] s, got 0"),
    "negative": (_set(["task", "goal_weight"], -1.0), "task.goal_weight: input should be greater than or equal to 0"),
    "missing file": (_set(["robot", "urdf"], "nowhere.urdf"), "robot.urdf: file not found"),
    "missing key": (lambda data: data["dmp"].pop("duration"), "dmp.duration: required key is missing"),
    "joint count": (_set(["demonstration", "goal", "joints"], [0.1, 0.2]), "demonstration.goal.joints: has 2 values"),
    "unreachable": (_set(["demonstration", "goal"], {"space": "cartesian", "position": [1.0, 0.0, 0.0],
                                                      "ik_seed": [0.1, 0.1, 0.0, 0.0]}),
                    "demonstration.goal.position: no IK solution"),
}


@pytest.mark.parametrize("case", list(BAD_CONFIGS))
@pytest.mark.parametrize("command", ["validate", "run"])
def test_bad_config_exits_2_with_one_line_naming_the_key(case, command, tmp_path, capsys):
    change, expected = BAD_CONFIGS[case]
    path = write_variant(tmp_path, change)
    assert main([command, str(path), "--out", str(tmp_path / "out")][: 2 if command == "validate" else 4]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert f"{path}: {expected}" in err
    assert not (tmp_path / "out").exists()


def test_yaml_syntax_error_names_the_line(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("dmp:\n  duration: [0.5\n")
    with pytest.raises(ConfigError, match=r"broken.yaml: line \d+: invalid YAML"):
        load_config(path)


def test_relations_between_keys(tmp_path):
    path = write_variant(tmp_path, _set(["learner", "kcca"], {"trate_min": 0.5, "trate_max": 0.3}))
    with pytest.raises(ConfigError, match="learner.kcca.trate_min: must not exceed"):
        load_config(path)
    path = write_variant(tmp_path, lambda data: data["demonstration"]["goal"].update(position=[0, 0, 0]))
    with pytest.raises(ConfigError, match="demonstration.goal.position: not allowed when space is joint"):
        load_config(path)


@pytest.mark.parametrize("change, expected", [
    (_set(["learner", "methods"], ["pi2-coupled", "pi2-wobbly"]), "learner.methods[1]: input should be"),
    (_set(["learner", "coupling"], {"reference_joint": -1}), "learner.coupling.reference_joint: input should be greater"),
    (_set(["learner", "cma"], {"evolution_path": {"decay": 1.0}}), "learner.cma.evolution_path.decay: input should be less"),
    (_set(["learner", "cma"], {"learning_rate": 0.95, "evolution_path": {"enabled": True, "learning_rate": 0.1}}),
     "learner.cma.evolution_path.learning_rate: plus learner.cma.learning_rate must not exceed 1"),
])
def test_coupled_and_path_options_are_validated(change, expected, tmp_path):
    with pytest.raises(ConfigError, match=expected.replace("[", r"\[").replace("]", r"\]")):
        load_config(write_variant(tmp_path, change))


def test_coupling_reference_joint_must_be_a_joint(tmp_path):
    path = write_variant(tmp_path, _set(["learner", "coupling"], {"reference_joint": 4}))
    with pytest.raises(ConfigError, match="learner.coupling.reference_joint: must be below the number of DOFs"):
        build(load_config(path), path)


def test_guidance_is_not_listed_with_a_guided_method(tmp_path):
    path = write_variant(tmp_path, lambda data: data["learner"].update(guidance="kcca", methods=["pi2-kcca"]))
    with pytest.raises(ConfigError, match="learner.guidance: is part of method pi2-kcca"):
        load_config(path)
    path = write_variant(tmp_path, _set(["learner", "guidance"], "pcm"))
    with pytest.raises(ConfigError, match="learner.guidance: input should be"):
        load_config(path)


@pytest.mark.parametrize("name", EXPERIMENT_CONFIGS)
def test_paper_regime_differs_from_the_default_only_where_its_file_says(name):
    default = load_config(CONFIGS / name).model_dump()
    paper = load_config(CONFIGS / "paper" / name).model_dump()
    assert paper["learner"].pop("noise") == "per_step" and default["learner"].pop("noise") == "per_rollout"
    for d, p in zip(default["task"].pop("via_points"), paper["task"].pop("via_points")):
        assert (d.pop("weight"), p.pop("weight")) == (1e8, 1e12)  # 1e8 per cm² is 1e12 per m²
        assert d == p
    assert paper.pop("name") == "paper_" + default.pop("name")
    assert paper["report"]["early_update"] == 20 and paper["report"]["paper_experiment"] is not None
    assert paper.pop("output").endswith(f"results/paper/{Path(name).stem}")
    default.pop("output")
    assert paper == default
