task: stairs
kind: wholebody
description: >
  One symmetric step of stair ascent (left foot strike on the upper tread to right foot
  strike one tread higher) with the 55-DOF model: the walking formulation with the ground
  under each foot at its tread's height, the feet's centres of pressure inside their own
  foot polygons (the balance condition for contacts at two heights; the ZMP of one plane
  does not exist there), the swing foot above the stair profile, mirror symmetry between
  0 and T one riser up (pelvis_ty advances by the riser). Feasibility first, then dynamic
  effort (eq. 7.26, normalised).
source: "Xiang, Arora, Abdel-Malek (2019), ch. 7 (the walking formulation) on stairs; FORMULATION.md sec. 9"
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
  # riser 0.18 m, tread 0.28 m: within the International Building Code's limits for
  # stairs (2018 IBC 1011.5.2: risers 4-7 in = 102-178 mm, treads >= 11 in = 279 mm; 7 in
  # rounded to 0.18 m). One step climbs one tread: L = 0.28 m.
  rise_m: 0.18
  step_length_m: 0.28
  # stride time about 1.2 s in stair ascent (Riener, Rabuffetti & Frigo 2002, Gait Posture
  # 15:32-44: 1.1-1.3 s over their inclinations), so T = 0.6 s and V = L / T
  speed_m_s: 0.4667
  source: "2018 International Building Code sec. 1011.5.2; Riener R, Rabuffetti M, Frigo C (2002) Stair ascent and descent at different inclinations. Gait Posture 15:32-44; McFadyen BJ, Winter DA (1988) An integrated biomechanical analysis of normal stair ascent and descent. J Biomech 21:733-744"
  # stance about 64 % of the cycle in stair ascent (McFadyen & Winter 1988): each double
  # support 14 % of the cycle, 28 % of a step. The left foot lands flat on the upper tread
  # (height: one riser) while the right pushes off from its ball and toe on the lower one;
  # the left heel rises late in single support, so that u = 1 mirrors u = 0 one riser up
  phases:
    - {name: double_support, duration: 0.28, contacts: [foot_l, ball_r, toe_r], heights_m: {l: rise, r: 0.0}}
    - {name: foot_flat, duration: 0.44, contacts: [foot_l, toe_l], heights_m: {l: rise}}
    - {name: fore_foot, duration: 0.28, contacts: [ball_l, toe_l], heights_m: {l: rise}}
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
# compile: gcc, the inverse dynamics' derivatives shared with running (the same body)
transcription: {control_points: 8, between: 0, gauss: 4, phase_points: 3, dynamic_constraints: quadrature, compile: gcc}
terms:
  - {type: joint_torques, mode: cost, normalise: true}
  - {type: joint_torques, mode: path}
  - {type: contact, mode: path, hold_tolerance_m: 0.002}
  # the swing foot above the stairs: risers 2 cm behind the start's left heel points and
  # one tread apart, rounded over 5 mm
  - type: stair_clearance
    mode: path
    min_height_m: 0.0
    risers_x_m: [-0.02, 0.26, 0.54]
    edge_width_m: 0.005
    points: [heel_med_r, heel_lat_r, ball_med_r, ball_lat_r, toe_r, heel_med_l, heel_lat_l, ball_med_l, ball_lat_l, toe_l]
  # balance with the feet at two heights: each foot's centre of pressure 1 cm inside its
  # own polygon (predyn.predict.gait_terms.FootCop)
  - {type: foot_cop, mode: path, min_margin_m: 0.01}
  - {type: friction, mode: path, mu: 0.6, min_vertical_bw: 0.0}
  - {type: free_moment, mode: path, max_ratio_m: 0.01}
  - {type: arm_leg_coupling, mode: path}
  - type: self_avoidance
    mode: path
    pairs: [{a: wrist_r, b: hip_r, radius_a_m: 0.04, radius_b_m: 0.08}, {a: wrist_l, b: hip_l, radius_a_m: 0.04, radius_b_m: 0.08}]
  - {type: symmetry, mode: endpoint, at: [start, end], accelerations: true}
  - {type: point_position, mode: endpoint, at: start, targets: step_start, axes: [x, z]}
initial:
  # degrees; m for the pelvis translations: the pelvis moves one tread forward and one
  # riser up; the left leg (on the upper tread) extends, the right one swings up with its
  # knee folded
  ramp:
    pelvis_tx: [-0.2, 0.08]
    pelvis_ty: [0.0, 0.18]
    hip_flexion_l: [55.0, 5.0]
    hip_flexion_r: [5.0, 55.0]
    knee_flexion_l: [60.0, 5.0]
    knee_flexion_r: [5.0, 60.0]
  bump:
    knee_flexion_r: 40.0
    hip_flexion_r: 15.0
ipopt: {max_iter: 400, mumps_pivot_order: 5}
ipopt_feasible: {hessian_approximation: limited-memory}
ipopt_optimal: {mu_init: 1.0e-3, bound_push: 1.0e-6, bound_frac: 1.0e-6, perturb_always_cd: "yes", constr_viol_tol: 1.0e-10}
output: {profile_points: 101}
cases:
  - {name: ascent}
  # a lower riser (0.15 m, within the same code limits)
  # (from the ascent's guess, the pelvis ramped up 0.18 m: with a 0.15 m ramp the
  # feasibility stage ran out of its 400 iterations; measured)
  - name: riser_0.15
    gait: {rise_m: 0.15}
