# Cost-weight identification of the Millard 2017 stoop lift (issue 17 sec. 3; rule
# identify, predyn.identify). Opt in, over the default config:
#   tools/run.sh --configfile config/identify_lifting.yaml
# Two folds: fit on stoop1, test on stoop2, and the reverse (the test trial never enters
# the loss). Writes results/identify/lifting/<name>/{weights,history,fit}.parquet.
# Candidate cost terms: the case's normalised effort and stability (book eq. 8.19; each
# divided by its value at the feasible solution) and the effort on the joints' anatomical
# moment vectors (joint_moments). The six determinants over % lift height
# (predyn.validate.lifting) against results/mocap/<trial>/determinants.parquet and the box
# CSV beside the trial's C3D. Cost: one optimal lift solve per evaluation (10-30 s on one
# core, warm started); at most maxfev evaluations plus 4 fit solves per fold (~15-25 min
# per fold; not run to completion while this was written: see the README).
identify:
  - name: stoop_fold1
    description: "millard2017_stoop: effort + stability + moment effort, fitted to stoop1, tested on stoop2"
    task: config/tasks/lifting.yaml
    case: millard2017_stoop
    terms: [effort, stability, moment_effort]
    add_terms:
      - {type: joint_moments, normalise: true, name: moment_effort, weight: 0.0}
    default: {effort: 0.1, stability: 0.9, moment_effort: 0.0}
    start: {effort: 0.1, stability: 0.8, moment_effort: 0.1}
    train: [{trial: stoop1}]
    test: [{trial: stoop2}]
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 40}
  - name: stoop_fold2
    description: "millard2017_stoop: effort + stability + moment effort, fitted to stoop2, tested on stoop1"
    task: config/tasks/lifting.yaml
    case: millard2017_stoop
    terms: [effort, stability, moment_effort]
    add_terms:
      - {type: joint_moments, normalise: true, name: moment_effort, weight: 0.0}
    default: {effort: 0.1, stability: 0.9, moment_effort: 0.0}
    start: {effort: 0.1, stability: 0.8, moment_effort: 0.1}
    train: [{trial: stoop2}]
    test: [{trial: stoop1}]
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 40}
