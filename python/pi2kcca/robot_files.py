"""The robot models shipped with the package (URDF files installed in pi2kcca/robots/)."""
from __future__ import annotations

from pathlib import Path

from ._core import InvalidArgument

_ROBOTS_DIR = Path(__file__).resolve().parent / "robots"


def packaged_robots() -> list[str]:
    """Names of the packaged robot models, e.g. ``["scara", "ur5"]``."""
    return sorted(path.stem for path in _ROBOTS_DIR.glob("*.urdf"))


def robot_path(name: str) -> Path:
    """Path of a packaged robot's URDF: ``robot_path("ur5")``. Raises InvalidArgument for
    an unknown name, listing the known ones."""
    path = _ROBOTS_DIR / f"{name}.urdf"
    if not path.is_file():
        raise InvalidArgument(f"unknown robot '{name}'; packaged robots: {', '.join(packaged_robots())}")
    return path
