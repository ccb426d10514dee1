"""pi2kcca: robot motor skills as DMPs learned from one demonstration, improved by
PI2, PI2-CMA and PI2-KCCA.

The numerical core is C++ (module ``pi2kcca._core``); this package re-exports it with
numpy arrays in and out. Trajectories are arrays of shape (steps, dofs).
"""
from ._core import (
    Dmp,
    DmpOptions,
    Error,
    IkError,
    IkOptions,
    InvalidArgument,
    JointLimits,
    Kcca,
    NumericalError,
    Robot,
    UrdfError,
    minimum_jerk,
)
from .robot_files import packaged_robots, robot_path

__all__ = [
    "Dmp",
    "DmpOptions",
    "Error",
    "IkError",
    "IkOptions",
    "InvalidArgument",
    "JointLimits",
    "Kcca",
    "NumericalError",
    "Robot",
    "UrdfError",
    "minimum_jerk",
    "packaged_robots",
    "robot_path",
]
__version__ = "0.1.0"
