"""DMP re-exports (the implementation is the C++ core)."""
from ._core import Dmp, DmpOptions, minimum_jerk

__all__ = ["Dmp", "DmpOptions", "minimum_jerk"]
