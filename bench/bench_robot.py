"""UR5 forward kinematics and Jacobian from Python: pi2kcca beside peers from PyPI
(Pinocchio as ``pin``, and ``ikpy``) on the same URDF, measured in one run.

Run through bench/run.sh (it makes a venv with the peers of bench/requirements.txt).
A peer that is not installed is reported as such and skipped. Never part of the tests.
"""
from __future__ import annotations

import time
import warnings

import numpy as np

import pi2kcca

URDF = str(pi2kcca.robot_path("ur5"))
TIP = "tool0"
ROWS = 1000


def microseconds_per_call(run, calls: int) -> float:
    """Best of 5 rounds of `run()` (which makes `calls` calls), in us per call."""
    best = float("inf")
    for _ in range(5):
        start = time.perf_counter()
        run()
        best = min(best, time.perf_counter() - start)
    return best / calls * 1e6


def pi2kcca_timings(joints: np.ndarray) -> tuple[dict[str, float], np.ndarray]:
    robot = pi2kcca.Robot.from_urdf(URDF)
    times = {
        "fk, one call per row": microseconds_per_call(lambda: [robot.fk(q) for q in joints], ROWS),
        "fk_batch, per row": microseconds_per_call(lambda: robot.fk_batch(joints), ROWS),
        "jacobian, one call per row": microseconds_per_call(lambda: [robot.jacobian(q) for q in joints], ROWS),
    }
    return times, robot.fk_batch(joints)


def pinocchio_timings(joints: np.ndarray) -> tuple[dict[str, float], np.ndarray]:
    import pinocchio as pin

    model = pin.buildModelFromUrdf(URDF)
    data = model.createData()
    tip = model.getFrameId(TIP)

    def fk(q):
        pin.framesForwardKinematics(model, data, q)
        return data.oMf[tip].translation.copy()

    def jacobian(q):
        return pin.computeFrameJacobian(model, data, q, tip, pin.LOCAL_WORLD_ALIGNED)

    times = {
        "fk, one call per row": microseconds_per_call(lambda: [fk(q) for q in joints], ROWS),
        "jacobian, one call per row": microseconds_per_call(lambda: [jacobian(q) for q in joints], ROWS),
    }
    return times, np.array([fk(q) for q in joints])


def ikpy_timings(joints: np.ndarray) -> tuple[dict[str, float], np.ndarray]:
    from ikpy.chain import Chain

    # ikpy follows the first child of base_link ("base"): name the arm's first joint.
    base = ["base_link", "shoulder_pan_joint"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        links = Chain.from_urdf_file(URDF, base_elements=base).links
        active = [link.joint_type != "fixed" for link in links]
        chain = Chain.from_urdf_file(URDF, base_elements=base, active_links_mask=active)
    full = np.zeros((len(joints), len(links)))
    full[:, np.array(active)] = joints

    def fk(q):
        return chain.forward_kinematics(q)[:3, 3]

    times = {"fk, one call per row": microseconds_per_call(lambda: [fk(q) for q in full], ROWS)}
    return times, np.array([fk(q) for q in full])


def main() -> None:
    rng = np.random.default_rng(0)
    joints = rng.uniform(-np.pi, np.pi, size=(ROWS, 6))
    ours, reference = pi2kcca_timings(joints)
    results = {"pi2kcca": ours}
    for peer, timings in (("pinocchio", pinocchio_timings), ("ikpy", ikpy_timings)):
        try:
            results[peer], positions = timings(joints)
        except ImportError as exc:
            print(f"{peer}: not installed ({exc}); skipped")
            continue
        print(f"{peer}: FK agrees with pi2kcca to {np.abs(positions - reference).max():.1e} m")

    print(f"UR5 ({URDF}), {ROWS} random joint vectors, best of 5 rounds, us per row")
    print(f"  {'measurement':<28}" + "".join(f"{name:>11}" for name in results))
    for measurement in ours:
        cells = [f"{timings[measurement]:>11.2f}" if measurement in timings else f"{'-':>11}"
                 for timings in results.values()]
        print(f"  {measurement:<28}" + "".join(cells))
    for peer, timings in results.items():
        if peer == "pi2kcca":
            continue
        ratios = [f"{measurement} x{timings[measurement] / ours[measurement]:.2f}" for measurement in timings]
        ratios.append(f"fk per call vs pi2kcca fk_batch x{timings['fk, one call per row'] / ours['fk_batch, per row']:.2f}")
        print(f"  {peer} time / pi2kcca time: " + ", ".join(ratios))


if __name__ == "__main__":
    main()
