# Cost-weight identification of the walking step over joint-group efforts (issue 17 sec. 3).
# docs/realism.md ("The measured walk scored with the step's effort"): under the task's
# effort the measured walk pays 56 % of its effort at the ankle and 3.5 % in hip flexion,
# the prediction 39 % and 14 %; with constant normalisers each N m at the hip costs a third
# of one at the ankle. Whether people's relative costs of the joint groups differ from the
# torque limits' (tendon elasticity and muscle economy are not in the model) is what this
# fit asks of the training walk. Candidates: the step's effort over all DOFs and the efforts
# of the hips, knees and trunk over it (the task's terms effort_hip, effort_knee,
# effort_trunk: joint_torques over those DOFs only; each divided by its value at the
# feasible solution, book eq. 8.19), so raising one makes that group dearer against the
# ankles and arms. Its result is the task's weights (config/tasks/walking.yaml); "default"
# in its fit table is the effort alone. Opt in, over the default config:
#   tools/run.sh results/identify/walking/walking_groups_subject01/weights.parquet --configfile config/identify_walking_groups.yaml
# Train: the processed subject01 walk (its mean gait cycle); test: Schwartz 2008 Free (never fitted).
identify:
  - name: walking_groups_subject01
    description: "walking step: effort + hip, knee and trunk efforts, fitted to subject01_walk1, tested on Schwartz 2008 Free"
    task: config/tasks/walking.yaml
    case: step
    terms: [joint_torques, effort_hip, effort_knee, effort_trunk]
    default: {joint_torques: 1.0, effort_hip: 0.0, effort_knee: 0.0, effort_trunk: 0.0}
    start: {joint_torques: 0.4, effort_hip: 0.2, effort_knee: 0.2, effort_trunk: 0.2}
    train:
      - {trial: subject01_walk1}
    test:
      - {schwartz2008: Free}
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 40}
