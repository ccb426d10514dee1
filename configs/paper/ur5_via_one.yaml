# Paper §4.3, Experiment 3, in the paper's regime: as ../ur5_via_one.yaml except for
#   learner.noise: per_step   the paper's per-time-step noise (eqs. 4–6, §3.2's "n time samples")
#   via weight 1e12/m²        the paper's units, 1e8 per cm² (Tables 3 and 4 imply J₀ ≈ 1.6e10–1.8e10)
# and the early horizon of the report, as in scara_via_one.yaml here.
name: paper_ur5_via_one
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
    - {time: 0.5, space: cartesian, target: [-0.32592, -0.55271, 0.23154], weight: 1e12}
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
output: ../../results/paper/ur5_via_one
report:
  early_update: 20
  paper_experiment: 3
