# Cost-weight identification of the walking step (issue 17 sec. 3; rule identify,
# predyn.identify). Opt in, over the default config:
#   tools/run.sh --configfile config/identify_walking.yaml
# Writes results/identify/walking/walking_subject01/{weights,history,fit}.parquet.
# Candidate cost terms: the step's effort (joint_torques, normalised by the torque limits)
# and the pelvis's rotation and list (dof_value costs: integral of the angle squared);
# each divided by its value at the feasible solution (book eq. 8.19). Train: the processed subject01 walk
# (results/mocap/subject01_walk1/cycles.parquet, rule cycles of the mocap stage: its mean
# gait cycle); test: the Schwartz 2008 Free-speed band (never fitted).
# Cost: each evaluation is one optimal solve of the step warm started from the last one
# (measured with these terms on 2 shared cores: build 18 s, feasible 24 s, first optimal
# 70 s, a warm-started one 33 s); at most `maxfev` evaluations plus 4 fit solves: about
# 25-40 min (not run to completion while this was written: see the README).
identify:
  - name: walking_subject01
    description: "walking step: effort + pelvis rotation and list, fitted to subject01_walk1, tested on Schwartz 2008 Free"
    task: config/tasks/walking.yaml
    case: step
    # over the book's effort alone, as this fit was made: the task's joint-group efforts and pelvis term left out
    drop_terms: [effort_hip, effort_knee, effort_trunk, pelvis_rotation, pelvis_obliquity, pelvis_tilt]
    terms: [joint_torques, pelvis_rotation, pelvis_list]
    add_terms:
      # a pelvis held facing forward and level (a stability criterion of the head-arms-trunk
      # carrier, as Kim et al. 2005's trunk-upright criterion; book ch. 7 sec. 7.1): the
      # ablations show no physics term that limits the step's pelvic rotation of +-27 deg
      # and obliquity of +-17 deg (docs/realism.md), so whether such a criterion belongs in
      # the cost, and how much, is left to the training walk
      - {type: dof_value, name: pelvis_rotation, dof: pelvis_rotation, value: 0.0, unit: deg, weight: 0.0}
      - {type: dof_value, name: pelvis_list, dof: pelvis_list, value: 0.0, unit: deg, weight: 0.0}
    default: {joint_torques: 1.0, pelvis_rotation: 0.0, pelvis_list: 0.0}
    start: {joint_torques: 0.8, pelvis_rotation: 0.1, pelvis_list: 0.1}
    # the loss's determinants as this fit was made (the training walk's cycles carried no
    # frontal-plane determinants then)
    determinants: [hip_flexion_l, knee_flexion_l, ankle_dorsiflexion_l, pelvic_tilt, pelvic_rotation]
    train:
      - {trial: subject01_walk1}
    test:
      - {schwartz2008: Free}
    optimizer: {method: Nelder-Mead, step: 1.0, xatol: 0.01, fatol: 0.01, maxfev: 40}
