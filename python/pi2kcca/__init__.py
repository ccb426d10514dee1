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
    InvalidArgument,
    NumericalError,
    UrdfError,
    minimum_jerk,
)

__all__ = [
    "Dmp",
    "DmpOptions",
    "Error",
    "IkError",
    "InvalidArgument",
    "NumericalError",
    "UrdfError",
    "minimum_jerk",
]
__version__ = "0.1.0"
