# The fourth experiment (the project's, not the paper's): the UR5 passes a via POSE, a
# position and an orientation, with a task-space DMP (dmp.space: task). The learners learn
# the pose DMP's 6 × 10 weights (3 position axes, 3 rotation axes); each rollout's tool
# poses become joints by IK per step, warm-started from the previous step, and are costed
# on those joints (acceleration, goal) plus the via pose on the tool frame by FK.
# Start, goal and demonstration are those of ur5_via_one.yaml (the paper's Experiment 3);
# the via position is its via-point. The via orientation is the demonstration's tool
# orientation at 0.5 s turned by 0.5 rad (28.6°) about the base z axis, so that neither
# part of the pose is met before learning (the demonstration misses it by 270 mm and 28°).
# Weights: 1 mm of via miss costs 100 as in ur5_via_one.yaml, and 1 mrad of orientation
# miss the same (orientation_weight = weight, per rad²).
# forcing_scaling none: under goal_minus_start an axis whose goal is near its start (here
# x moves 7 mm) could hardly be shaped; without the scaling every axis's forcing is its
# weight times the phase. sigma 10 as in the joint-space configs (not tuned).
name: ur5_via_pose
robot:
  urdf: ../robots/ur5.urdf
  base: base_link
  tip: tool0
dmp:
  space: task
  n_basis: 10
  duration: 1.0
  dt: 0.002
  forcing_scaling: none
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
    - time: 0.5
      space: cartesian
      target: [-0.32592, -0.55271, 0.23154]
      weight: 1e8
      orientation: [-0.0020222, 0.9233551, 0.0772401, 0.3760921]   # x, y, z, w
      orientation_weight: 1e8
  acceleration_weight: 1.0
  goal_weight: 1e6
  control_weight: 1e-8
learner:
  methods: [pi2, pi2-cma, pi2-coupled]
  rollouts: 10
  updates: 100
  sigma: 10.0
  noise: per_rollout
  coupling: {reference_joint: 0}   # pi2-coupled: the position x axis as the reference
seeds: 30
output: ../results/ur5_via_pose
report:
  via_tolerance_deg: 1.0
