"""UR5 forward kinematics and Jacobian in peers from PyPI, on bench_robot.py's URDF and
joints: Pinocchio (pip `pin`; the tool0 frame, its Jacobian in LOCAL_WORLD_ALIGNED, the
frame pi2kcca's Jacobian uses) and ikpy (FK only). One call per row. Runs in the peers'
venv (bench/requirements-peers.txt). Cases of the bench protocol (cases.py):
fk.pinocchio, jacobian.pinocchio, fk.ikpy."""
from __future__ import annotations

import warnings

from bench_robot import ROWS, URDF, joints
from cases import Case, best_seconds_per_call, require, run_cases

VENV = "peers"
TIP = "tool0"


def pinocchio_seconds(jacobian: bool) -> float:
    pin = require("pinocchio", "pin")
    model = pin.buildModelFromUrdf(URDF)
    data = model.createData()
    tip = model.getFrameId(TIP)

    def fk(q):
        pin.framesForwardKinematics(model, data, q)
        return data.oMf[tip].translation.copy()

    def jac(q):
        return pin.computeFrameJacobian(model, data, q, tip, pin.LOCAL_WORLD_ALIGNED)

    call, q = (jac if jacobian else fk), joints()
    return best_seconds_per_call(lambda: [call(row) for row in q], 1, 7) / ROWS


def ikpy_seconds() -> float:
    import numpy as np

    chain_module = require("ikpy.chain", "ikpy")
    # ikpy follows the first child of base_link ("base"): name the arm's first joint.
    base = ["base_link", "shoulder_pan_joint"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        links = chain_module.Chain.from_urdf_file(URDF, base_elements=base).links
        active = [link.joint_type != "fixed" for link in links]
        chain = chain_module.Chain.from_urdf_file(URDF, base_elements=base, active_links_mask=active)
    q = joints()
    full = np.zeros((len(q), len(links)))
    full[:, np.array(active)] = q
    return best_seconds_per_call(lambda: [chain.forward_kinematics(row)[:3, 3] for row in full], 1, 3) / ROWS


CASES = [
    Case("fk.pinocchio", "UR5 FK in Pinocchio (framesForwardKinematics + tool0 translation), s per call",
         lambda: pinocchio_seconds(False)),
    Case("jacobian.pinocchio", "UR5 tool0 Jacobian in Pinocchio (computeFrameJacobian), s per call",
         lambda: pinocchio_seconds(True)),
    Case("fk.ikpy", "UR5 FK in ikpy (Chain.forward_kinematics), s per call", ikpy_seconds),
]

if __name__ == "__main__":
    raise SystemExit(run_cases(CASES))
