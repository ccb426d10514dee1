# Sensitivity check of ur5_via_one.yaml: identical except that PI2-KCCA records and guides at
# Trate thresholds of 0.1, so that the guidance acts far more often than with the paper's
# 0.4 / 0.2. PI2-CMA, PI2-KCCA and its shuffled control are compared.
# Paper §4.3, Experiment 3: the UR5 passes one via-point far from the demonstration.
# Start, goal and via-point are the paper's (mm in the paper, m here, base frame); the
# start and goal joints come from position-only IK, seeded at a common elbow-up pose.
# The paper gives no timing: the movement lasts 1 s and the via-point is at half of it,
# 0.5 s (the project's choice).
# Cost weights with the same meaning as in scara_via_one.yaml (1 mm via miss ↔ 100).
name: ur5_via_one_trate_0.1
robot:
  urdf: ../../robots/ur5.urdf
  base: base_link
  tip: tool0
dmp:
  n_basis: 10
  duration: 1.0
  dt: 0.002
demonstration:
  kind: minimum_jerk
  start:
    space: cartesian
    position: [0.08388, -0.17509, 0.60131]
    ik_seed: [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]
  goal:
    space: cartesian
    position: [0.09123, -0.63098, -0.29622]
    ik_seed: [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]
task:
  via_points:
    - {time: 0.5, space: cartesian, target: [-0.32592, -0.55271, 0.23154], weight: 1e8}
  acceleration_weight: 1.0
  goal_weight: 1e6
  control_weight: 1e-8
learner:
  methods: [pi2-cma, pi2-kcca, pi2-kcca-shuffled]
  rollouts: 10
  updates: 100
  sigma: 10.0
  noise: per_rollout
  kcca:                   # sensitivity check, NOT the paper's thresholds (0.4 / 0.2):
    trate_max: 0.1        # record after any 10 % drop of the noise-free cost
    trate_min: 0.1        # guide whenever the drop is below 10 %
seeds: 30
output: ../../results/ur5_via_one_trate_0.1
