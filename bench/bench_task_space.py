"""The pose DMP's batch of 10 UR5 rollouts x 500 steps through pi2kcca's Python binding: the
work of bench_task_space.cpp's pose_dmp.cpp case (the same tool path, weights perturbed
as exploration would), from Python (docs/design.md §6). Cases of the bench protocol
(cases.py): pose_dmp.python (new result arrays each call) and pose_dmp_out.python (into
the arrays of an earlier result, out=)."""
from __future__ import annotations

from pathlib import Path

from cases import Case, best_seconds_per_call, run_cases

URDF = str(Path(__file__).resolve().parents[1] / "robots" / "ur5.urdf")
ROLLOUTS, STEPS, DURATION = 10, 500, 0.5
DT = DURATION / (STEPS - 1)


def pose_dmp_seconds(into_out: bool) -> float:
    import numpy as np
    from scipy.spatial.transform import Rotation

    import pi2kcca

    robot = pi2kcca.Robot.from_urdf(URDF)
    joints = pi2kcca.minimum_jerk([0.3, -1.2, 1.4, -1.5, -1.4, 0.2], [1.1, -0.8, 0.9, -1.9, -1.7, 0.9], DURATION, DT)
    frames = robot.fk_frame_batch(joints)
    dmp = pi2kcca.PoseDmp.fit(frames[:, :3, 3], Rotation.from_matrix(frames[:, :3, :3]).as_quat(), DT)
    weights = dmp.weights[None] + np.random.default_rng(0).uniform(-0.5, 0.5, (ROLLOUTS, 6, dmp.n_basis))
    out = dmp.rollout_batch(weights, DT, n_steps=STEPS) if into_out else None
    return best_seconds_per_call(lambda: dmp.rollout_batch(weights, DT, n_steps=STEPS, out=out), 50)


CASES = [Case("pose_dmp.python", "the pose DMP's 10 UR5 rollouts x 500 steps, PoseDmp.rollout_batch from Python, "
              "s per batch", lambda: pose_dmp_seconds(False)),
         Case("pose_dmp_out.python", "the same into an earlier result's arrays (out=), s per batch",
              lambda: pose_dmp_seconds(True))]

if __name__ == "__main__":
    raise SystemExit(run_cases(CASES))
