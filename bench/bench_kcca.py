"""One KCCA fit through pi2kcca's Python binding (pi2kcca.Kcca, fast path, default
options) on paired views like joint perturbations, y = x² + noise per column: the data
of peers_kcca.py, whose peers it runs beside. Cases of the bench protocol (cases.py):
kcca.<p>d.n<n>.python for p = q = 1, 10 and n = 100, 500, seconds per fit."""
from __future__ import annotations

from cases import Case, best_seconds_per_call, run_cases

KAPPA = 1e-2
SIZES = [(dims, n) for dims in (1, 10) for n in (100, 500)]


def views(dims: int, n: int):
    """The paired views of size (dims, n); the same in every process."""
    import numpy as np

    rng = np.random.default_rng(1000 * dims + n)
    x = rng.standard_normal((n, dims))
    return x, x**2 + 0.1 * rng.standard_normal((n, dims))


def calls_per_repeat(dims: int, n: int) -> int:
    return 1 if dims == 10 and n >= 500 else 10


def fit_seconds(dims: int, n: int) -> float:
    import pi2kcca

    x, y = views(dims, n)
    model = pi2kcca.Kcca(kappa=KAPPA)
    return best_seconds_per_call(lambda: model.fit(x, y), calls_per_repeat(dims, n))


CASES = [Case(f"kcca.{dims}d.n{n}.python", f"KCCA fit from Python, {dims}-D views, n = {n}, s per fit",
              lambda dims=dims, n=n: fit_seconds(dims, n)) for dims, n in SIZES]

if __name__ == "__main__":
    raise SystemExit(run_cases(CASES))
