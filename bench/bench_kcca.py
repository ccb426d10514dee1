"""One KCCA fit through pi2kcca's Python binding (pi2kcca.Kcca, fast path, default
options) on paired views like joint perturbations, y = x² + noise per column: the data
of peers_kcca.py, whose peers it runs beside. Cases of the bench protocol (cases.py):
kcca.<p>d.n<n>.python for p = q = 1, 10 and n = 100, 500, seconds per fit."""
from __future__ import annotations

from cases import Case, best_seconds_per_call, run_cases

KAPPA = 1e-2
SIZES = [(dims, n) for dims in (1, 10) for n in (100, 500)]
_MASK = (1 << 64) - 1


def standard_draws(seed: int, count: int) -> list[float]:
    """`count` draws of mean 0 and variance 1: each the sum of 12 uniforms on [0, 1) from
    splitmix64, minus 6 (Irwin–Hall). Integer arithmetic and additions only, so that
    bench_kcca.cpp draws the same doubles and the C++ case fits the peers' data."""
    state, draws = seed, []
    for _ in range(count):
        total = 0.0
        for _ in range(12):
            state = (state + 0x9E3779B97F4A7C15) & _MASK
            z = ((state ^ (state >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
            z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
            total += ((z ^ (z >> 31)) >> 11) * 2.0**-53
        draws.append(total - 6.0)
    return draws


def views(dims: int, n: int):
    """The paired views of size (n, dims), y = x² + 0.1·noise: x's draws row by row, then
    the noise's; the same in every process and in bench_kcca.cpp."""
    import numpy as np

    draws = np.array(standard_draws(1000 * dims + n, 2 * n * dims)).reshape(2, n, dims)
    x = draws[0]
    return x, x**2 + 0.1 * draws[1]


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
