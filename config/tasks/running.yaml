task: running
kind: wholebody
description: >
  One symmetric step of running (left foot strike to right foot strike) with the 55-DOF
  model: a stance on the left foot, then a flight phase with no contact (no ground
  reaction: the six virtual generalized forces zero), T = L / V at a cited step rate, ZMP
  in the stance foot's polygon, friction, torsional friction, arm-leg coupling, mirror
  symmetry between 0 and T. The terms and transcription are walking's; the phase table,
  speed, step length and initial guess are the running task's. Feasibility first from the
  neutral posture with ramps, then dynamic effort (eq. 7.26, normalised).
source: "Xiang, Arora, Abdel-Malek (2019), ch. 7 (the walking formulation) with a flight phase; FORMULATION.md sec. 9"
model: config/models/wholebody.yaml
freeze: ["wrist_*", "clavicle_*", "neck_lower_*", "spine2_*", "spine3_*"]  # as walking (book 7.4.1)
contact_groups:
  heel_l: [heel_med_l, heel_lat_l]
  heel_r: [heel_med_r, heel_lat_r]
  ball_l: [ball_med_l, ball_lat_l]
  ball_r: [ball_med_r, ball_lat_r]
  toe_l: [toe_l]
  toe_r: [toe_r]
  foot_l: [heel_med_l, heel_lat_l, ball_med_l, ball_lat_l]
  foot_r: [heel_med_r, heel_lat_r, ball_med_r, ball_lat_r]
symmetry:
  negate: [pelvis_tz, pelvis_list, pelvis_rotation, "spine*_bending", "spine*_rotation", "neck_*_bending", "neck_*_rotation"]
gait:
  # 3 m/s at 172 steps/min: the preferred step rate of 45 recreational runners at their
  # preferred 2.9 m/s (Heiderscheit et al. 2011, Med Sci Sports Exerc 43(2):296-302), so
  # T = 60/172 = 0.349 s and L = V T = 1.05 m
  speed_m_s: 3.0
  step_length_m: 1.05
  source: "Heiderscheit BC, Chumanov ES, Michalski MP, Wille CM, Ryan MB (2011) Effects of step rate manipulation on joint mechanics during running. Med Sci Sports Exerc 43(2):296-302"
  # stance 0.25 s of the 0.349 s step (duty factor 0.36 of the stride, contact times of
  # 0.2-0.3 s at 3-4 m/s: Munro, Miller & Fuglevand 1987, J Biomech 20(2):147-155): the
  # foot lands flat (heel and ball points together; a heel alone is a line, no polygon),
  # rolls onto the ball and toe, then leaves the ground for the flight
  phases:
    - {name: foot_flat, duration: 0.36, contacts: [foot_l]}
    - {name: fore_foot, duration: 0.36, contacts: [ball_l, toe_l]}
    - {name: flight, duration: 0.28, contacts: []}
# the body the limits below are for (the model file's); a case with another `body` scales
# them by mass x stature, the c1 m g h form of Anderson et al. (2007)
torque_limits_body: {stature_m: 1.75, mass_kg: 78.0}
# passive joint moments (ligaments, capsules) in the dynamics: effort and torque limits see
# the active torques (docs/realism.md: little change on this step, J 0.376 -> 0.381)
passive_moments: {table: config/passive/anderson1999.yaml}
torque_limits_Nm:
  # hip, knee, ankle: Anderson et al. (2007) peak isometric strength c1 m g h of the
  # 18-25 y male mean (config/strength/anderson2007_table3.csv), larger of the two
  # directions, for 78 kg, 1.75 m: hip 0.161, knee 0.163, ankle 0.095 x 1339 N m.
  "hip_flexion_*": 216.0
  "knee_flexion_*": 218.0
  "ankle_dorsiflexion_*": 127.0
  # no cited table for the others: assumed bounds of the order of published peak
  # strengths, so that they normalise the effort and bound it, not fit data
  "hip_*": 150.0
  "ankle_inversion_*": 60.0
  "toe_flexion_*": 40.0
  "spine*": 150.0
  "neck*": 30.0
  "shoulder_*": 60.0
  "elbow_*": 50.0
  "forearm_*": 20.0
  default: 30.0
