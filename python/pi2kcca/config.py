"""Experiment configuration: typed, validated models of the YAML file that
``pi2kcca-cli run`` reads (every key is documented in ``configs/template.yaml``).

Validation happens in three passes, each naming the key path of what is wrong:
1. YAML syntax and types, ranges and unknown keys (pydantic, ``extra="forbid"``, strict
   types so that ``"10"`` is not silently read as 10);
2. relations between keys that need no robot (:func:`check_relations`), e.g. a via time
   within the movement;
3. sizes that need the robot and the demonstration (``experiment.build``), e.g. as many
   joints in the goal as the robot has.

Paths in the file are relative to the file; after loading they are absolute.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Annotated, Any, Literal, Optional, Union

import yaml
from pydantic import BaseModel, BeforeValidator, ConfigDict, Discriminator, Field, Tag, ValidationError
from pydantic import ValidationInfo
from pydantic import field_validator

from .config_errors import ConfigError, format_pydantic_error
from .config_limits import (MAX_BASIS, MAX_CONFIG_BYTES, MAX_KCCA_SAMPLES, MAX_SEEDS, MAX_STEPS, MAX_YAML_DEPTH,
                            CostWeight, Eigenvalue, Gain, Joints, PositiveCostWeight,
                            PositiveFloat, Quaternion, Sigma, Vector3)

METHODS = ("pi2", "pi2-cma", "pi2bb", "pi2-kcca", "pi2-kcca-shuffled", "pi2-coupled", "pi2-block")
Method = Literal["pi2", "pi2-cma", "pi2bb", "pi2-kcca", "pi2-kcca-shuffled", "pi2-coupled", "pi2-block"]
# The methods that explore with KCCA guidance (and read learner.kcca).
GUIDED_METHODS = ("pi2-kcca", "pi2-kcca-shuffled")


def _scalar_as_list(value: Any) -> Any:
    """A single number stands for the same value on every DOF."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return [value]
    return value


