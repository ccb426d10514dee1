# Paper §4.2, Experiment 2: the SCARA passes two via-points, FK of joints (0.4, 0.2) and
# (0.4, 0.8) (docs/design.md §5), at 0.15 s and 0.23 s of the 0.5 s movement.
# Cost weights as in scara_via_one.yaml (same meaning per via-point).
name: scara_via_two
robot:
  urdf: ../robots/scara.urdf
  base: base_link
  tip: tool0
dmp:
  n_basis: 10
  duration: 0.5
  dt: 0.001
demonstration:
  kind: minimum_jerk
  start: {space: joint, joints: [0.0, 0.0, 0.0, 0.0]}
  goal: {space: joint, joints: [0.7068, 1.1796, 0.0, 0.0]}
task:
  via_points:
    - {time: 0.15, space: cartesian, target: [0.17464, 0.09541, 0.0], weight: 1e8}
    - {time: 0.23, space: cartesian, target: [0.12834, 0.13215, 0.0], weight: 1e8}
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
output: ../results/scara_via_two
report:
  paper_experiment: 2
