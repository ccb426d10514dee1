# Paper §4.3, Experiment 3: the UR5 passes one via-point far from the demonstration.
# Start, goal and via-point are the paper's (mm in the paper, m here, base frame); the
# start and goal joints come from position-only IK, seeded at a common elbow-up pose.
# The paper gives no timing: the movement lasts 1 s and the via-point is at half of it,
# 0.5 s (the project's choice).
# Cost weights with the same meaning as in scara_via_one.yaml (1 mm via miss ↔ 100).
name: ur5_via_one
robot:
  urdf: ../robots/ur5.urdf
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
  methods: [pi2, pi2-cma, pi2-kcca, pi2-kcca-shuffled]
  rollouts: 10
  updates: 100
  sigma: 10.0
  noise: per_rollout
  cma:                    # covariance adaptation of every method but pi2 (template.yaml)
    learning_rate: 0.5    # η, the project's default; the README's coupled-exploration
                          # benchmark compares methods at this η
    evolution_path: {enabled: false}   # off: not better everywhere (README, coupled exploration)
  coupling: {reference_joint: 0}       # pi2-coupled: the paper's joint 1
  guidance: none          # KCCA guidance of the base methods (pi2-kcca has its own)
seeds: 30
output: ../results/ur5_via_one
report:
  paper_experiment: 3