class Strict(BaseModel):
    """Base of every config section: unknown keys, loose types and non-finite numbers
    (.inf, .nan) are errors."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True, allow_inf_nan=False)


class RobotConfig(Strict):
    urdf: str
    base: Optional[str] = None
    tip: Optional[str] = None

    @field_validator("urdf")
    @classmethod
    def _urdf_exists(cls, value: str, info: ValidationInfo) -> str:
        return _existing_file(value, info)


class DmpConfig(Strict):
    n_basis: int = Field(10, ge=1, le=MAX_BASIS)
    duration: PositiveFloat
    dt: PositiveFloat = 0.001
    alpha_z: Gain = 25.0
    beta_z: Optional[Gain] = None
    phase_end: float = Field(0.01, gt=0, lt=1)
    forcing_scaling: Literal["goal_minus_start", "none"] = "goal_minus_start"
    fit_method: Literal["lwr", "least_squares"] = "lwr"
    # joint: a DMP of the joints; task: a pose DMP of the tool (position + orientation),
    # followed by IK per step (docs/design.md §2, "learning in task space").
    space: Literal["joint", "task"] = "joint"


class PointConfig(Strict):
    """A start or goal: joint values, or a tool position solved by IK from a seed."""

    space: Literal["joint", "cartesian"]
    joints: Optional[Joints] = None
    position: Optional[Vector3] = None
    ik_seed: Optional[Joints] = None


class DemonstrationConfig(Strict):
    kind: Literal["minimum_jerk", "csv"] = "minimum_jerk"
    start: Optional[PointConfig] = None
    goal: Optional[PointConfig] = None
    csv: Optional[str] = None

    @field_validator("csv")
    @classmethod
    def _csv_exists(cls, value: Optional[str], info: ValidationInfo) -> Optional[str]:
        return None if value is None else _existing_file(value, info)


# `demonstration` is one mapping or a list of them (several demonstrations of the skill,
# one DMP fitted to all). The tags only route validation; they are not config keys, so
# error locations leave them out.
_ONE, _SEVERAL = "one demonstration", "several demonstrations"
Demonstrations = Annotated[
    Union[Annotated[DemonstrationConfig, Tag(_ONE)],
          Annotated[list[DemonstrationConfig], Tag(_SEVERAL), Field(min_length=1)]],
    Discriminator(lambda value: _SEVERAL if isinstance(value, list) else _ONE)]


class ViaPointConfig(Strict):
    time: float  # range checked against dmp.duration in check_relations, one message for both ends
    space: Literal["joint", "cartesian"] = "cartesian"
    target: Joints
    weight: PositiveCostWeight
    # A via pose (dmp.space task, space cartesian): the tool's orientation (x, y, z, w) at
    # `time`, with its weight per rad² of the relative rotation's angle.
    orientation: Optional[Quaternion] = None
    orientation_weight: Optional[PositiveCostWeight] = None


class TaskConfig(Strict):
    via_points: list[ViaPointConfig] = []
    acceleration_weight: CostWeight
    goal_weight: CostWeight
    goal_velocity_weight: CostWeight = 0.0
    control_weight: CostWeight
    joint_limit_weight: CostWeight = 0.0


class EvolutionPathConfig(Strict):
    enabled: bool = False
    learning_rate: float = Field(0.1, gt=0, lt=1)
    decay: float = Field(0.7, ge=0, lt=1)


class CmaConfig(Strict):
    learning_rate: float = Field(0.5, gt=0, le=1)
    min_relative_eigenvalue: float = Field(1e-3, ge=0, lt=1)
    min_eigenvalue: Eigenvalue = 1e-10
    max_eigenvalue: Eigenvalue = 1e12
    evolution_path: EvolutionPathConfig = EvolutionPathConfig()


class CouplingConfig(Strict):
    reference_joint: int = Field(0, ge=0)


class KccaConfig(Strict):
    trate_max: float = Field(0.4, ge=0, le=1)
    trate_min: float = Field(0.2, ge=0, le=1)
    n_max: int = Field(100, ge=7, le=MAX_KCCA_SAMPLES)
    kappa: Gain = 0.01
    reference_joint: int = Field(0, ge=0)
    significance: float = Field(0.05, gt=0, lt=1)
    recorded_steps: int = Field(10, ge=1, le=MAX_STEPS)
    diagnostic_permutations: int = Field(10, ge=0, le=1000)


class LearnerConfig(Strict):
    methods: list[Method] = Field(["pi2", "pi2-cma", "pi2-kcca"], min_length=1)
    rollouts: int = Field(10, ge=2, le=10_000)
    updates: int = Field(100, ge=1, le=1_000_000)
    sigma: Annotated[list[Sigma], BeforeValidator(_scalar_as_list), Field(min_length=1, max_length=1000)]
    noise: Literal["per_rollout", "per_step"] = "per_rollout"
    h: Gain = 10.0
    covariance: Literal["default", "decay", "adapt"] = "default"
    decay: float = Field(0.99, gt=0, le=1)
    reuse: int = Field(0, ge=0)
    cma: CmaConfig = CmaConfig()
    kcca: KccaConfig = KccaConfig()
    coupling: CouplingConfig = CouplingConfig()
    guidance: Literal["none", "kcca", "kcca-shuffled"] = "none"


class ReportConfig(Strict):
    """Settings of the report only: changing them changes no run (docs/design.md §3)."""

    # A via-point the final movement misses by more than this gets a convergence note.
    via_tolerance_mm: PositiveFloat = 1.0      # Cartesian via-points, in mm
    via_tolerance_joint: PositiveFloat = 0.01  # joint-space via-points, in rad (m for prismatic)
    via_tolerance_deg: PositiveFloat = 1.0     # the orientation of via poses, in degrees
    early_update: int = Field(20, ge=1)  # the early horizon of the reduction rate (capped at updates)
    paper_experiment: Optional[Literal[1, 2, 3]] = None  # the paper's experiment shown beside


class ExperimentConfig(Strict):
    """A whole experiment: one robot, demonstration and task; several methods × seeds."""

    name: Optional[str] = None
    robot: Optional[RobotConfig] = None
    dmp: DmpConfig
    demonstration: Demonstrations
    task: TaskConfig
    learner: LearnerConfig
    seeds: int = Field(30, ge=1, le=MAX_SEEDS)
    first_seed: int = Field(0, ge=0)
    output: Optional[str] = None
    report: ReportConfig = ReportConfig()

    @property
    def seed_range(self) -> range:
        """The experiment's seeds: first_seed … first_seed + seeds − 1."""
        return range(self.first_seed, self.first_seed + self.seeds)

    @field_validator("output")
    @classmethod
    def _output_absolute(cls, value: Optional[str], info: ValidationInfo) -> Optional[str]:
        return None if value is None else str(_base_dir(info) / value)

    @property
    def demonstrations(self) -> list[DemonstrationConfig]:
        """The demonstration(s) as a list, with the key path of each."""
        demo = self.demonstration
        return demo if isinstance(demo, list) else [demo]

    def demonstration_key(self, index: int) -> str:
        """``demonstration`` for a single one, ``demonstration[i]`` in a list."""
        return f"demonstration[{index}]" if isinstance(self.demonstration, list) else "demonstration"

    def with_overrides(self, **changes: Any) -> "ExperimentConfig":
        """A copy with learner or top-level values replaced (the CLI's --seeds etc.);
        the result is validated again."""
        data = self.model_dump()
        learner_keys = {"methods", "updates"}
        for key, value in changes.items():
            if value is None:
                continue
            (data["learner"] if key in learner_keys else data)[key] = value
        return ExperimentConfig.model_validate(data, context={"base_dir": Path("/")})


