"""One PI2-CMA update and a whole 100-update run on the UR5 (10 rollouts, 500 steps,
Cartesian via-point), called from Python (docs/design.md §6: <= 10 ms per run). The same
work as bench_learner.cpp, so the two show the cost of the Python call. Then the
100-update run of pi2-coupled (one 60 x 60 covariance: eigendecomposition and Cholesky
per update), whose target is at most twice PI2-CMA's. Not a test."""
from __future__ import annotations

import timeit

import numpy as np

import pi2kcca

STEPS, DURATION = 500, 0.5
DT = DURATION / (STEPS - 1)
START = np.array([0.3, -1.2, 1.1, -1.5, -1.4, 0.2])
GOAL = np.array([-0.6, -0.8, 1.6, -0.9, -1.6, 0.5])


def learner(updates: int, method: str = "pi2-cma") -> pi2kcca.Learner:
    robot = pi2kcca.Robot.from_urdf(pi2kcca.robot_path("ur5"))
    dmp = pi2kcca.Dmp.fit(pi2kcca.minimum_jerk(START, GOAL, DURATION, DT), DT)
    via = robot.fk(0.5 * (START + GOAL)) + np.array([0.05, -0.05, 0.05])
    task = pi2kcca.Task([pi2kcca.ViaPoint(0.25, via, "cartesian", 1e6)], robot,
                        acceleration_weight=0.01, goal_weight=1e4)
    return pi2kcca.Learner(dmp, task, method=method, updates=updates, dt=DT, n_steps=STEPS,
                           sigma=20.0)


def main() -> None:
    one, hundred = learner(1), learner(100)
    per_update = min(timeit.repeat(lambda: one.run(1), number=100, repeat=5)) / 100
    per_run = min(timeit.repeat(lambda: hundred.run(1), number=3, repeat=5)) / 3
    print(f"pi2kcca Learner.run from Python, UR5 PI2-CMA: {per_update * 1e6:8.1f} us for a 1-update run, "
          f"{per_run * 1e3:6.2f} ms per 100-update run")
    coupled = learner(100, "pi2-coupled")
    per_coupled = min(timeit.repeat(lambda: coupled.run(1), number=3, repeat=5)) / 3
    print(f"pi2kcca Learner.run from Python, UR5 pi2-coupled: {per_coupled * 1e3:6.2f} ms per 100-update run "
          f"({per_coupled / per_run:.2f} x PI2-CMA; target <= 2)")


if __name__ == "__main__":
    main()
