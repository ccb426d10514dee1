"""UR5 forward kinematics and Jacobian through pi2kcca's Python binding, on 1000 random
joint vectors: one call per row, and the batch calls per row. Its peers are in
peers_robot.py (the same URDF and joints). Cases of the bench protocol (cases.py):
fk.python, fk_batch.python, jacobian.python, jacobian_batch.python,
jacobian_batch_out.python."""
from __future__ import annotations

from pathlib import Path

from cases import Case, best_seconds_per_call, run_cases

URDF = str(Path(__file__).resolve().parents[1] / "robots" / "ur5.urdf")
ROWS = 1000


def joints():
    import numpy as np

    return np.random.default_rng(0).uniform(-np.pi, np.pi, size=(ROWS, 6))


def per_row(call) -> float:
    import pi2kcca

    robot, q = pi2kcca.Robot.from_urdf(URDF), joints()
    return best_seconds_per_call(lambda: call(robot, q), 1, 7) / ROWS


def jacobian_batch_into_out() -> float:
    import numpy as np

    out = np.empty((ROWS, 6, 6))  # one array for every call
    return per_row(lambda robot, q: robot.jacobian_batch(q, out=out))


CASES = [
    Case("fk.python", "UR5 Robot.fk from Python, one call per row, s per row",
         lambda: per_row(lambda robot, q: [robot.fk(row) for row in q])),
    Case("fk_batch.python", "UR5 Robot.fk_batch of 1000 rows from Python, s per row",
         lambda: per_row(lambda robot, q: robot.fk_batch(q))),
    Case("jacobian.python", "UR5 Robot.jacobian from Python, one call per row, s per row",
         lambda: per_row(lambda robot, q: [robot.jacobian(row) for row in q])),
    Case("jacobian_batch.python", "UR5 Robot.jacobian_batch of 1000 rows from Python, s per row",
         lambda: per_row(lambda robot, q: robot.jacobian_batch(q))),
    Case("jacobian_batch_out.python", "UR5 Robot.jacobian_batch of 1000 rows into out= from Python, s per row",
         lambda: jacobian_batch_into_out()),
]

if __name__ == "__main__":
    raise SystemExit(run_cases(CASES))
