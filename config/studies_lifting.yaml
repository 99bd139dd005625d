# Studies of the lifting task (issue 11 sec. 2 and 4; predyn.tasks.lifting_study). Opt in,
# over the default config:
#   tools/run.sh --configfile config/studies_lifting.yaml
# (or one of them; tools/run.sh takes the target before or after --configfile:
#   tools/run.sh --configfile config/studies_lifting.yaml results/fatigue/repeated/every_30s.parquet;
#   plain snakemake reads every word after --configfile as a config file: give the target first)
# Outputs:
#   results/studies/_aggregate/lifting_pareto/pareto.parquet (+ pareto.png)
#   results/studies/_aggregate/lifting_mass_strength/mass_strength.parquet (+ mass_strength.png)
#   results/fatigue/repeated/<case>.parquet (+ results/figures/fatigue/repeated_<case>.png)
# Costs on one shared core (measured 2026-12): a Pareto point 10-30 s (78 s when it runs
# into IPOPT's 500 iterations), the 11-point front ~5 min; a mass x strength point 20-60 s;
# a repeated lift 25-75 s (8 lifts 5-7 min). Each rule is one job.
lifting_studies:
  task: config/tasks/lifting.yaml
  # the strength stage's surfaces (rule fit_strength), for the strength_limits term
  surfaces: results/strength/fits.parquet
  # effort (w1) against stability (w2 = 1 - w1): solved in this order, each point from
  # its neighbour's optimum; w1 = 1 first (stability only, w1 = 0, from the task's
  # initial guess did not converge in 500 iterations: measured)
  pareto: {case: box_9kg, w1: [1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1, 0.0]}
  # box mass (kg) x strength percentile (%): a point the person cannot do is the answer
  # "cannot lift" with the binding joint
  mass_strength: {case: box_9kg, masses_kg: [5, 10, 15, 20, 25], percentiles: [5, 50, 95]}
  # the same lift repeated every period_s seconds, fatigue in the loop (three-compartment
  # model of the fatigue stage, F, R as rule simulate_fatigue picks them)
  repeated:
    percentile: 50
    cases:
      - {name: every_30s, case: box_9kg, period_s: 30, n_lifts: 8}
      - {name: every_120s, case: box_9kg, period_s: 120, n_lifts: 8}
