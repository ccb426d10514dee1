# Sensitivity check of scara_via_one.yaml: identical except that PI2-KCCA records and guides at
# Trate thresholds of 0.1, so that the guidance acts far more often than with the paper's
# 0.4 / 0.2. PI2-CMA, PI2-KCCA and its shuffled control are compared.
# Paper §4.1, Experiment 1: the SCARA passes one via-point.
# Facts from docs/design.md §5; every key is explained in template.yaml.
#
# Cost weights (the project's choice, not the paper's, and not tuned to its figures):
#   acceleration 1      cost in rad²/s³ (Σ_dof ÿ²·dt); the demonstration's is ≈ 2.6e2.
#   via-point    1e8/m² a 1 mm miss costs 100, a third of the demonstration's acceleration
#                       cost: the via-point dominates until the tool is within about 1 mm
#                       (the demonstration misses it by 56 mm: cost ≈ 3.2e5).
#   goal         1e6/rad² 1 mrad off the goal (≈ 0.2 mm at the tool) costs 1.
#   control      1e-8   ½ r‖θ‖² per step: ≈ 2.7 for the demonstration's weights, a light
#                       regulariser (1 % of its acceleration cost).
name: scara_via_one_trate_0.1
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
    - {time: 0.3, space: cartesian, target: [0.164, 0.112, 0.0], weight: 1e8}
  acceleration_weight: 1.0
  goal_weight: 1e6
  control_weight: 1e-8
learner:
  methods: [pi2-cma, pi2-kcca, pi2-kcca-shuffled]
  rollouts: 10
  updates: 100
  sigma: 10.0             # weight units; a rollout strays a few cm from the mean movement
  noise: per_rollout
  kcca:                   # sensitivity check, NOT the paper's thresholds (0.4 / 0.2):
    trate_max: 0.1        # record after any 10 % drop of the noise-free cost
    trate_min: 0.1        # guide whenever the drop is below 10 %
seeds: 30
output: ../../results/scara_via_one_trate_0.1
