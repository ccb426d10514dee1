"""Sweep files for ``pi2kcca-cli sweep``: a base experiment config, the parameters to vary
by their key paths (a grid of every combination, or explicit points), the methods, the
seeds and the updates (every key is documented in ``configs/sweeps/template.yaml``).

A sweep is validated like a config, in full before any run starts: the sweep file's own
keys (pydantic, strict), each varied key path against the base config, and then every
point's resulting experiment config (the same passes as ``load_config``); an error names
the sweep file, the sweep key (``grid.learner.sigma``, ``points[2]``) and the point.
"""
from __future__ import annotations

import copy
import itertools
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Optional

from pydantic import Field, ValidationError, ValidationInfo, field_validator

from .config import ExperimentConfig, Method, Strict, load_config, load_yaml, parse_config
from .config_errors import ConfigError, format_location, format_pydantic_error

# Keys that the sweep itself sets (methods, seeds, updates) or that say where results go;
# varying them would make a point's folder something else than one point.
_FIXED_KEYS = ("name", "output", "seeds", "first_seed", "learner.methods")
_PATH_PART = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)")
Values = Annotated[list[Any], Field(min_length=1)]


class SeedsConfig(Strict):
    first_seed: int = Field(0, ge=0)
    count: int = Field(30, ge=1)


class SweepConfig(Strict):
    name: Optional[str] = None
    base: str
    grid: Optional[dict[str, Values]] = None
    points: Optional[Annotated[list[dict[str, Any]], Field(min_length=1)]] = None
    methods: Optional[Annotated[list[Method], Field(min_length=1)]] = None
    seeds: Optional[SeedsConfig] = None
    updates: Optional[int] = Field(None, ge=1, le=1_000_000)
    output: Optional[str] = None

    @field_validator("base")
    @classmethod
    def _base_exists(cls, value: str, info: ValidationInfo) -> str:
        path = (Path(info.context["base_dir"]) / value).resolve()
        if not path.is_file():
            raise ValueError(f"file not found: {path}")
        return str(path)

    @field_validator("output")
    @classmethod
    def _output_absolute(cls, value: Optional[str], info: ValidationInfo) -> Optional[str]:
        return None if value is None else str((Path(info.context["base_dir"]) / value).resolve())


@dataclass(frozen=True)
class Point:
    """One setting of the varied parameters and the experiment config it gives."""

    name: str                  # folder name under points/, from the values
    values: dict[str, Any]     # key path → value
    config: ExperimentConfig


@dataclass(frozen=True)
class Sweep:
    source: Path
    name: str
    parameters: list[str]      # the varied key paths, in the file's order
    points: list[Point]
    methods: list[str]
    first_seed: int
    seeds: int
    output: Path

    @property
    def runs(self) -> int:
        return len(self.points) * len(self.methods) * self.seeds

    def describe(self) -> dict[str, Any]:
        """What ``sweep.json`` records: enough to rebuild the sweep's summary."""
        return {"name": self.name, "parameters": self.parameters, "methods": self.methods,
                "first_seed": self.first_seed, "seeds": self.seeds,
                "points": [{"name": p.name, "values": p.values} for p in self.points]}


def load_sweep(path: Path | str) -> Sweep:
    """Reads a sweep file and validates it and every point; raises ConfigError naming
    the sweep file and key."""
    path = Path(path)
    data = load_yaml(path)
    if not isinstance(data, dict):
        raise ConfigError(path, None, "the file must be a mapping of keys (base, grid or points, ...)")
    try:
        sweep = SweepConfig.model_validate(data, context={"base_dir": path.resolve().parent})
    except ValidationError as exc:
        location, message = format_pydantic_error(exc.errors()[0])
        raise ConfigError(path, location, message) from None
    if (sweep.grid is None) == (sweep.points is None):
        raise ConfigError(path, "grid", "give exactly one of grid (every combination) and points (explicit)")
    base = load_config(sweep.base)
    settings = _settings(sweep, path)
    parameters = list(dict.fromkeys(key for _, values in settings for key in values))
    base_data = base.model_dump(mode="json")
    for where, values in settings:
        for key in values:
            _check_key(path, f"{where}.{key}", key, base_data, sweep)
    names = _point_names(path, settings)
    points = [_point(path, where, values, base, sweep, name) for (where, values), name in zip(settings, names)]
    name = sweep.name or path.stem
    output = Path(sweep.output) if sweep.output else Path("results") / "sweeps" / name
    seeds = sweep.seeds or SeedsConfig(first_seed=base.first_seed, count=base.seeds)
    return Sweep(path, name, parameters, points, list(sweep.methods or base.learner.methods),
                 seeds.first_seed, seeds.count, output.resolve())


