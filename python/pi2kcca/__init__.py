"""pi2kcca: robot motor skills as DMPs learned from one demonstration, improved by
PI2, PI2-CMA and PI2-KCCA.

The numerical core is C++ (module ``pi2kcca._core``); this package re-exports it with
numpy arrays in and out.
"""
from ._core import Error, IkError, InvalidArgument, NumericalError, UrdfError

__all__ = ["Error", "IkError", "InvalidArgument", "NumericalError", "UrdfError"]
__version__ = "0.1.0"