def _base_dir(info: ValidationInfo) -> Path:
    return Path((info.context or {}).get("base_dir", "."))


def _existing_file(value: str, info: ValidationInfo) -> str:
    path = (_base_dir(info) / value).resolve()
    if not path.is_file():
        raise ValueError(f"file not found: {path}")
    return str(path)


class _YamlLoader(yaml.SafeLoader):
    """Safe YAML that also reads ``1e8`` as a number (YAML 1.2; PyYAML's 1.1 rules
    want ``1.0e+8`` and would hand over the string "1e8")."""


_YamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def load_config(path: Path | str) -> ExperimentConfig:
    """Reads and validates a config file; raises ConfigError (a BadInput) naming the file
    and the key path of the first problem."""
    path = Path(path)
    return parse_config(load_yaml(path), path)


def load_yaml(path: Path) -> Any:
    """The YAML data of a file; raises ConfigError naming the file on unreadable files,
    files beyond MAX_CONFIG_BYTES (refused before reading), text that is not UTF-8,
    nesting beyond MAX_YAML_DEPTH and bad syntax."""
    text = read_text_file(path, MAX_CONFIG_BYTES)
    try:
        data = yaml.load(text, Loader=_YamlLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}: " if mark else ""
        raise ConfigError(path, None, f"{where}invalid YAML: {getattr(exc, 'problem', exc)}") from None
    except RecursionError:  # nesting deep enough to exhaust the composer's stack
        raise ConfigError(path, None, f"nested more than {MAX_YAML_DEPTH} levels deep") from None
    if _depth(data) > MAX_YAML_DEPTH:
        raise ConfigError(path, None, f"nested more than {MAX_YAML_DEPTH} levels deep")
    return data


