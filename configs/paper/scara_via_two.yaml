# Paper §4.2, Experiment 2, in the paper's regime: as ../scara_via_two.yaml except for
#   learner.noise: per_step   the paper's per-time-step noise (eqs. 4–6, §3.2's "n time samples")
#   via weights 1e12/m²       the paper's units, 1e8 per cm² (Tables 2 and 4 imply J₀ ≈ 1.3e9–1.4e9)
# and the early horizon of the report, as in scara_via_one.yaml here.
name: paper_scara_via_two
robot:
  urdf: ../../robots/scara.urdf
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
    - {time: 0.15, space: cartesian, target: [0.17464, 0.09541, 0.0], weight: 1e12}
    - {time: 0.23, space: cartesian, target: [0.12834, 0.13215, 0.0], weight: 1e12}
  acceleration_weight: 1.0
  goal_weight: 1e6
  control_weight: 1e-8
learner:
  methods: [pi2, pi2-cma, pi2-kcca, pi2-kcca-shuffled]
  rollouts: 10
  updates: 100
  sigma: 10.0
  noise: per_step          # the paper regime (see the top)
seeds: 30
output: ../../results/paper/scara_via_two
report:
  early_update: 20
  paper_experiment: 2
