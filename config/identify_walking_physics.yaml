# Cost-weight identification of the walking step over physical criteria (issue 17 sec. 3):
# the candidates are the effort and the two new terms that each moved the step towards the
# measured walks in the ablations (docs/realism.md, "New terms"): the book's mechanical
# energy (eq. 5.8) and head stability (the head's accelerations, Veerkamp et al. 2021) - no
# criterion on the pelvis itself. Opt in, over the default config:
#   tools/run.sh results/identify/walking/walking_physics_subject01/weights.parquet --configfile config/identify_walking_physics.yaml
# Train: the processed subject01 walk (its mean gait cycle); test: Schwartz 2008 Free (never fitted).
identify:
  - name: walking_physics_subject01
    description: "walking step: effort + mechanical energy + head stability, fitted to subject01_walk1, tested on Schwartz 2008 Free"
    task: config/tasks/walking.yaml
    case: step
    # over the book's effort alone, as this fit was made: the task's joint-group efforts and pelvis term left out
    drop_terms: [effort_hip, effort_knee, effort_trunk, pelvis_rotation, pelvis_obliquity, pelvis_tilt]
    terms: [joint_torques, mechanical_energy, head_stability]
    add_terms:
      - {type: mechanical_energy, name: mechanical_energy, weight: 0.0}
      - {type: point_acceleration, name: head_stability, points: [head_front_r, head_front_l, head_back_r, head_back_l], weight: 0.0}
    default: {joint_torques: 1.0, mechanical_energy: 0.0, head_stability: 0.0}
    start: {joint_torques: 0.6, mechanical_energy: 0.2, head_stability: 0.2}
    # the loss's determinants as this fit was made (the training walk's cycles carried no
    # frontal-plane determinants then)
    determinants: [hip_flexion_l, knee_flexion_l, ankle_dorsiflexion_l, pelvic_tilt, pelvic_rotation]
    train:
      - {trial: subject01_walk1}
    test:
      - {schwartz2008: Free}
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 25}