def read_text_file(path: Path, max_bytes: int) -> str:
    """A regular file's text as UTF-8 (a UTF-8 byte order mark is allowed); raises
    ConfigError naming the file when it cannot be read, is larger than ``max_bytes``
    (checked before reading) or is not UTF-8."""
    try:
        if "\0" in str(path):
            raise ConfigError(path, None, "the path contains a NUL byte")
        if not path.is_file():
            raise ConfigError(path, None, "cannot read: not a regular file" if path.exists()
                              else "cannot read: No such file or directory")
        size = path.stat().st_size
        if size > max_bytes:
            raise ConfigError(path, None, f"{size} bytes, more than the {max_bytes} allowed")
        with path.open("rb") as file:
            raw = file.read(max_bytes + 1)
    except OSError as exc:
        raise ConfigError(path, None, f"cannot read: {exc.strerror}") from None
    if len(raw) > max_bytes:
        raise ConfigError(path, None, f"more than the {max_bytes} bytes allowed")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise ConfigError(path, None, f"line {line}: not UTF-8 text (byte 0x{raw[exc.start]:02X})") from None


def _depth(data: Any) -> int:
    """Nesting depth of parsed YAML, without recursion (YAML anchors may share nodes)."""
    deepest, stack = 0, [(data, 1)]
    while stack:
        node, depth = stack.pop()
        if isinstance(node, (dict, list)):
            deepest = max(deepest, depth)
            if depth <= MAX_YAML_DEPTH:
                stack.extend((child, depth + 1) for child in (node.values() if isinstance(node, dict) else node))
    return deepest


def parse_config(data: Any, path: Path) -> ExperimentConfig:
    """Validates already-parsed YAML data that came from ``path``."""
    if not isinstance(data, dict):
        raise ConfigError(path, None, "the file must be a mapping of keys (robot, dmp, ...)")
    try:
        config = ExperimentConfig.model_validate(data, context={"base_dir": path.resolve().parent})
    except ValidationError as exc:
        error = dict(exc.errors()[0])
        error["loc"] = tuple(part for part in error["loc"] if part not in (_ONE, _SEVERAL))
        location, message = format_pydantic_error(error)
        raise ConfigError(path, location, message) from None
    problems = check_relations(config)
    if problems:
        raise ConfigError(path, *problems[0])
    return config


def check_relations(config: ExperimentConfig) -> list[tuple[str, str]]:
    """Problems between keys that need no robot, as (key path, message)."""
    problems: list[tuple[str, str]] = []
    dmp, task, learner = config.dmp, config.task, config.learner
    if dmp.dt >= dmp.duration:
        problems.append(("dmp.dt", "must be smaller than dmp.duration"))
    elif dmp.duration / dmp.dt + 1 > MAX_STEPS:
        problems.append(("dmp.dt", f"gives duration/dt = {dmp.duration / dmp.dt:.3g} steps, more than the "
                                   f"{MAX_STEPS} allowed"))
    elif not euler_is_stable(dmp.alpha_z, dmp.beta_z or dmp.alpha_z / 4, dmp.dt / dmp.duration):
        problems.append(("dmp.alpha_z", f"{dmp.alpha_z:g} is too stiff for dt/duration = "
                                        f"{dmp.dt / dmp.duration:.3g}: the integration would diverge"))
    if dmp.space == "task" and config.robot is None:
        problems.append(("dmp.space", "task needs a robot (key robot) for its IK"))
    if dmp.space == "task" and isinstance(config.demonstration, list):
        problems.append(("demonstration", "dmp.space task takes one demonstration, not a list"))
    for i, via in enumerate(task.via_points):
        problems += _orientation_problems(via, dmp.space, f"task.via_points[{i}]")
        if not 0 < via.time <= dmp.duration:
            problems.append((f"task.via_points[{i}].time",
                             f"must be within (0, duration] = (0, {dmp.duration:g}] s, got {via.time:g}"))
        if via.space == "cartesian" and config.robot is None:
            problems.append((f"task.via_points[{i}].space", "cartesian needs a robot (key robot)"))
    for i, demo in enumerate(config.demonstrations):
        problems += _demonstration_problems(demo, config.robot is not None, config.demonstration_key(i))
    if len(set(learner.methods)) != len(learner.methods):
        problems.append(("learner.methods", "each method may appear once"))
    if learner.reuse >= learner.rollouts:
        problems.append(("learner.reuse", "must be smaller than learner.rollouts"))
    if learner.kcca.trate_min > learner.kcca.trate_max:
        problems.append(("learner.kcca.trate_min", "must not exceed learner.kcca.trate_max"))
    if learner.cma.min_eigenvalue >= learner.cma.max_eigenvalue:
        problems.append(("learner.cma.min_eigenvalue", "must be below learner.cma.max_eigenvalue"))
    guided = [m for m in learner.methods if m in GUIDED_METHODS]
    if learner.guidance != "none" and guided:
        problems.append(("learner.guidance", f"is part of method {guided[0]}; with guidance "
                         f"{learner.guidance} list its base method pi2-cma instead"))
    path = learner.cma.evolution_path
    if path.enabled and learner.cma.learning_rate + path.learning_rate > 1:
        problems.append(("learner.cma.evolution_path.learning_rate",
                         "plus learner.cma.learning_rate must not exceed 1"))
    return problems


