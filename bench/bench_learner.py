"""Whole 100-update learning runs on the UR5 (10 rollouts, 500 steps, Cartesian via-point)
called from Python: the work of bench_learner.cpp's run.* cases, so the two show the cost
of the Python call. Cases of the bench protocol (cases.py): run.pi2_cma.python,
run.pi2_coupled.python."""
from __future__ import annotations

from cases import Case, best_seconds_per_call, run_cases

STEPS, DURATION = 500, 0.5
DT = DURATION / (STEPS - 1)


def run_seconds(method: str) -> float:
    import numpy as np

    import pi2kcca

    start = np.array([0.3, -1.2, 1.1, -1.5, -1.4, 0.2])
    goal = np.array([-0.6, -0.8, 1.6, -0.9, -1.6, 0.5])
    robot = pi2kcca.Robot.from_urdf(pi2kcca.robot_path("ur5"))
    dmp = pi2kcca.Dmp.fit(pi2kcca.minimum_jerk(start, goal, DURATION, DT), DT)
    via = robot.fk(0.5 * (start + goal)) + np.array([0.05, -0.05, 0.05])
    task = pi2kcca.Task([pi2kcca.ViaPoint(0.25, via, "cartesian", 1e6)], robot,
                        acceleration_weight=0.01, goal_weight=1e4)
    learner = pi2kcca.Learner(dmp, task, method=method, updates=100, dt=DT, n_steps=STEPS, sigma=20.0)
    return best_seconds_per_call(lambda: learner.run(1), 1, 5)


CASES = [
    Case("run.pi2_cma.python", "100-update UR5 PI2-CMA run from Python, s per run", lambda: run_seconds("pi2-cma")),
    Case("run.pi2_coupled.python", "100-update UR5 pi2-coupled run from Python, s per run",
         lambda: run_seconds("pi2-coupled")),
]

if __name__ == "__main__":
    raise SystemExit(run_cases(CASES))
