# Cause-and-effect studies of walking (book 7.13). Opt in, over the default config:
#   tools/run.sh --configfile config/studies_walking.yaml
# Each value is one walking prediction (about 1-2 min on one core); outputs under
# results/studies/<name>/<parameter>=<value>/ and the comparison table
# results/studies/_aggregate/<name>/comparison.parquet (+ figure outcomes.png).
# warm_start: previous solves the values in their listed order, each from the solution of
# the one before it (a continuation); guess (the default) solves each from the task's guess,
# independently (in parallel).
wholebody_studies:
  # a downward point load (lb) on the back (the task's `backpack` load, behind the chest).
  # Each from the guess: with the ZMP held at every switch, a continuation from 20 lb found
  # flatter-GRF optima at 40 and 60 lb (1-2 % lower effort, peak vertical GRF 1208 N at
  # 40 lb against 1299 N at 20 lb), the guess a monotone family (measured, Dec 2026)
  - {name: walking_backpack, task: config/tasks/walking.yaml, case: step, parameter: backpack_lb, values: [0, 20, 40, 60, 80], warm_start: guess}
  # a knee brace: the largest knee flexion allowed (deg); below the 55-65 deg mid-swing
  # clearance the step is infeasible, which the table records as the answer
  - {name: walking_knee_brace, task: config/tasks/walking.yaml, case: step, parameter: knee_flexion_max_deg, values: [138, 70, 60, 50], warm_start: previous}
  # body size: the 5th, 50th and 95th stature percentiles of US adult men, each body at the
  # model's proportions (config/anthropometry/us_adults_proportional.yaml: its mass is not a
  # mass percentile), the same step (1.2 m/s, 0.6 m), torque limits scaled by mass x stature
  - {name: walking_body_size, task: config/tasks/walking.yaml, case: step, parameter: body_percentile, values: [5, 50, 95],
     anthropometry: config/anthropometry/us_adults_proportional.yaml, sex: male}
