"""One KCCA fit in the peers from PyPI, mvlearn's KMCCA and pyrcca's CCA, on
bench_kcca.py's data with the Gaussian widths pi2kcca chooses (its median heuristic: the
median pairwise distance), one component, single-threaded. Regularisation conventions
differ between the libraries; this compares time, not results.

Runs in its own venv (bench/requirements-kcca.txt): the peers' pins clash with current
packages. mvlearn 0.5 pins matplotlib<=3.3.4 (no build on Python 3.11), so the file is a
complete pinned set installed with --no-deps; it breaks with scikit-learn >= 1.6, and
pyrcca 0.2 calls scipy.linalg.eigh(eigvals=...), removed in SciPy 1.14. Cases of the
bench protocol (cases.py): kcca.<p>d.n<n>.mvlearn and kcca.<p>d.n<n>.pyrcca."""
from __future__ import annotations

from bench_kcca import KAPPA, SIZES, calls_per_repeat, views
from cases import Case, best_seconds_per_call, require, run_cases

VENV = "kcca"


def median_width(x) -> float:
    import numpy as np
    from scipy.spatial.distance import pdist

    return float(np.median(pdist(x)))


def mvlearn_seconds(dims: int, n: int) -> float:
    import numpy as np

    embed = require("mvlearn.embed", "mvlearn")
    x, y = views(dims, n)
    gammas = [1.0 / (2 * median_width(v) ** 2) for v in (x, y)]
    # KMCCA takes one kernel parameter set for both views: the mean gamma.
    kmcca = embed.KMCCA(n_components=1, kernel="rbf", kernel_params={"gamma": float(np.mean(gammas))}, regs=KAPPA)
    return best_seconds_per_call(lambda: kmcca.fit([x, y]), max(1, calls_per_repeat(dims, n) // 5))


def pyrcca_seconds(dims: int, n: int) -> float:
    rcca = require("rcca", "pyrcca")
    x, y = views(dims, n)
    width = median_width(x)

    def fit():
        cca = rcca.CCA(kernelcca=True, ktype="gaussian", reg=KAPPA, numCC=1, verbose=False)
        cca.gausigma = width  # pyrcca 0.2's CCA() does not pass gausigma on
        cca.train([x, y])

    return best_seconds_per_call(fit, max(1, calls_per_repeat(dims, n) // 5))


CASES = [Case(f"kcca.{dims}d.n{n}.{peer}", f"KCCA fit in {peer}, {dims}-D views, n = {n}, s per fit",
              lambda dims=dims, n=n, seconds=seconds: seconds(dims, n))
         for peer, seconds in (("mvlearn", mvlearn_seconds), ("pyrcca", pyrcca_seconds)) for dims, n in SIZES]

if __name__ == "__main__":
    raise SystemExit(run_cases(CASES))
