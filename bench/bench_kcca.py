"""Times one KCCA fit: pi2kcca.Kcca (fast path) against mvlearn's KMCCA and pyrcca's CCA
on the same data (y = x² + noise per column), same Gaussian widths (pi2kcca's median
heuristic), single-threaded. Regularisation conventions differ between the libraries;
this compares time, not results.

Run in a venv that has pi2kcca, mvlearn and pyrcca:
    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 python bench/bench_kcca.py
The peers are not in bench/requirements.txt because their pins clash with current
Python packages: mvlearn 0.5 pins matplotlib<=3.3.4 (no build on Python 3.11; install it
with --no-deps) and breaks with scikit-learn >= 1.6; pyrcca 0.2 calls
scipy.linalg.eigh(eigvals=...), removed in SciPy 1.14. A missing or failing peer is
reported and skipped.
"""
from __future__ import annotations

import os
import time

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402

import pi2kcca  # noqa: E402


def median_ms(fit, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fit()
        times.append(1e3 * (time.perf_counter() - start))
    return float(np.median(times))


def peers(x, y, widths, kappa):
    """Peer fits as callables, or a note why a peer is missing."""
    out = {}
    try:
        from mvlearn.embed import KMCCA

        gammas = [1.0 / (2 * w * w) for w in widths]
        # One kernel parameter set for both views is all KMCCA takes: use the mean gamma.
        kmcca = KMCCA(n_components=1, kernel="rbf", kernel_params={"gamma": float(np.mean(gammas))}, regs=kappa)
        out["mvlearn"] = lambda: kmcca.fit([x, y])
    except ImportError as error:
        out["mvlearn"] = f"missing ({error})"
    try:
        import rcca

        def fit_rcca():
            cca = rcca.CCA(kernelcca=True, ktype="gaussian", reg=kappa, numCC=1, verbose=False)
            cca.gausigma = float(widths[0])  # pyrcca 0.2's CCA() does not pass gausigma on
            cca.train([x, y])

        out["pyrcca"] = fit_rcca
    except ImportError as error:
        out["pyrcca"] = f"missing ({error})"
    return out


def main():
    rng = np.random.default_rng(1)
    kappa = 1e-2
    print(f"{'n':>5} {'p=q':>4} {'pi2kcca_ms':>11} {'mvlearn_ms':>11} {'ratio':>7} {'pyrcca_ms':>10} {'ratio':>7}")
    for dims in (1, 10):
        for n in (50, 100, 200, 500):
            x = rng.standard_normal((n, dims))
            y = x**2 + 0.1 * rng.standard_normal((n, dims))
            repeats = 21 if n <= 200 else 5
            model = pi2kcca.Kcca(kappa=kappa)
            ours = median_ms(lambda: model.fit(x, y), repeats)
            row = f"{n:5d} {dims:4d} {ours:11.3f}"
            for name, fit in peers(x, y, model.widths, kappa).items():
                if isinstance(fit, str):
                    row += f" {name}: {fit}"
                    continue
                try:
                    theirs = median_ms(fit, max(3, repeats // 4))
                except Exception as error:  # a peer broken by its own pins: report, go on
                    row += f" {name} failed ({type(error).__name__})"
                    continue
                row += f" {theirs:11.3f} {theirs / ours:7.1f}"
            print(row, flush=True)


if __name__ == "__main__":
    main()
