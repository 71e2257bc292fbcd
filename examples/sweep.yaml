# An example sweep spec for `frontview sweep examples/sweep.yaml`.
#
# Every (grid point, seed) pair is one run: generate the scenario for the seed,
# apply the point's overrides, simulate, compute the metrics. The results go
# to out/sweep-<name>/ (runs.csv: one row per run; summary.csv and summary.md:
# per grid point, each metric's mean and confidence interval over the seeds).
# The format is documented in frontview.experiments.sweep.
name: example

# The base scenario: a generator makes a new random scenario for every seed
# (cameras, targets and their motions differ), so the seeds vary and the
# intervals mean something. Alternatively `scenario: paper-fig6` (a built-in
# name, a YAML path relative to this file, or an inline scenario mapping);
# a scenario without randomness gives identical runs on every seed, and
# `frontview sweep` warns about it.
generator: {n_cameras: 4, n_targets: 3, duration: 8.0, battery_capacity: 40}

seeds: 3                   # or a list [0, 4, 9], or {start: 100, count: 20}

# A mapping of key -> values (their product is the grid), or a list of such
# mappings (their union). Keys are dotted paths into the scenario document
# (sim.duration, robot_defaults.battery.capacity, robots.0.max_speed),
# `policy` and `policy.<option>`, or with a generator `generator.<field>`.
grid:
  - policy: [paper, nearest, static]
  - generator.n_targets: [5]
    policy: [paper]

metrics: [mean_evaluation, coverage, cameras_used_mean, lifetime]   # default: all
lifetime: {level: 0.3, window: 4}      # team lifetime: coverage >= level over the window
