# Template of a sweep file for `pi2kcca-cli sweep` (and `sweep --dry-run`). Every key is
# shown with its default (or an example where there is none) and what it means. Unknown
# keys, wrong types and out-of-range values are errors naming the key; so is any point
# whose experiment config would not be valid, before any run starts. Paths are relative
# to this file.

name: template                     # optional: the sweep's name; default: the file's name

base: ../scara_via_one.yaml        # the experiment config every point starts from

# The parameters to vary, by their key paths in the base config (keys joined by ".",
# list items as [i], e.g. task.via_points[0].weight). Give exactly one of grid and points.
grid:                              # every combination of the values, in this order
  learner.kcca.trate_max: [0.3, 0.4]
  learner.sigma: [5.0, 10.0]
# points:                          # or explicit points, each a mapping key path: value
#   - {learner.kcca.trate_max: 0.1, learner.kcca.trate_min: 0.05}
#   - {learner.kcca.trate_max: 0.4, learner.kcca.trate_min: 0.2, learner.sigma: 20.0}
# Not variable: name, output, seeds, first_seed and learner.methods (the keys below set them).

methods: [pi2-cma, pi2-kcca]       # optional: default the base config's learner.methods
seeds:                             # optional: default the base config's first_seed and seeds
  first_seed: 0                    # the first seed (≥ 0); a seed's run is the same in any sweep
  count: 30                        # runs per method and point: first_seed … first_seed + count − 1
updates: 100                       # optional: updates per run; default the base config's
                                   # (not together with a varied learner.updates)
output: ../../results/sweeps/template   # optional: the sweep's folder; default
                                   # results/sweeps/<name> in the working directory
