"""A batch of 10 rollouts x 6 DOF x 10 basis functions x 500 steps through pi2kcca's
Python binding (docs/design.md §6); its peers are in peers_dmp.py. Cases of the bench
protocol (cases.py): rollouts.python (new result arrays each call) and rollouts_out.python
(into the arrays of an earlier result, out=)."""
from __future__ import annotations

from cases import Case, best_seconds_per_call, run_cases

DOFS, ROLLOUTS, BASIS, STEPS, DURATION = 6, 10, 10, 500, 0.5
DT = DURATION / (STEPS - 1)


def rollouts_seconds(into_out: bool) -> float:
    import numpy as np

    import pi2kcca

    start, goal = np.zeros(DOFS), np.linspace(0.2, 1.2, DOFS)
    dmp = pi2kcca.Dmp.fit(pi2kcca.minimum_jerk(start, goal, DURATION, DT), DT)
    weights = np.random.default_rng(0).normal(0, 50, (ROLLOUTS, DOFS, BASIS))
    out = dmp.rollout_batch(weights, DT, n_steps=STEPS) if into_out else None
    return best_seconds_per_call(lambda: dmp.rollout_batch(weights, DT, n_steps=STEPS, out=out), 200)


CASES = [Case("rollouts.python", "10 rollouts x 6 DOF x 10 basis x 500 steps, Dmp.rollout_batch from Python, "
              "s per batch", lambda: rollouts_seconds(False)),
         Case("rollouts_out.python", "the same into an earlier result's arrays (out=), s per batch",
              lambda: rollouts_seconds(True))]

if __name__ == "__main__":
    raise SystemExit(run_cases(CASES))
