"""Config errors as one line: ``FILE: KEY.PATH[0]: what is wrong``."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Optional, Sequence, Union

from .errors import BadInput

# pydantic's wording where a shorter one says more to someone editing a YAML file.
_MESSAGES = {
    "extra_forbidden": "unknown key",
    "missing": "required key is missing",
}


class ConfigError(BadInput):
    """A config problem; ``str()`` gives the one line the CLI prints."""

    def __init__(self, path: Union[Path, str], location: Optional[str], message: str) -> None:
        self.path, self.location, self.message = Path(path), location, message
        where = f"{self.path}: {location}: " if location else f"{self.path}: "
        super().__init__(where + message)


def format_location(loc: Sequence[Union[str, int]]) -> str:
    """``("task", "via_points", 0, "time")`` → ``task.via_points[0].time``."""
    text = ""
    for part in loc:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


def format_pydantic_error(error: dict[str, Any]) -> tuple[str, str]:
    """(key path, message) of one pydantic error; messages start lower-case like ours."""
    message = _MESSAGES.get(error["type"])
    if message is None:
        message = error["msg"].removeprefix("Value error, ")
        message = message[:1].lower() + message[1:]
    return format_location(error["loc"]), message
