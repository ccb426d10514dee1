"""pi2kcca: robot motor skills as DMPs learned from one demonstration, improved by
PI2, PI2-CMA and PI2-KCCA.

The numerical core is C++ (module ``pi2kcca._core``); this package re-exports it with
numpy arrays in and out. Trajectories are arrays of shape (steps, dofs).
"""
from ._core import (
    Dmp,
    DmpOptions,
    Error,
    History,
    IkError,
    IkOptions,
    InvalidArgument,
    JointLimits,
    Learner,
    Kcca,
    NumericalError,
    PoseDmp,
    Robot,
    Task,
    TaskSpaceMovement,
    UrdfError,
    ViaPoint,
    ViaPose,
    coupled,
    joints_along_poses,
    minimum_jerk,
    pi2,
    time_normalised,
)
from .robot_files import packaged_robots, robot_path
from .config import ExperimentConfig, load_config
from .experiment import run_experiment

__all__ = [
    "Dmp",
    "DmpOptions",
    "Error",
    "ExperimentConfig",
    "History",
    "IkError",
    "IkOptions",
    "InvalidArgument",
    "JointLimits",
    "Learner",
    "Kcca",
    "NumericalError",
    "PoseDmp",
    "Robot",
    "Task",
    "TaskSpaceMovement",
    "UrdfError",
    "ViaPoint",
    "ViaPose",
    "coupled",
    "joints_along_poses",
    "load_config",
    "minimum_jerk",
    "pi2",
    "packaged_robots",
    "robot_path",
    "run_experiment",
    "time_normalised",
]
__version__ = "0.1.0"
