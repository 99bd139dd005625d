task: walking
kind: wholebody
description: >
  One symmetric step of level walking (left heel strike to right heel strike) with the
  55-DOF model: T = L / V, ground contact per phase (book Table 7.2), ZMP in the support
  polygon, ground reactions from the two-step algorithm, friction, arm-leg coupling,
  wrist-hip self-avoidance, symmetry between 0 and T, knee flexion 60 +- 5 deg at
  mid-swing, the start foot positions for the step length. Feasibility first from the
  neutral posture (J = constant), then dynamic effort (eq. 7.26, normalised) with the
  efforts of the hips, knees and trunk and the pelvis's rotation beside it, their weights
  identified on a measured walk (rule identify).
source: "Xiang, Arora, Abdel-Malek (2019), ch. 7 (7.6-7.11); FORMULATION.md sec. 4, 9"
model: config/models/wholebody.yaml
# book 7.4.1: wrists, clavicles, neck and two spine joints frozen, 38 active DOFs. The
# book's list gives 36 if 'neck' meant both neck joints; it is read here as the lower
# neck joint (3 DOFs) so that the count is the book's 38 (17 frozen).
freeze: ["wrist_*", "clavicle_*", "neck_lower_*", "spine2_*", "spine3_*"]
contact_groups:  # the model's contact points per part of the foot
  heel_l: [heel_med_l, heel_lat_l]
  heel_r: [heel_med_r, heel_lat_r]
  ball_l: [ball_med_l, ball_lat_l]
  ball_r: [ball_med_r, ball_lat_r]
  toe_l: [toe_l]
  toe_r: [toe_r]
symmetry:
  # legs and arms swap sides with the same sign (anatomical signs on both sides); these
  # change sign: lateral translation, list and rotation of the pelvis, lateral bending and
  # axial rotation of spine and neck. pelvis_tx advances by one step length.
  negate: [pelvis_tz, pelvis_list, pelvis_rotation, "spine*_bending", "spine*_rotation", "neck_*_bending", "neck_*_rotation"]
gait:
  speed_m_s: 1.2
  step_length_m: 0.6
  # the phases of the step (u = 0: left heel strike; u = 1: right heel strike, the mirror
  # of u = 0), durations as fractions of the step. Ayyappa (1997) gait phases: stance 60 %
  # of the cycle with two 10 % double supports, so double support is 20 % of a step and
  # mid-stance (10-30 % of the cycle) is half of single support (0.4 + 0.4).
  source: "Ayyappa E. (1997) Normal human locomotion, part 1: basic concepts and terminology. J Prosthet Orthot 9(1):10-17"
  # contacts per phase: book Table 7.2. Departure from it (trailing foot on its toe only):
  # the trailing ball stays down until toe-off, as the fore-foot phase left it. With the
  # toe alone the ZMP, continuous across heel strike, would have to sit exactly on the toe
  # point there (the only point the fore-foot and double-support polygons share)
  phases:
    - {name: double_support, duration: 0.2, contacts: [heel_l, ball_r, toe_r]}
    - {name: rear_foot, duration: 0.4, contacts: [heel_l, ball_l]}
    - {name: fore_foot, duration: 0.4, contacts: [ball_l, toe_l]}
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
loads:
  # a backpack's weight (0 lb here; the study walking_backpack sets it through the NLP
  # parameter load:backpack): behind the chest, 15 cm behind and 5 cm above the origin of
  # the spine3 frame (the sternum marker is 13 cm in front of it)
  - {name: backpack, frame: spine3_rotation, position_m: [-0.15, 0.05, 0.0], mass_lb: 0.0}
