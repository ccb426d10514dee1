# PI²-KCCA's thresholds × exploration σ on the SCARA experiment (paper §4.1, Experiment 1).
# The paper fixes Trate_max = 0.4 (record when the cost falls faster) and Trate_min = 0.2
# (guide when it falls slower) and one σ, without saying how much the result depends on
# them. Each point runs PI²-CMA (the baseline, on the same seeds) and PI²-KCCA: three
# threshold pairs (the paper's and two that let recording happen more often, keeping its
# ratio min = max / 2) × three σ. Every key is explained in template.yaml beside this file.
name: scara_kcca_thresholds
base: ../scara_via_one.yaml
points:
  - {learner.kcca.trate_max: 0.1, learner.kcca.trate_min: 0.05, learner.sigma: 5.0}
  - {learner.kcca.trate_max: 0.1, learner.kcca.trate_min: 0.05, learner.sigma: 10.0}
  - {learner.kcca.trate_max: 0.1, learner.kcca.trate_min: 0.05, learner.sigma: 20.0}
  - {learner.kcca.trate_max: 0.2, learner.kcca.trate_min: 0.1, learner.sigma: 5.0}
  - {learner.kcca.trate_max: 0.2, learner.kcca.trate_min: 0.1, learner.sigma: 10.0}
  - {learner.kcca.trate_max: 0.2, learner.kcca.trate_min: 0.1, learner.sigma: 20.0}
  - {learner.kcca.trate_max: 0.4, learner.kcca.trate_min: 0.2, learner.sigma: 5.0}
  - {learner.kcca.trate_max: 0.4, learner.kcca.trate_min: 0.2, learner.sigma: 10.0}
  - {learner.kcca.trate_max: 0.4, learner.kcca.trate_min: 0.2, learner.sigma: 20.0}
methods: [pi2-cma, pi2-kcca]
seeds: {count: 30}
updates: 100
output: ../../results/sweeps/scara_kcca_thresholds
