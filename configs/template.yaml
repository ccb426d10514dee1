# Template of an experiment config for `pi2kcca-cli run` (and `validate`). Every key is
# shown with its default (or an example where there is none) and what it means.
# Unknown keys, wrong types and out-of-range values are errors naming the key.
# Limits (python/pi2kcca/config_limits.py): every number finite (no .inf/.nan); joint
# values and positions within ±1e6; a config file at most 1 MiB of UTF-8 text, nested at
# most 50 deep; a CSV at most 64 MiB; one run at most about 2 GB of working data
# (rollouts × steps × DOFs, × n_basis with per-step noise, plus the weights of every update).
# Paths are relative to this file. Units are SI: m, rad, s.

name: template                # optional: title of the report; default: the file's name

robot:                        # optional: needed for Cartesian via-points, starts or goals
  urdf: ../robots/scara.urdf  # URDF file (kinematics only)
  base: base_link             # optional: first link of the chain; default: the URDF root
  tip: tool0                  # optional: last link (the tool point); default: the one leaf

dmp:                          # Dynamical Movement Primitive (paper eq. 1)
  n_basis: 10                 # basis functions per DOF (1 … 1000)
  duration: 0.5               # movement duration τ in s (> 0)
  dt: 0.001                   # integration and sampling step in s (< duration; at most
                              # 1000000 steps: duration/dt + 1 ≤ 1e6)
  alpha_z: 25.0               # spring gain α_z (> 0, ≤ 1e6); the Euler step must be stable:
                              # x = α_z·dt/duration < 2 and x·(2 + β_z·dt/duration) < 4
  beta_z: null                # damper gain β_z (> 0, ≤ 1e6); null: α_z/4 (critically damped)
  phase_end: 0.01             # phase s at t = τ, in (0, 1)
  forcing_scaling: goal_minus_start   # goal_minus_start (f scaled by g − y0) | none
  fit_method: lwr             # lwr (paper eqs. 2–3) | least_squares
  space: joint                # joint: a DMP of the joints | task: a pose DMP of the tool
                              # (3 position + 3 orientation DOFs, unit quaternion), fitted to
                              # the demonstration's tool poses (FK of its joints; one
                              # demonstration, needs robot); each rollout becomes joints by IK
                              # per step from the previous step's joints (step 0: the
                              # demonstration's first joints), costed on those joints, the goal
                              # cost against the demonstration's last joints. A rollout leaving
                              # the robot's reach stops the arm at its first unreachable step
                              # (joints held to the end, costed as that; the run's log names it).
                              # learner.sigma then has 1 or 6 values

demonstration:                # the movement the DMP is fitted to
  kind: minimum_jerk          # minimum_jerk (start → goal) | csv
  start:                      # minimum_jerk only; a point is one of:
    space: joint              #   joint: joints: [one value per robot joint]
    joints: [0.0, 0.0, 0.0, 0.0]
  goal:                       #   cartesian: position: [x, y, z] of the tool point, solved
    space: cartesian          #   by position-only IK from ik_seed (one value per joint)
    position: [0.045, 0.160, 0.0]
    ik_seed: [0.7, 1.2, 0.0, 0.0]
  csv: null                   # kind csv only: file with one row per dt step over duration
                              # (duration/dt + 1 rows), one column per joint, optional header
# Several demonstrations of the skill: a list of such mappings (each with its own kind,
# start, goal or csv; keys then read demonstration[i]...). One DMP is fitted to all of
# them (start and goal their means, LWR on their stacked forcing targets); the report
# adds plots/demonstrations.png with their spread beside the fitted movement.

task:                         # costs of a rollout (paper eq. 4)
  via_points:                 # zero or more; each passes `target` at `time`
    - time: 0.3               # s, within (0, duration]
      space: cartesian        # cartesian: target is the tool point [x, y, z] (needs robot)
                              # joint: target has one value per joint
      target: [0.164, 0.112, 0.0]
      weight: 1e8             # w_via (> 0, ≤ 1e20): cost w_via·‖x(t) − target‖²
      orientation: null       # dmp.space task, space cartesian only: a via POSE, the tool's
                              # orientation [x, y, z, w] at `time` (normalised; not all zero)
      orientation_weight: null  # with orientation (> 0, ≤ 1e20): cost w_rot·θ², θ the angle
                              # (rad) of the rotation from the tool's orientation to it
  acceleration_weight: 1.0    # w_acc (0 … 1e20, as every cost weight): w_acc·Σ_dof ÿ²·dt per step
  goal_weight: 1e6            # w_goal (≥ 0): w_goal·‖y_N − g‖² at the end
  goal_velocity_weight: 0.0   # (≥ 0): weight of ‖ẏ_N‖² at the end
  control_weight: 1e-8        # r (≥ 0), R = r·I: ½(θ + Mε)ᵀR(θ + Mε) per step
  joint_limit_weight: 0.0     # (≥ 0): weight of the squared joint-limit violation per step