# compile: gcc: the inverse dynamics' Jacobian and Hessian, which every dynamics node shares,
# compiled with gcc -O1 (the other large node functions with tcc) into the persistent cache
# (.cache/predyn/node_functions): about 45 s of compiling the first time this body is built,
# then loaded in milliseconds. The same numbers as the virtual machine (J to the last digit,
# the same iterations); bench_walking.py, one process, warm / cold / virtual machine: step
# 9.0 / 57.1 / 12.2 s, stride 27.1 / 75.1 / 36.8 s. Without gcc: the virtual machine.
# The terms that read the dynamics (torque limits, ZMP, friction) are held where the cost
# evaluates them, at 4 Gauss points per knot interval plus the knots and phase ends: with
# 3 points per phase on the constraint grid the ZMP left the polygon by up to 1 cm between
# them (measured on the 101-point profile grid; 4 Gauss points: inside at every point)
# 12 control points: the step's effort falls by 40 % from 8 to 12 and by 9 % more to 16,
# and the hip and knee moments with it (docs/realism.md, "The discretisation's
# convergence"); 8 were not converged
transcription: {control_points: 12, between: 0, gauss: 4, phase_points: 3, dynamic_constraints: quadrature, compile: gcc}
# the cost: the effort over every actuated DOF, the efforts of the hips, knees and trunk
# (each joint_torques over those DOFs) and the pelvis's rotation, obliquity and tilt (the
# integrals of those angles squared: a pelvis held facing forward, level and at its home
# tilt), each divided by its `cost_scale`, fixed: its value at a reference feasible solution
# (normalise_objectives, book eq. 8.19), so that every case, guess and study condition
# minimises the same function (divided by each case's own feasible point's values the
# weights meant up to 2.6 times more or less: docs/realism.md, "Torque limits between the
# knots, and the cost's normalisers"). The first five scales are the step's first stage
# from the Schwartz guess with the torque limits at the knots, the obliquity's and tilt's
# the same with the limits as below. Weights identified on subject01_walk1 (its sagittal
# and frontal determinants) at 12 control points, Schwartz 2008 held out
# (config/identify_walking_groups.yaml, entry walking_pelvis_orientation_subject01;
# docs/realism.md, "The pelvis's orientation in the cost"). No physics term of this
# torque-driven model limits the pelvis's turn or list (ablations in docs/realism.md: the
# turn costs no torque and lengthens the step at the pelvis); the pelvis terms stand for
# what does in people, with the sizes the training walk asks of them
normalise_objectives: true
terms:
  - {type: joint_torques, mode: cost, normalise: true, weight: 0.118379, cost_scale: 1.00135}
  - {type: joint_torques, mode: cost, normalise: true, name: effort_hip, dofs: ["hip_*"], weight: 0.348602, cost_scale: 0.325807}
  - {type: joint_torques, mode: cost, normalise: true, name: effort_knee, dofs: ["knee_*"], weight: 0.439753, cost_scale: 0.0514598}
  - {type: joint_torques, mode: cost, normalise: true, name: effort_trunk, dofs: ["spine*", "neck*"], weight: 0.018236, cost_scale: 0.190421}
  - {type: dof_value, mode: cost, name: pelvis_rotation, dof: pelvis_rotation, value: 0.0, unit: deg, weight: 0.047214, cost_scale: 0.0127506}
  - {type: dof_value, mode: cost, name: pelvis_obliquity, dof: pelvis_list, value: 0.0, unit: deg, weight: 0.021438, cost_scale: 0.0118732}
  - {type: dof_value, mode: cost, name: pelvis_tilt, dof: pelvis_tilt, value: 0.0, unit: deg, weight: 0.006378, cost_scale: 0.0686496}
  # torque limits: the legs' (hips, knees, ankles, which gait brings to them) at every
  # quadrature point as well as the knots and phase ends, the other DOFs' at the knots and
  # phase ends only (908 rows for all of them there; 1888 held everywhere). All held at the
  # knots only, the identified cost's optimum exceeded the ankle's limit between knots (1.11
  # and 1.14 of it on the 101-point grid in speed_1.4 and stride); all held everywhere, the
  # step's iterations end at another optimum (J 0.297 against 0.203, though the knots-only
  # optimum meets those rows too) at twice the solve time. docs/realism.md, "Torque limits
  # between the knots"; bench_walking.py variants knots_only_torque_limits,
  # torque_limits_everywhere. The summary's max_torque_limit_ratio checks all of them on
  # the output grid.
  - {type: joint_torques, mode: path, dofs: ["hip_*", "knee_*", "ankle_*"]}
  - {type: joint_torques, mode: path, grid: knots, exclude_dofs: ["hip_*", "knee_*", "ankle_*"]}
  - {type: contact, mode: path, hold_tolerance_m: 0.002}  # a stance foot point may move 2 mm from touch-down
  # the sole's corner points and the toes (the model's centre points heel_*, ball_* lie
  # off the med-lat lines and would block rolling over them)
  - type: foot_clearance
    mode: path
    min_height_m: 0.0
    points: [heel_med_r, heel_lat_r, ball_med_r, ball_lat_r, toe_r, heel_med_l, heel_lat_l, ball_med_l, ball_lat_l, toe_l]
  # 1 cm inside at the constraint points; at a contact switch inside both polygons, on the
  # edge they share (the heel edge at toe-off, the ball line at heel-off)
  - {type: zmp_support, mode: path, min_margin_m: 0.01}
  - {type: friction, mode: path, mu: 0.6, min_vertical_bw: 0.0}
  # the ground's vertical free moment held by torsional friction, |m_y| <= c F_y: without it
  # the ground pays for any yaw momentum; with it the thorax yaws 6-8 deg instead of 13 and
  # the arms swing 0.38 m instead of 0.24 m (docs/realism.md). c = 0.01 m: measured free
  # moments of walking are a few N m (Almosnino et al. 2009, BMC Sports Sci Med Rehabil 1:19)
  - {type: free_moment, mode: path, max_ratio_m: 0.01}
  - {type: arm_leg_coupling, mode: path}
  - type: self_avoidance
    mode: path
    pairs: [{a: wrist_r, b: hip_r, radius_a_m: 0.04, radius_b_m: 0.08}, {a: wrist_l, b: hip_l, radius_a_m: 0.04, radius_b_m: 0.08}]
  - {type: symmetry, mode: endpoint, at: [start, end], accelerations: true}
  - {type: dof_value, mode: endpoint, at: mid_swing, dof: knee_flexion_r, value: 60.0, tolerance: 5.0, unit: deg}
  # the start's foot positions (the step length and width): the leading heel and the
  # trailing toe where a neutral stance moved back has them; the trailing ball points within
  # 5 mm: they lie 2 cm from the toe joint's axis, so a foot on its forefoot (heel raised)
  # cannot put them where a flat foot has them. Held exactly (the book's form), they kept
  # the trailing heel down and the pelvis listed +-15 deg at heel strike (docs/realism.md,
  # "The list is a flat-footed terminal stance")
  - {type: point_position, mode: endpoint, at: start, targets: step_start, axes: [x, z], point_tolerance_m: {ball_med_r: 0.005, ball_lat_r: 0.005}}
  # terminal stance: the trailing heel is off the ground when the other foot strikes (heel
  # rise precedes the other side's initial contact: Perry & Burnfield 2010, Gait Analysis,
  # 2nd ed., ch. 4, terminal stance 31-50 % of the cycle); 1 cm, a lower bound, not a fit
  - {type: foot_clearance, mode: endpoint, at: heel_strike, points: trailing_heel, min_height_m: 0.01}
