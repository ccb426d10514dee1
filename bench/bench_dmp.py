"""Batch of 10 rollouts x 6 DOF x 10 basis functions x 500 steps: pi2kcca from Python
beside the Python DMP libraries pydmps and movement_primitives (docs/design.md §6).

Run through bench/run.sh (it makes a venv with the peers). Prints per-batch times and
the ratios; never part of the test verdict.
"""
from __future__ import annotations

import timeit

import numpy as np

import pi2kcca

DOFS, ROLLOUTS, BASIS, STEPS, DURATION = 6, 10, 10, 500, 0.5
DT = DURATION / (STEPS - 1)
START = np.zeros(DOFS)
GOAL = np.linspace(0.2, 1.2, DOFS)


def best_of(fn, number: int, repeat: int = 5) -> float:
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def bench_pi2kcca() -> float:
    dmp = pi2kcca.Dmp.fit(pi2kcca.minimum_jerk(START, GOAL, DURATION, DT), DT)
    weights = np.random.default_rng(0).normal(0, 50, (ROLLOUTS, DOFS, BASIS))
    return best_of(lambda: dmp.rollout_batch(weights, DT, n_steps=STEPS), 200)


def bench_pydmps() -> float | None:
    try:
        from pydmps.dmp_discrete import DMPs_discrete
    except ImportError:
        return None
    dmp = DMPs_discrete(n_dmps=DOFS, n_bfs=BASIS, dt=1.0 / STEPS, y0=START, goal=GOAL,
                        w=np.zeros((DOFS, BASIS)))
    rng = np.random.default_rng(0)

    def batch():
        for _ in range(ROLLOUTS):
            dmp.w = rng.normal(0, 50, (DOFS, BASIS))
            dmp.rollout(timesteps=STEPS)

    return best_of(batch, 3)


def bench_movement_primitives() -> float | None:
    try:
        from movement_primitives.dmp import DMP
    except ImportError:
        return None
    dmp = DMP(n_dims=DOFS, execution_time=DURATION, dt=DT, n_weights_per_dim=BASIS)
    dmp.configure(start_y=START, goal_y=GOAL)
    rng = np.random.default_rng(0)

    def batch():
        for _ in range(ROLLOUTS):
            dmp.set_weights(rng.normal(0, 50, DOFS * BASIS))
            dmp.open_loop()

    return best_of(batch, 3)


def main() -> None:
    ours = bench_pi2kcca()
    print(f"pi2kcca (Python call)   {ours * 1e6:10.1f} us per batch of {ROLLOUTS} rollouts "
          f"x {DOFS} DOF x {STEPS} steps")
    for name, peer in (("pydmps", bench_pydmps), ("movement_primitives", bench_movement_primitives)):
        t = peer()
        if t is None:
            print(f"{name:22s}  not installed")
        else:
            print(f"{name:22s}  {t * 1e6:10.1f} us per batch   ratio {t / ours:8.1f}x slower")


if __name__ == "__main__":
    main()
