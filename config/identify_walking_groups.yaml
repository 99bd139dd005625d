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
# ankles and arms. Its result was the task's weights until the pelvis term (the second
# entry) joined them; "default" in its fit table is the effort alone. Opt in, over the default config:
#   tools/run.sh results/identify/walking/walking_groups_subject01/weights.parquet --configfile config/identify_walking_groups.yaml
# Train: the processed subject01 walk (its mean gait cycle); test: Schwartz 2008 Free (never fitted).
identify:
  - name: walking_groups_subject01
    description: "walking step: effort + hip, knee and trunk efforts, fitted to subject01_walk1, tested on Schwartz 2008 Free"
    task: config/tasks/walking.yaml
    case: step
    # as this fit was made: without the task's pelvis term (identified after it, below)
    drop_terms: [pelvis_rotation, pelvis_obliquity, pelvis_tilt]
    terms: [joint_torques, effort_hip, effort_knee, effort_trunk]
    default: {joint_torques: 1.0, effort_hip: 0.0, effort_knee: 0.0, effort_trunk: 0.0}
    start: {joint_torques: 0.4, effort_hip: 0.2, effort_knee: 0.2, effort_trunk: 0.2}
    # the loss's determinants as this fit was made (the training walk's cycles carried no
    # frontal-plane determinants then)
    determinants: [hip_flexion_l, knee_flexion_l, ankle_dorsiflexion_l, pelvic_tilt, pelvic_rotation]
    train:
      - {trial: subject01_walk1}
    test:
      - {schwartz2008: Free}
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 40}
  # The same joint-group efforts and a pelvis held facing forward (a dof_value cost, the
  # integral of the pelvis's rotation squared): with the group weights above the pelvis still
  # turns +-34 deg (Schwartz: +-4.4; docs/realism.md: no physics term of the torque model
  # limits it, a turn that costs no torque lengthens the step at the pelvis). Whether such a
  # criterion belongs in the cost, and how much, is asked of the training walk; "default" in
  # its fit table is the task's cost as it was (the weights above, no pelvis term). Its
  # result is the task's cost now (docs/realism.md, "The pelvis's rotation in the cost").
  #   tools/run.sh results/identify/walking/walking_groups_pelvis_subject01/weights.parquet --configfile config/identify_walking_groups.yaml
  - name: walking_groups_pelvis_subject01
    description: "walking step: effort + hip, knee and trunk efforts + pelvis rotation, fitted to subject01_walk1, tested on Schwartz 2008 Free"
    task: config/tasks/walking.yaml
    case: step
    # without the task's obliquity and tilt terms (identified after it, below)
    drop_terms: [pelvis_obliquity, pelvis_tilt]
    terms: [joint_torques, effort_hip, effort_knee, effort_trunk, pelvis_rotation]
    # the task's pelvis_rotation term (config/tasks/walking.yaml) is this fit's result; it
    # was run with the term added here (add_terms, weight 0) before the task had it
    default: {joint_torques: 0.171542, effort_hip: 0.380855, effort_knee: 0.425613, effort_trunk: 0.021990, pelvis_rotation: 0.0}
    start: {joint_torques: 0.16, effort_hip: 0.36, effort_knee: 0.40, effort_trunk: 0.02, pelvis_rotation: 0.06}
    # the loss's determinants as this fit was made (the training walk's cycles carried no
    # frontal-plane determinants then)
    determinants: [hip_flexion_l, knee_flexion_l, ankle_dorsiflexion_l, pelvic_tilt, pelvic_rotation]
    train:
      - {trial: subject01_walk1}
    test:
      - {schwartz2008: Free}
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 40}
  # The task's cost and a pelvis held level and at its home tilt as well as facing forward
  # (dof_value costs on pelvis_list and pelvis_tilt beside pelvis_rotation: a carrier of
  # the head, arms and trunk kept steady, as Kim et al. 2005's trunk-upright criterion;
  # book ch. 7 sec. 7.1), all seven weights fitted again once the torque limits were held
  # at every quadrature point (docs/realism.md, "Torque limits between the knots": the
  # task's weights had been fitted to an optimum that exceeded them between the knots).
  # With the task's cost the step lists its pelvis +-15 deg (Schwartz: +-4.1) and adducts
  # the hip -22..10 deg (Schwartz -7.1..5.2); a probe with the obliquity alone (weight 0.05)
  # held it at +-5.6 deg and tipped the pelvis forward to 23 deg (Schwartz 10.5-12.5): the
  # pelvis's tilt is nearly free too (docs/realism.md, "tilt held"). The training walk's
  # cycles now carry the frontal-plane determinants (hip adduction, pelvic obliquity), so
  # the loss reads all seven; "default" in its fit table is the task's cost before this fit.
  #   tools/run.sh results/identify/walking/walking_pelvis_orientation_subject01/weights.parquet --configfile config/identify_walking_groups.yaml
  - name: walking_pelvis_orientation_subject01
    description: "walking step: effort, hip, knee and trunk efforts, pelvis rotation, obliquity and tilt, fitted to subject01_walk1 (sagittal and frontal determinants), tested on Schwartz 2008 Free"
    task: config/tasks/walking.yaml
    case: step
    terms: [joint_torques, effort_hip, effort_knee, effort_trunk, pelvis_rotation, pelvis_obliquity, pelvis_tilt]
    # the task's pelvis_obliquity and pelvis_tilt terms (config/tasks/walking.yaml) are this
    # fit's result; it was run with them added here (add_terms, weight 0, each normalised at
    # the feasible solution) before the task had them
    default: {joint_torques: 0.192027, effort_hip: 0.416450, effort_knee: 0.269124, effort_trunk: 0.075521, pelvis_rotation: 0.046877, pelvis_obliquity: 0.0, pelvis_tilt: 0.0}
    # the obliquity and tilt terms small at the start: divided by their values at the
    # feasible solution (a nearly level pelvis there), a weight of 0.05 is already strong
    start: {joint_torques: 0.19, effort_hip: 0.41, effort_knee: 0.27, effort_trunk: 0.075, pelvis_rotation: 0.045, pelvis_obliquity: 0.01, pelvis_tilt: 0.01}
    train:
      - {trial: subject01_walk1}
    test:
      - {schwartz2008: Free}
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 36}
  # The same seven weights fitted again once the step's stance could rise onto its forefoot
  # (the start's trailing ball targets within 5 mm and the trailing heel 1 cm up at heel
  # strike: docs/realism.md, "The list is a flat-footed terminal stance"): the weights above
  # were fitted to a step whose heel stayed down and whose pelvis listed +-15 deg, which the
  # obliquity term held against. "default" in its fit table is the task's cost before this fit.
  # Each inner solve starts from the task's feasible point (inner_start: guess), the path of
  # the task's own prediction: warm started along the simplex's path (the default) this fit
  # reached train loss 6.9 deg with a hip effort weight of 0.003, but the step predicted
  # from its guess with those weights ended elsewhere (hip extension moment 2.6 N m/kg,
  # Schwartz 0.73; docs/realism.md, "Heel rise adopted, and the weights fitted again").
  #   tools/run.sh results/identify/walking/walking_heel_rise_subject01/weights.parquet --configfile config/identify_walking_groups.yaml
  - name: walking_heel_rise_subject01
    description: "walking step with heel rise: effort, hip, knee and trunk efforts, pelvis rotation, obliquity and tilt, fitted to subject01_walk1 (sagittal and frontal determinants), tested on Schwartz 2008 Free"
    task: config/tasks/walking.yaml
    case: step
    inner_start: guess
    terms: [joint_torques, effort_hip, effort_knee, effort_trunk, pelvis_rotation, pelvis_obliquity, pelvis_tilt]
    default: {joint_torques: 0.118379, effort_hip: 0.348602, effort_knee: 0.439753, effort_trunk: 0.018236, pelvis_rotation: 0.047214, pelvis_obliquity: 0.021438, pelvis_tilt: 0.006378}
    start: {joint_torques: 0.118379, effort_hip: 0.348602, effort_knee: 0.439753, effort_trunk: 0.018236, pelvis_rotation: 0.047214, pelvis_obliquity: 0.021438, pelvis_tilt: 0.006378}
    train:
      - {trial: subject01_walk1}
    test:
      - {schwartz2008: Free}
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 36}