initial:
  normative: {speed_group: Free}  # hip, knee, ankle flexion and hip adduction (deg) when data_dir has them
  # otherwise (and for the other DOFs) degrees, m for pelvis_tx: the pelvis moves one step; the front (left) leg swings back
  # under the body, the right one forward
  ramp:
    pelvis_tx: [-0.3, 0.3]
    hip_flexion_l: [20.0, -15.0]
    hip_flexion_r: [-15.0, 20.0]
  bump:
    knee_flexion_r: 50.0
# METIS ordering in MUMPS: on an earlier build of this step the default (auto) spent 23
# of the feasible stage's 25 s in the linear solves, METIS 5 s; on this one both take
# 28 s in all (bench_walking.py, variant mumps_default_order)
ipopt: {max_iter: 400, mumps_pivot_order: 5}
ipopt_feasible: {hessian_approximation: limited-memory}  # bench_walking.py: 18 its, 28 s in all vs 24 its, 56 s exact
# warm start: keep the feasible point where it is (bounds active at the knee limit)
# perturb_always_cd: a small regularisation of the constraint block; without it the
# optimal stage stalls (measured: 400 iterations at 40x the optimum, Hessian regularisation 1e4)
ipopt_optimal: {mu_init: 1.0e-3, bound_push: 1.0e-6, bound_frac: 1.0e-6, perturb_always_cd: "yes", constr_viol_tol: 1.0e-10}
output: {profile_points: 101}
cases:
  - {name: step}
  - {name: speed_1.0, gait: {speed_m_s: 1.0}}
  - {name: speed_1.4, gait: {speed_m_s: 1.4}}
  # a full stride (two steps, cyclic: q, qd, qdd at 2T are those at 0 two step lengths ahead)
  # without the mirror symmetry: the symmetric step, mirrored into its second half, is a
  # solution of it (tests/test_walking.py); 21 control points = the step's knots twice
  - name: stride
    gait: {steps: 2}
    transcription: {control_points: 21}
    initial: {ramp: {pelvis_tx: [-0.3, 0.9]}}