def _orientation_problems(via: ViaPointConfig, space: str, where: str) -> list[tuple[str, str]]:
    """A via pose's orientation: task space and a Cartesian via-point only, with its weight."""
    if via.orientation is None:
        return [(f"{where}.orientation_weight", "only allowed with orientation")] if via.orientation_weight else []
    if space != "task":
        return [(f"{where}.orientation", "needs dmp.space: task (a via pose is learned in task space)")]
    if via.space != "cartesian":
        return [(f"{where}.orientation", "needs space: cartesian")]
    if not any(via.orientation):
        return [(f"{where}.orientation", "must not be the zero quaternion")]
    if via.orientation_weight is None:
        return [(f"{where}.orientation_weight", "required with orientation")]
    return []


def euler_is_stable(alpha_z: float, beta_z: float, dt_over_tau: float) -> bool:
    """Whether the DMP's semi-implicit Euler step (the core's) is stable: with x = h·α_z
    and h = dt/τ, the step's eigenvalues lie inside the unit circle iff x < 2 and
    x·(2 + h·β_z) < 4 (Jury's conditions on its 2 × 2 matrix; the core checks the same)."""
    x = dt_over_tau * alpha_z
    return x < 2 and x * (2 + dt_over_tau * beta_z) < 4


def _demonstration_problems(demo: DemonstrationConfig, has_robot: bool, where: str) -> list[tuple[str, str]]:
    if demo.kind == "csv":
        problems = [] if demo.csv else [(f"{where}.csv", "required when kind is csv")]
        return problems + [
            (f"{where}.{key}", "not allowed when kind is csv (the CSV gives start and goal)")
            for key in ("start", "goal")
            if getattr(demo, key) is not None
        ]
    problems = [(f"{where}.csv", "only allowed when kind is csv")] if demo.csv else []
    for key in ("start", "goal"):
        point = getattr(demo, key)
        if point is None:
            problems.append((f"{where}.{key}", "required when kind is minimum_jerk"))
        else:
            problems += _point_problems(point, f"{where}.{key}", has_robot)
    return problems


def _point_problems(point: PointConfig, where: str, has_robot: bool) -> list[tuple[str, str]]:
    needed = ("joints",) if point.space == "joint" else ("position", "ik_seed")
    unused = {"joints", "position", "ik_seed"} - set(needed)
    problems = [(f"{where}.{key}", f"required when space is {point.space}")
                for key in needed if getattr(point, key) is None]
    problems += [(f"{where}.{key}", f"not allowed when space is {point.space}")
                 for key in sorted(unused) if getattr(point, key) is not None]
    if point.space == "cartesian" and not has_robot:
        problems.append((f"{where}.space", "cartesian needs a robot (key robot)"))
    return problems


def dump_config(config: ExperimentConfig) -> str:
    """The resolved config as YAML (defaults filled in, paths absolute)."""
    return yaml.safe_dump(config.model_dump(mode="json"), sort_keys=False)


__all__ = [
    "ConfigError",
    "ExperimentConfig",
    "GUIDED_METHODS",
    "METHODS",
    "dump_config",
    "load_config",
    "parse_config",
]