def _settings(sweep: SweepConfig, path: Path) -> list[tuple[str, dict[str, Any]]]:
    """(where in the sweep file, {key path: value}) per point, in order."""
    if sweep.grid is not None:
        keys = list(sweep.grid)
        return [("grid", dict(zip(keys, combination)))
                for combination in itertools.product(*(sweep.grid[key] for key in keys))]
    settings = [(f"points[{i}]", values) for i, values in enumerate(sweep.points)]
    for where, values in settings:
        if not values:
            raise ConfigError(path, where, "a point needs at least one key path: value")
    return settings


def split_key_path(key: str) -> list[str | int]:
    """``task.via_points[0].weight`` → ["task", "via_points", 0, "weight"]; ValueError
    when the text is not a key path."""
    parts: list[str | int] = []
    for piece in key.split("."):
        match = _PATH_PART.fullmatch(piece)
        if match is None:
            raise ValueError(f"not a key path (keys joined by '.', list items as [i]): {key!r}")
        parts.append(match.group(1))
        parts += [int(index) for index in re.findall(r"\d+", match.group(2))]
    return parts


def _check_key(path: Path, where: str, key: str, base_data: dict[str, Any], sweep: SweepConfig) -> None:
    try:
        parts = split_key_path(key)
    except ValueError as exc:
        raise ConfigError(path, where, str(exc)) from None
    if format_location(parts) in _FIXED_KEYS or parts[0] in _FIXED_KEYS:
        raise ConfigError(path, where, f"{key} cannot be varied (the sweep's methods, seeds and output set it)")
    if key == "learner.updates" and sweep.updates is not None:
        raise ConfigError(path, where, "learner.updates is varied here and also set by the sweep's key updates")
    node: Any = base_data
    for i, part in enumerate(parts):
        inside = isinstance(node, dict) and part in node if isinstance(part, str) else \
            isinstance(node, list) and part < len(node)
        if not inside:
            raise ConfigError(path, where, f"{format_location(parts[:i + 1])} is not a key of the base config "
                                           f"{sweep.base}")
        node = node[part]


def _point(path: Path, where: str, values: dict[str, Any], base: ExperimentConfig,
           sweep: SweepConfig, name: str) -> Point:
    """The point's experiment config: the base with the sweep's methods, seeds and updates
    and the point's values, validated as a config file would be."""
    data = copy.deepcopy(base.model_dump(mode="json"))
    data["output"] = None
    data["name"] = f"{base.name or Path(sweep.base).stem} ({name})"
    if sweep.methods is not None:
        data["learner"]["methods"] = list(sweep.methods)
    if sweep.seeds is not None:
        data["first_seed"], data["seeds"] = sweep.seeds.first_seed, sweep.seeds.count
    if sweep.updates is not None:
        data["learner"]["updates"] = sweep.updates
    for key, value in values.items():
        parts = split_key_path(key)
        node = data
        for part in parts[:-1]:
            node = node[part]
        node[parts[-1]] = value
    try:
        config = parse_config(data, Path(sweep.base))
    except ConfigError as exc:
        setting = ", ".join(f"{key}={value!r}" for key, value in values.items())
        varied = [k for k in values if exc.location and re.match(re.escape(k) + r"(?:$|[.\[])", exc.location)]
        key = f".{varied[0]}" if varied else ""
        raise ConfigError(path, where + key, f"at {setting}: {exc.location or 'config'}: {exc.message}") from None
    return Point(name, dict(values), config)


def _point_names(path: Path, settings: list[tuple[str, dict[str, Any]]]) -> list[str]:
    """Each point's folder name from its values (``trate_max=0.2,sigma=5``), with the
    last part of each key path unless two varied keys share it; the same name twice is
    the same point twice."""
    keys = list(dict.fromkeys(key for _, values in settings for key in values))
    short = {key: str(split_key_path(key)[-1]) for key in keys}
    if len(set(short.values())) < len(keys):
        short = {key: key for key in keys}
    seen: dict[str, str] = {}
    for where, values in settings:
        name = ",".join(f"{short[key]}={_value_text(value)}" for key, value in values.items())
        if name in seen:
            raise ConfigError(path, where, f"the same point as {seen[name]} ({name})")
        seen[name] = where
    return list(seen)


def _value_text(value: Any) -> str:
    if isinstance(value, list):
        return "-".join(_value_text(item) for item in value)
    if isinstance(value, dict):
        return "-".join(f"{k}_{_value_text(v)}" for k, v in value.items())
    return re.sub(r"[^A-Za-z0-9.+\-_]", "_", str(value))