learner:                      # PI² and its variants
  methods: [pi2, pi2-cma, pi2-kcca]   # any of pi2, pi2-cma, pi2bb, pi2-kcca, pi2-kcca-shuffled,
                              # pi2-coupled, pi2-block (each once). pi2-kcca-shuffled is PI²-KCCA
                              # with the reference joint's canonical variates permuted among the
                              # batch's rollouts before they predict the other joints: the control
                              # that keeps the guided noise's size and removes its link to joint 1.
                              # pi2-coupled: one covariance over all joints' weights with the PCM's
                              # pattern (each joint's own block and its blocks with the reference
                              # joint); pi2-block: the same without cross blocks (its control)
  rollouts: 10                # K rollouts per update (2 … 10000)
  updates: 100                # updates per run (1 … 1000000)
  sigma: 10.0                 # initial exploration std of the weights (> 0, ≤ 1e6): one value,
                              # or one per DOF
  noise: per_rollout          # per_rollout (one ε per rollout) | per_step (the paper's ε_t,k)
  h: 10.0                     # eliteness h of the probabilities (eq. 5, > 0, ≤ 1e6)
  covariance: default         # how Σ changes per update: default (decay for pi2, adapt for
                              # the others) | decay | adapt
  decay: 0.99                 # Σ × decay per update when it decays (pi2), in (0, 1]
  reuse: 0                    # best earlier rollouts re-used per update (< rollouts)
  cma:                        # covariance adaptation (every method but pi2; pi2 too with
                              # covariance: adapt)
    learning_rate: 0.5        # η in (0, 1]: Σ ← (1 − η)Σ + η Σ_new (1: follow a 10-sample estimate)
    min_relative_eigenvalue: 0.001   # eigenvalue floor relative to the largest, in [0, 1)
                              # (pi2-coupled, pi2-block: the largest of the whole matrix)
    min_eigenvalue: 1e-10     # absolute eigenvalue floor (> 0, ≤ 1e20)
    max_eigenvalue: 1e12      # absolute eigenvalue ceiling (> min_eigenvalue, ≤ 1e20)
    evolution_path:           # CMA-ES cumulation: a rank-one update c1·p·pᵀ along the
                              # smoothed mean steps p, Σ ← (1 − η − c1)Σ + ηΣ_new + c1·p·pᵀ
      enabled: false          # true: use it
      learning_rate: 0.1      # c1 in (0, 1), with learning_rate + c1 ≤ 1
      decay: 0.7              # path decay 1 − c_c in [0, 1): p ← decay·p + √((1 − decay²)μ_eff)·δθ
  guidance: none              # KCCA guidance of every listed base method (pi2, pi2-cma, pi2bb,
                              # pi2-coupled, pi2-block): none | kcca | kcca-shuffled. pi2-kcca
                              # is pi2-cma with kcca, pi2-kcca-shuffled pi2-cma with
                              # kcca-shuffled (not listed together with a guidance here)
  kcca:                       # the guidance (pi2-kcca(-shuffled), or guidance above): KCCA of
                              # the joints' noise and PCM guidance (§3)
    trate_max: 0.4            # Trate above this: record (fit KCCA, update the PCM)
    trate_min: 0.2            # Trate below this (≤ trate_max): guided exploration
    n_max: 100                # most noise samples kept for KCCA (7 … 5000; ≥ 7: 3 train + 4 test)
    kappa: 0.01               # KCCA regularisation κ (> 0, ≤ 1e6), ridge n·κ
    reference_joint: 0        # index of the reference joint (the paper's joint 1)
    significance: 0.05        # level of the held-out Fisher-z test of each coupling, in (0, 1)
    recorded_steps: 10        # noise per_step: evenly spaced time steps recorded per update
                              # (each adds `rollouts` samples weighted by that step's P)
    diagnostic_permutations: 10   # dependence diagnostic: refits per coupling and PCM fit with
                              # the joint's noise permuted within each update (0: none)
  coupling:                   # pi2-coupled
    reference_joint: 0        # index of the joint coupled to every other (the paper's joint 1)

seeds: 30                     # runs per method (1 … 100000)
first_seed: 0                 # the seeds are first_seed … first_seed + seeds − 1 (≥ 0); a seed's
                              # run is the same whatever the others; `run --first-seed` overrides it
report:                       # optional: settings of the report only (no run depends on them)
  via_tolerance_mm: 1.0       # a Cartesian via-point missed by more than this (mm, > 0) after
                              # the last update gets a convergence note in the verdict
  via_tolerance_joint: 0.01   # the same for joint-space via-points (rad, or m for prismatic)
  via_tolerance_deg: 1.0      # the same for the orientation of via poses (degrees, > 0)
  early_update: 20            # also the reduction rate after this many updates (≥ 1; capped
                              # at learner.updates), as the paper's curves flatten early
  paper_experiment: null      # null | 1 | 2 | 3: the paper's experiment whose Table 4 rates and
                              # implied initial cost the report shows beside the measured ones
output: ../results/template   # optional: results folder; default results/<name> in the
                              # current folder; `run --out` overrides it
