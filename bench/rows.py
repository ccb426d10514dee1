"""The rows of `make bench`'s table: each a piece of work, pi2kcca's case for it, the peers'
cases (or figures quoted from elsewhere) and its targets (docs/design.md §6). Case ids are
those the bench programs print with --list (bench/README.md). A case no row names still
appears, in the table of other cases."""
from __future__ import annotations

from table import Peer, Quoted, Row, at_most, faster_than, within

BATCH = "10 rollouts × 6 DOF × 10 basis × 500 steps"
UR5_BATCH = "10 UR5 rollouts × 500 steps, Cartesian via-point"

# dmpbbo has no PyPI package: its figures are quoted, with their integration method.
DMPBBO_ROLLOUTS = (Quoted("dmpbbo C++ Euler", 4.80e-3), Quoted("dmpbbo analyticalSolution", 2.30e-3),
                   Quoted("dmpbbo RK4", 22.1e-3))
DMPBBO_UPDATER = (Quoted("dmpbbo 1.1 C++ covariance-adapting updater, 60 × 60 covariance", 88e-6),
                  Quoted("its Python updater", 97e-6))
QUOTED_NOTE = ("† Quoted, not measured in this run: dmpbbo has no PyPI package, so its figures were measured "
               "outside this benchmark on the project's 2-core machine of 2026-12-15 (an AMD EPYC of another "
               "model than the family-26 one of 2026-12-24) — a batch of 10 rollouts of the same size with each "
               "of its integration methods, and its covariance-adapting updater (C++ and Python) for 10 rollouts "
               "with one 60 × 60 covariance. On a faster machine the ratios against them flatter pi2kcca: on the "
               "family-26 machine the rows whose code had not changed (KCCA, kinematics, the C++ rollouts) and "
               "the measured peers ran 1.5–2.3× faster than on that one (two runs).")


def _kcca_rows():
    rows = []
    for dims in (1, 10):
        for n in (100, 500):
            size = f"kcca.{dims}d.n{n}"
            targets = [faster_than(5, f"{size}.mvlearn", "mvlearn")]
            if dims == 10:
                targets.append(at_most(0.7e-3 if n == 100 else 20e-3))
            rows.append(Row(f"KCCA fit (C++), {dims}-D views, n = {n}", f"{size}.cpp",
                            (Peer("mvlearn", f"{size}.mvlearn"), Peer("pyrcca", f"{size}.pyrcca")),
                            tuple(targets)))
    return rows


ROWS = [
    Row(f"{BATCH}, C++", "rollouts.cpp", DMPBBO_ROLLOUTS),
    Row("the same from Python", "rollouts.python",
        (Peer("pydmps", "rollouts.pydmps"), Peer("movement_primitives", "rollouts.movement_primitives"))),
    Row("the same from Python into an earlier result's arrays (out=)", "rollouts_out.python",
        (Peer("pydmps", "rollouts.pydmps"), Peer("movement_primitives", "rollouts.movement_primitives")),
        (within(2, "rollouts.cpp", "the C++ batch"),)),
    Row("the pose DMP's 10 UR5 rollouts × 500 steps (C++)", "pose_dmp.cpp"),
    Row("the same from Python into an earlier result's arrays (out=)", "pose_dmp_out.python",
        targets=(within(2, "pose_dmp.cpp", "the C++ batch"),)),
    Row(f"{UR5_BATCH}, + per-step costs (C++, streamed as the learner does)", "rollouts_costs.cpp",
        targets=(at_most(40e-6),)),
    Row(f"one PI² update step (C++; {BATCH}), first update", "update_step.first.cpp", DMPBBO_UPDATER,
        (at_most(25e-6),)),
    Row("the same once the eigenvalue clamp binds (after 30 updates)", "update_step.clamped.cpp", DMPBBO_UPDATER,
        (at_most(25e-6),)),
    Row("100-update UR5 PI²-CMA run (C++)", "run.pi2_cma.cpp", targets=(at_most(10e-3),)),
    Row("100-update UR5 PI²-KCCA run, Trate 0.4 / 0.2 (C++)", "run.pi2_kcca.cpp",
        targets=(within(1.3, "run.pi2_cma.cpp", "PI²-CMA's run"),)),
    Row("100-update UR5 pi2-coupled run (C++)", "run.pi2_coupled.cpp",
        targets=(within(1.5, "run.pi2_cma.cpp", "PI²-CMA's run"),)),
    *_kcca_rows(),
    Row("UR5 FK per call (C++)", "fk.cpp", (Peer("KDL's solver alone", "fk.kdl"),),
        (faster_than(1, "fk.kdl", "KDL's solver"),)),
    Row("UR5 Jacobian per call (C++)", "jacobian.cpp", (Peer("KDL's solver alone", "jacobian.kdl"),),
        (faster_than(1, "jacobian.kdl", "KDL's solver"),)),
    Row("UR5 Jacobian batch, per row (C++)", "jacobian_batch.cpp", (Peer("KDL's solver alone, per call", "jacobian.kdl"),)),
    Row("UR5 FK batch, per row (C++)", "fk_batch.cpp"),
    Row("UR5 FK, one Python call per row", "fk.python", (Peer("Pinocchio", "fk.pinocchio"), Peer("ikpy", "fk.ikpy"))),
    Row("UR5 Jacobian, one Python call per row", "jacobian.python", (Peer("Pinocchio", "jacobian.pinocchio"),),
        (within(1, "jacobian.pinocchio", "Pinocchio's"), at_most(0.75e-6))),
    Row("UR5 FK batch from Python, per row", "fk_batch.python", (Peer("Pinocchio, one call per row", "fk.pinocchio"),),
        (at_most(0.3e-6),)),
    Row("UR5 Jacobian batch from Python, per row", "jacobian_batch.python",
        (Peer("Pinocchio, one call per row", "jacobian.pinocchio"),), (at_most(0.4e-6),)),
]
