# Paper §4.1, Experiment 1, in the paper's regime: the same robot, demonstration, via-point
# and weights as ../scara_via_one.yaml except for two keys, so that the two regimes compare:
#   learner.noise: per_step   the paper's reading: ε_{t,k} in eqs. 4–6 and ε̃ ∈ ℝ^{k×n} over
#                             "n time samples" (§3.2) are noise drawn at every time step;
#                             PI²-KCCA then records per-step samples and guides every step.
#   via weight 1e12/m²        the paper's units, 1e8 per cm²: the initial cost is then of the
#                             paper's order (its Tables 1 and 4 imply J₀ ≈ 4.4e9–4.8e9).
# The report shows the rates at update 20 too (report.early_update), where per-step
# PI²-CMA's rate is of the paper's order, beside the paper's Table 4.
name: paper_scara_via_one
robot:
  urdf: ../../robots/scara.urdf
  base: base_link
  tip: tool0
dmp:
  n_basis: 10
  duration: 0.5           # s; the paper's "0.3 min" is read as 0.3 s of a 0.5 s movement
  dt: 0.001
demonstration:
  kind: minimum_jerk
  start: {space: joint, joints: [0.0, 0.0, 0.0, 0.0]}          # tool at (0.20, 0, 0) m
  goal: {space: joint, joints: [0.7068, 1.1796, 0.0, 0.0]}     # tool at (0.045, 0.160, 0) m
task:
  via_points:
    - {time: 0.3, space: cartesian, target: [0.164, 0.112, 0.0], weight: 1e12}
  acceleration_weight: 1.0
  goal_weight: 1e6
  control_weight: 1e-8
learner:
  methods: [pi2, pi2-cma, pi2-kcca, pi2-kcca-shuffled]
  rollouts: 10
  updates: 100
  sigma: 10.0             # weight units; a rollout strays a few cm from the mean movement
  noise: per_step          # the paper regime (see the top)
seeds: 30
output: ../../results/paper/scara_via_one
report:
  early_update: 20
  paper_experiment: 1
