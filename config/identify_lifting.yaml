# Cost-weight identification of the Millard 2017 stoop lift (issue 17 sec. 3; rule
# identify, predyn.identify). Opt in, over the default config:
#   tools/run.sh --configfile config/identify_lifting.yaml
# Two folds: fit on stoop1, test on stoop2, and the reverse (the test trial never enters
# the loss). Writes results/identify/lifting/<name>/{weights,history,fit}.parquet.
# Candidate cost terms: the case's normalised effort and stability (book eq. 8.19; each
# divided by its value at the feasible solution) and the efforts of the legs and of the
# trunk (joint_torques over those DOFs only), which shift the relative cost of trunk, legs
# and arms (docs/realism.md: with one effort the lift extends the spine and lets the arms
# hang, trunk RMS 29-35 deg). The six determinants over % lift height
# (predyn.validate.lifting) against results/mocap/<trial>/determinants.parquet and the box
# CSV beside the trial's C3D. Cost: one optimal lift solve per evaluation (10-30 s on one
# core, warm started); at most maxfev evaluations plus 4 fit solves per fold (~15-25 min
# per fold; not run to completion while this was written: see the README).
identify:
  - name: stoop_fold1
    description: "millard2017_stoop: effort + leg and trunk efforts + stability, fitted to stoop1, tested on stoop2"
    task: config/tasks/lifting.yaml
    case: millard2017_stoop
    terms: [effort, effort_legs, effort_trunk, stability]
    add_terms:
      # joint-group efforts over the task's effort: raising one raises that group's share
      # (the relative costs of trunk, legs and arms are what no table gives)
      - {type: joint_torques, normalise: true, name: effort_legs, weight: 0.0, dofs: ["hip_*", "knee_*", "ankle_*"]}
      - {type: joint_torques, normalise: true, name: effort_trunk, weight: 0.0, dofs: ["spine*", "neck*"]}
    default: {effort: 0.1, effort_legs: 0.0, effort_trunk: 0.0, stability: 0.9}
    start: {effort: 0.1, effort_legs: 0.05, effort_trunk: 0.05, stability: 0.8}
    train: [{trial: stoop1}]
    test: [{trial: stoop2}]
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 25}
  - name: stoop_fold2
    description: "millard2017_stoop: effort + leg and trunk efforts + stability, fitted to stoop2, tested on stoop1"
    task: config/tasks/lifting.yaml
    case: millard2017_stoop
    terms: [effort, effort_legs, effort_trunk, stability]
    add_terms:
      # joint-group efforts over the task's effort: raising one raises that group's share
      # (the relative costs of trunk, legs and arms are what no table gives)
      - {type: joint_torques, normalise: true, name: effort_legs, weight: 0.0, dofs: ["hip_*", "knee_*", "ankle_*"]}
      - {type: joint_torques, normalise: true, name: effort_trunk, weight: 0.0, dofs: ["spine*", "neck*"]}
    default: {effort: 0.1, effort_legs: 0.0, effort_trunk: 0.0, stability: 0.9}
    start: {effort: 0.1, effort_legs: 0.05, effort_trunk: 0.05, stability: 0.8}
    train: [{trial: stoop2}]
    test: [{trial: stoop1}]
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 25}
  # the book's discomfort (sec. 3.7.4; predyn.predict.comfort_terms) on the four spine
  # flexions as a candidate beside the case's effort and stability (issue 17: the predicted
  # spine extends to -20..-29 deg during the lift where the measured one stays flexed).
  # benchmarks/ablate_lifting.py: with it at 0.1..1 beside effort 0.1 and stability 0.9 the
  # spine stays at neutral and the knees straight (docs/realism.md "Spine discomfort").
  # Three weights, two log-ratios; maxfev 10 to fit the time available (one fold ~10-15 min)
  - name: stoop_discomfort_fold1
    description: "millard2017_stoop: effort + stability + spine discomfort, fitted to stoop1, tested on stoop2"
    task: config/tasks/lifting.yaml
    case: millard2017_stoop
    terms: [effort, stability, discomfort]
    add_terms:
      - {type: discomfort, name: discomfort, weight: 0.0, dofs: ["spine*_flexion"]}
    default: {effort: 0.1, stability: 0.9, discomfort: 0.0}
    start: {effort: 0.1, stability: 0.8, discomfort: 0.1}
    train: [{trial: stoop1}]
    test: [{trial: stoop2}]
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 10}
  - name: stoop_discomfort_fold2
    description: "millard2017_stoop: effort + stability + spine discomfort, fitted to stoop2, tested on stoop1"
    task: config/tasks/lifting.yaml
    case: millard2017_stoop
    terms: [effort, stability, discomfort]
    add_terms:
      - {type: discomfort, name: discomfort, weight: 0.0, dofs: ["spine*_flexion"]}
    default: {effort: 0.1, stability: 0.9, discomfort: 0.0}
    start: {effort: 0.1, stability: 0.8, discomfort: 0.1}
    train: [{trial: stoop2}]
    test: [{trial: stoop1}]
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 10}
  # The spine's share of the effort (docs/realism.md "The end frame is not a rest posture,
  # and the spine's effort counts one moment four times"): the four spine flexions, each
  # normalised by 250 N m, count one extensor moment four times. An effort over every DOF
  # but the spine flexions beside the case's effort lowers the spine's relative cost as
  # its weight rises (weight 0: the task's cost), so the fit can choose how often the
  # spine is counted. Two log-ratios; maxfev 15.
  - &spine_share
    name: stoop_spine_share_fold1
    description: "millard2017_stoop: effort + effort without the spine flexions + stability, fitted to stoop1, tested on stoop2"
    task: config/tasks/lifting.yaml
    case: millard2017_stoop
    terms: [effort, effort_body, stability]
    add_terms:
      - {type: joint_torques, normalise: true, name: effort_body, weight: 0.0, exclude_dofs: ["spine*_flexion"]}
    default: {effort: 0.1, effort_body: 0.0, stability: 0.9}
    start: {effort: 0.1, effort_body: 0.1, stability: 0.8}
    train: [{trial: stoop1}]
    test: [{trial: stoop2}]
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 15}
  - &spine_share_fold2
    <<: *spine_share
    name: stoop_spine_share_fold2
    description: "millard2017_stoop: effort + effort without the spine flexions + stability, fitted to stoop2, tested on stoop1"
    train: [{trial: stoop2}]
    test: [{trial: stoop1}]
  # The same with each inner solve from the case's own feasible point (inner_start: guess):
  # the warm-started chain above ends in an optimum the case, solved from its guess, does not
  # reach (docs/realism.md); these weights are those of the case's own path.
  - <<: *spine_share
    name: stoop_spine_share_guess_fold1
    inner_start: guess
  - <<: *spine_share_fold2
    name: stoop_spine_share_guess_fold2
    inner_start: guess
  # The same candidates with the loss over the three determinants issue 17's lifting bars
  # name (hip, knee and trunk flexion; the fit table still reports all six): the six-angle
  # loss is dominated by the trunk's and shoulders' ~30 deg errors and traded the hips away.
  - <<: *spine_share
    name: stoop_spine_share_hkt_fold1
    description: "millard2017_stoop: effort + effort without the spine flexions + stability, loss over hip, knee, trunk; fitted to stoop1, tested on stoop2"
    determinants: [hip_flexion, knee_flexion, trunk_flexion]
    inner_start: guess
  - <<: *spine_share_fold2
    name: stoop_spine_share_hkt_fold2
    description: "millard2017_stoop: effort + effort without the spine flexions + stability, loss over hip, knee, trunk; fitted to stoop2, tested on stoop1"
    determinants: [hip_flexion, knee_flexion, trunk_flexion]
    inner_start: guess
