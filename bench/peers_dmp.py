"""The batch of bench_dmp.py (10 rollouts x 6 DOF x 10 basis x 500 steps) in the Python
DMP libraries from PyPI, pydmps and movement_primitives, one rollout after another (they
have no batch call). Runs in the peers' venv (bench/requirements-peers.txt). Cases of
the bench protocol (cases.py): rollouts.pydmps, rollouts.movement_primitives."""
from __future__ import annotations

from cases import Case, best_seconds_per_call, require, run_cases

VENV = "peers"
DOFS, ROLLOUTS, BASIS, STEPS, DURATION = 6, 10, 10, 500, 0.5
DT = DURATION / (STEPS - 1)


def pydmps_seconds() -> float:
    import numpy as np

    dmp_discrete = require("pydmps.dmp_discrete", "pydmps")
    start, goal = np.zeros(DOFS), np.linspace(0.2, 1.2, DOFS)
    dmp = dmp_discrete.DMPs_discrete(n_dmps=DOFS, n_bfs=BASIS, dt=1.0 / STEPS, y0=start, goal=goal,
                                     w=np.zeros((DOFS, BASIS)))
    rng = np.random.default_rng(0)

    def batch():
        for _ in range(ROLLOUTS):
            dmp.w = rng.normal(0, 50, (DOFS, BASIS))
            dmp.rollout(timesteps=STEPS)

    return best_seconds_per_call(batch, 1, 3)


def movement_primitives_seconds() -> float:
    import numpy as np

    dmp_module = require("movement_primitives.dmp", "movement_primitives")
    start, goal = np.zeros(DOFS), np.linspace(0.2, 1.2, DOFS)
    dmp = dmp_module.DMP(n_dims=DOFS, execution_time=DURATION, dt=DT, n_weights_per_dim=BASIS)
    dmp.configure(start_y=start, goal_y=goal)
    rng = np.random.default_rng(0)

    def batch():
        for _ in range(ROLLOUTS):
            dmp.set_weights(rng.normal(0, 50, DOFS * BASIS))
            dmp.open_loop()

    return best_seconds_per_call(batch, 1, 3)


CASES = [
    Case("rollouts.pydmps", "the rollout batch in pydmps (DMPs_discrete.rollout per rollout), s per batch",
         pydmps_seconds),
    Case("rollouts.movement_primitives", "the rollout batch in movement_primitives (DMP.open_loop per rollout), "
         "s per batch", movement_primitives_seconds),
]

if __name__ == "__main__":
    raise SystemExit(run_cases(CASES))
