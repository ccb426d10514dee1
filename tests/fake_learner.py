"""A stand-in for the core's Task, ViaPoint and Learner, for as long as the C++ learner has
no Python bindings: same constructor keywords and History fields, cheap numbers that
depend only on the seed. Used by conftest.py only when pi2kcca._core lacks Learner."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np

TERMS = ["acceleration", "via", "goal", "control", "limits"]


class ViaPoint(SimpleNamespace):
    def __init__(self, time, target, space="cartesian", weight=1.0):
        super().__init__(time=time, target=np.asarray(target, float), space=space, weight=weight)


class Task(SimpleNamespace):
    def __init__(self, via_points, robot=None, **weights):
        super().__init__(via_points=via_points, robot=robot, weights=weights)


class Learner:
    def __init__(self, dmp, task, method, rollouts, updates, dt, sigma, **options):
        if method not in ("pi2", "pi2-cma", "pi2bb", "pi2-kcca"):
            raise ValueError(f"unknown method {method}")
        self.dmp, self.task, self.method = dmp, task, method
        self.rollouts, self.updates, self.dt, self.sigma = rollouts, updates, dt, sigma

    def run(self, seed):
        rng = np.random.default_rng(seed)
        u, dofs, basis = self.updates, self.dmp.n_dofs, self.dmp.n_basis
        cost = 1000.0 * np.exp(-0.05 * np.arange(u + 1)) * np.exp(rng.normal(0, 0.1, u + 1))
        eps = rng.normal(0, 1.0, (u + 1, dofs, basis)).cumsum(axis=0)
        weights = self.dmp.weights[None] + eps
        final = self.dmp.rollout_batch(eps[-1][None], self.dt)
        kcca = self.method == "pi2-kcca"
        return SimpleNamespace(
            cost=cost, cost_terms=np.outer(cost, [0.5, 0.3, 0.1, 0.1, 0.0]), term_names=TERMS,
            rollout_mean_cost=cost[1:] * 1.5, rollout_min_cost=cost[1:] * 0.9,
            exploration=np.full((u + 1, dofs), 10.0), weights=weights,
            final={k: (v[0] if k != "time" else v) for k, v in final.items()},
            mode=[("record" if i % 3 == 0 else "guided") if kcca else "random" for i in range(u)],
            trate=1 - cost[1:] / cost[:-1],
            correlations=np.where(kcca, rng.uniform(0, 1, (u, dofs)), np.nan),
            pcm=np.where(kcca, rng.uniform(0, 1, (u, dofs, dofs)), np.nan),
            rollouts_per_update=self.rollouts,
        )