# walking's transcription with a knot at each phase switch: a cubic's acceleration is
# linear between knots, and the flight's centre of mass accelerates at exactly -g while
# the stance before it pushes at 2-3 body weights (with uniform knots the flight shares an
# interval with the stance: no feasible point found in 400 iterations).
# compile: gcc as walking (the inverse dynamics' Jacobian and Hessian with gcc -O1, once per
# body into the persistent cache; stairs has the same body and shares them): 3_m_s in one
# bench_walking.py process (--task config/tasks/running.yaml) 18.2 s warm, 54.6 s cold,
# 29.5 s in the virtual machine, the same J and 23 + 169 iterations
transcription: {control_points: 12, knots: phases, between: 0, gauss: 4, phase_points: 3, dynamic_constraints: quadrature, compile: gcc}
terms:
  # the torque limits normalise the effort; they are not path bounds here: they are peak
  # isometric strengths, and running's stance knee and ankle moments (2-3 N m/kg, largely
  # eccentric, where muscle is stronger than isometric) reach them
  - {type: joint_torques, mode: cost, normalise: true}
  - {type: contact, mode: path, hold_tolerance_m: 0.002}
  - type: foot_clearance
    mode: path
    min_height_m: 0.0
    points: [heel_med_r, heel_lat_r, ball_med_r, ball_lat_r, toe_r, heel_med_l, heel_lat_l, ball_med_l, ball_lat_l, toe_l]
  # force form: the margins times F_y, which is zero at touch-down from flight and at
  # toe-off (the ZMP itself is undefined there)
  - {type: zmp_support, mode: path, min_margin_m: 0.01, form: force}
  - {type: friction, mode: path, mu: 0.6, min_vertical_bw: 0.0}
  # no free-moment bound (walking's torsional friction, |m_y| <= 0.01 m x F_y): its rows
  # vanish with F_y at touch-down and toe-off, and with them the optimal stage did not
  # converge in 800 iterations (without them: 243; measured on 3_m_s)
  - {type: arm_leg_coupling, mode: path}
  - type: self_avoidance
    mode: path
    pairs: [{a: wrist_r, b: hip_r, radius_a_m: 0.04, radius_b_m: 0.08}, {a: wrist_l, b: hip_l, radius_a_m: 0.04, radius_b_m: 0.08}]
  - {type: symmetry, mode: endpoint, at: [start, end], accelerations: true}
  - {type: point_position, mode: endpoint, at: start, targets: step_start, axes: [x, z]}
initial:
  # degrees, m for pelvis_tx: the pelvis passes over the stance foot (at x = 0) and moves
  # one step length; the left leg swings back under the body, the right one forward with
  # its knee folded
  ramp:
    pelvis_tx: [-0.2, 0.85]
    hip_flexion_l: [25.0, -15.0]
    hip_flexion_r: [-15.0, 25.0]
  bump:
    knee_flexion_r: 80.0
    knee_flexion_l: 30.0
    elbow_flexion_*: 60.0
ipopt: {max_iter: 400, mumps_pivot_order: 5}
ipopt_feasible: {hessian_approximation: limited-memory}
ipopt_optimal: {mu_init: 1.0e-3, bound_push: 1.0e-6, bound_frac: 1.0e-6, perturb_always_cd: "yes", constr_viol_tol: 1.0e-10}
output: {profile_points: 101}
cases:
  - {name: 3_m_s}
  # 4 m/s at 180 steps/min (step rate rises slowly with speed, the step lengthens:
  # Heiderscheit et al. 2011 discuss 2.9 m/s; ~3 steps/s at 4 m/s), T = 0.333 s, L = 1.33 m;
  # contact about 0.2 s (Munro et al. 1987)
  - name: 4_m_s
    gait:
      speed_m_s: 4.0
      step_length_m: 1.33
      phases:
        - {name: foot_flat, duration: 0.3, contacts: [foot_l]}
        - {name: fore_foot, duration: 0.3, contacts: [ball_l, toe_l]}
        - {name: flight, duration: 0.4, contacts: []}
    initial: {ramp: {pelvis_tx: [-0.25, 1.08]}}
  # the same step with the stance's and flight's durations free (fractions of the step
  # within 0.1..0.6 each, the step's T = L / V kept; predyn.predict.time_warp), started
  # from 3_m_s's split (Munro et al.): it keeps that split within 1 %, a sharp local
  # minimum; another start ends elsewhere (docs/realism.md, "Free phase durations")
  - name: 3_m_s_free_phases
    gait:
      phases:
        - {name: foot_flat, duration: {initial: 0.36, min: 0.1, max: 0.6}, contacts: [foot_l]}
        - {name: fore_foot, duration: {initial: 0.36, min: 0.1, max: 0.6}, contacts: [ball_l, toe_l]}
        - {name: flight, duration: {initial: 0.28, min: 0.1, max: 0.6}, contacts: []}
