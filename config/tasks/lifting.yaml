task: lifting
kind: lifting
description: >
  Lifting a box from a low to a high placement with the 55-DOF model (book ch. 8): both
  feet flat and held in place, the box a rigid body carried by the hands, static start
  and end, hands on the handles at both ends with the palm normal along the box's width
  and the knuckle line along the handle, constant hand distance, the vision cone, box-body
  collision avoidance, joint and torque limits, the ZMP inside the support polygon, the
  ground reactions from the two-step algorithm. Feasibility first from a guess (J =
  constant), then w1 N(effort) + w2 N(stability) (book eq. 8.19), N = each objective
  divided by its value at the feasible solution.
source: "Xiang, Arora, Abdel-Malek (2019), ch. 8 (8.3-8.7, Table 8.1); FORMULATION.md sec. 10"
model: config/models/wholebody.yaml
# a lift in the sagittal plane: the toes are held flat with the feet, and the lateral and
# axial DOFs are held at the neutral posture (the book's lift is symmetric, Figs. 8.10-8.13;
# with all 53 free, the optimal stage ran out of 800 iterations, 1017 s: measured; again
# on 2026-12-21 with the feet held flat (docs/realism.md), 7 + 800 iterations in 452 s, the
# objective still creeping down 1e-5 per iteration under Hessian regularisation at most
# steps, the pelvis turned 18 deg and shifted 14 mm, the hips rotated opposite ways
# (+-19 deg), the arms asymmetric (shoulder rotations 51 deg apart). Before that fix the
# sagittal optimum scored 0.806 against the 53-DOF iterate's 0.895 on the 53-DOF
# normalisers: a solve that wanders, not a better asymmetric lift);
# hip rotation stays free so that the feet can turn out (with hip adduction and ankle
# inversion free too, 33 DOFs, the optimal stage again ran out of 500 iterations). 29 active DOFs.
freeze: ["toe_*", pelvis_tz, pelvis_list, pelvis_rotation, "spine*_bending", "spine*_rotation", "neck*_bending", "neck*_rotation",
         "shoulder_rotation_*", "forearm_*", "wrist_deviation_*", "ankle_inversion_*", "hip_adduction_*"]
box:
  # book Table 8.1: 9.0 kg, 0.525 x 0.365 x 0.370 m (w x h x d); d1 0.490, h1 0.365,
  # d2 0.460, h2 1.370 m, T 1.2 s. The book does not say which point of the box h and d
  # locate; here: the box centre (handles on the side faces at the centre's height), h
  # above the ground and d in front of the ankles' midpoint.
  mass_kg: 9.0
  size_m: {width: 0.525, height: 0.365, depth: 0.370}
  start: {height_m: 0.365, distance_m: 0.49}
  end: {height_m: 1.37, distance_m: 0.46}
  # the box's rotational inertia in the hands' load (I alpha + omega x I omega, about 6 N m
  # at most here): with the dependent hand-distance rows gone the optimal stage converges
  # with it (box_9kg: 70 iterations)
  rotational_inertia: true
  source: "Xiang et al. (2019) Table 8.1"
duration_s: 1.2
feet:
  # the sole's corners on the ground (the toes are frozen flat); the neutral stance
  # (ankles 0.176 m apart, feet parallel): the book's d and theta are not given in Table 8.1
  points: [heel_med_r, heel_lat_r, ball_med_r, ball_lat_r, heel_med_l, heel_lat_l, ball_med_l, ball_lat_l]
  angle_deg: 0.0
torque_limits_Nm:
  # hip, knee, ankle: Anderson et al. (2007) peak isometric strength c1 m g h of the
  # 18-25 y male mean (config/strength/anderson2007_table3.csv), larger of the two
  # directions, for 78 kg, 1.75 m: hip 0.161, knee 0.163, ankle 0.095 x 1339 N m.
  "hip_flexion_*": 216.0
  "knee_flexion_*": 218.0
  "ankle_dorsiflexion_*": 127.0
  # no cited table for the others: assumed bounds of the order of published peak
  # strengths (trunk extension above 200 N m in adult men), so that they normalise the
  # effort and bound it, not fit data
  "hip_*": 150.0
  "ankle_inversion_*": 60.0
  "spine*_flexion": 250.0
  "spine*": 150.0
  "neck*": 30.0
  "clavicle_*": 60.0
  "shoulder_*": 80.0
  "elbow_*": 60.0
  "forearm_*": 20.0
  "wrist_*": 20.0
  default: 30.0
# every path term at every constraint point: the knots, 3 points between them and 3 inside
# the lift (with the dynamics terms at the quadrature points only, the ZMP left the polygon
# by 2-3.6 cm between them, and with no points between the knots a knee entered the box by
# 4.5 mm: measured on the 201-point grid)
# compile: the node groups' Jacobians and Hessians compiled with tcc where it is installed:
# 4 s of build for 0.04 s less per iteration (benchmarks/bench_lifting.py: 0.12 against 0.16
# s); box_9kg's 58 iterations do not repay it (14.4 against 12.5 s), the 500-600 of the
# stability and Millard cases do
transcription: {control_points: 6, between: 3, gauss: 2, phase_points: 3, dynamic_constraints: grid, cost_hessian: gauss_newton,
                compile: auto}
normalise_objectives: true
terms:
  # objectives: dynamic effort (eq. 7.26, normalised by the torque limits) and stability
  # (book eq. 8.19: the integral of the squared distances of the ZMP to the edges of the
  # support polygon, least at its centre); weights w1, w2 are NLP parameters
  # cost_weight:effort, cost_weight:stability
  - {type: joint_torques, mode: cost, normalise: true, name: effort, weight: 0.1}
  - {type: zmp_support, mode: cost, name: stability, weight: 0.9}
  # torque limits at the spline's knots and the lift's ends (`grid: knots`, as walking):
  # half of the 1270 rows were these at every constraint point (bench_lifting.py, variant
  # torque_limits_everywhere, one process: box_9kg 11.9 -> 8.5 s, stability 33 -> 16.5 s
  # before the feet fix; 18.9 -> 18.2 s and 22.4 -> 19.2 s after it). The summary's
  # max_torque_limit_ratio checks them between the knots: 0.96 (box_9kg), 0.99 (stability)
  # on the 201-point grid
  - {type: joint_torques, mode: path, grid: knots}
  # the feet: on their targets at the spline's knots, within 1 mm between them (equality
  # rows at every constraint point are nearly dependent: measured, a rank-deficient active
  # set and an optimal stage that crawls)
  - {type: point_position, mode: path, targets: feet, grid: knots}
  - {type: point_position, mode: path, targets: feet, grid: between_knots, tolerance_m: 0.001}
  - {type: zmp_support, mode: path, min_margin_m: 0.01}
  - {type: friction, mode: path, mu: 0.6, min_vertical_bw: 0.0}
  - {type: rest, mode: endpoint, at: start}
  - {type: rest, mode: endpoint, at: end}
  # the lift ends standing (the task: stand up holding the box): the pelvis (midhip to
  # spine1) and the thorax (spine4 to neck_lower), both vertical in the neutral standing
  # posture, within a generic 10 deg of vertical at the end. Without it the stoop case
  # ended with the pelvis tipped forward 17 deg under a spine extended 34 deg (trunk
  # flexion -34 deg against +0.4 / +3.3 measured); the chord midhip to neck_lower within
  # 10 deg changed nothing (an arc's chord is vertical): benchmarks/ablate_lifting.py,
  # docs/realism.md "Upright end and iterations"
  - {type: segment_inclination, mode: endpoint, at: end, max_deg: 10.0, segments: [[midhip, spine1], [spine4, neck_lower]]}
  - {type: hand_grip, mode: endpoint, at: start, box_at: start}
  - {type: hand_grip, mode: endpoint, at: end, box_at: end}
  # held at the inner knots: at the ends the grip fixes both hands on the handles, and the
  # same distance held there too made the active constraints dependent (measured: 325
  # optimal iterations crawling under Hessian regularisation, against 48 without the term)
  # max_roll_deg: the box carried level, as the grips at both ends hold it (the box turns
  # with the hand line: without it box_9kg's box rolled by up to 33 deg and yawed 15 deg
  # mid-lift, one hand 28 cm above the other, for a centred box; a generic 5 deg)
  - {type: hand_distance, mode: path, grid: interior_knots, tolerance_m: 0.0, max_roll_deg: 5.0}
  - {type: hand_distance, mode: path, grid: between_knots, tolerance_m: 0.002, max_roll_deg: 5.0}
  - {type: vision, mode: path, max_angle_deg: 50.0}  # the book gives no cone; 50 deg half-angle assumed
  - type: box_clearance
    mode: path
    # 3 mm at the constraint points: between them the clearance dipped by up to 2.7 mm
    # (stability case, 101-point grid: measured)
    min_clearance_m: 0.003
    spheres:  # radii (m) of the segments' cross-sections, assumed
      - {name: ankle_r, points: [ankle_r], radius_m: 0.05}
      - {name: ankle_l, points: [ankle_l], radius_m: 0.05}
      - {name: shank_r, points: [knee_r, ankle_r], radius_m: 0.055}
      - {name: shank_l, points: [knee_l, ankle_l], radius_m: 0.055}
      - {name: knee_r, points: [knee_r], radius_m: 0.06}
      - {name: knee_l, points: [knee_l], radius_m: 0.06}
      - {name: thigh_r, points: [hip_r, knee_r], radius_m: 0.075}
      - {name: thigh_l, points: [hip_l, knee_l], radius_m: 0.075}
      - {name: hip_r, points: [hip_r], radius_m: 0.09}
      - {name: hip_l, points: [hip_l], radius_m: 0.09}
      - {name: chest, points: [sternum], radius_m: 0.03}
      - {name: neck, points: [neck_lower], radius_m: 0.06}
initial:
  # degrees (m for translations): from a crouch over the box to standing with the box
  # held in front of the chest
  ramp:
    pelvis_ty: [-0.12, 0.0]
    pelvis_tx: [-0.08, 0.0]
    pelvis_tilt: [-30.0, 0.0]
    "hip_flexion_*": [70.0, 0.0]
    "knee_flexion_*": [60.0, 0.0]
    "ankle_dorsiflexion_*": [20.0, 0.0]
    "spine*_flexion": [8.0, 0.0]
    "shoulder_flexion_*": [40.0, 60.0]
    "shoulder_abduction_*": [10.0, 10.0]
    "elbow_flexion_*": [10.0, 100.0]
ipopt: {max_iter: 800}
ipopt_feasible: {}
# the optimal stage: the effort of the lift stops falling (relative change < 1e-6 over 5
# iterations, constraints met to 1e-8) long before IPOPT's dual-infeasibility test passes
# (measured: the same objective to 4 digits at 170 and at 414 iterations), so that is its
# acceptable exit
ipopt_optimal: {mu_init: 1.0e-3, bound_push: 1.0e-6, bound_frac: 1.0e-6, perturb_always_cd: "yes", constr_viol_tol: 1.0e-10,
                acceptable_iter: 5, acceptable_obj_change_tol: 1.0e-6, acceptable_constr_viol_tol: 1.0e-8,
                acceptable_compl_inf_tol: 1.0e-6, acceptable_tol: 1.0e-2, acceptable_dual_inf_tol: 1.0e+10}
output: {profile_points: 101}
cases:
  - {name: box_9kg, description: "book Table 8.1, w1 = 0.1, w2 = 0.9"}
  - {name: effort, description: "dynamic effort only (w1 = 1)", weights: {effort: 1.0, stability: 0.0}}
  # w1 = 0 leaves the motion undetermined wherever the ZMP can stay put (a flat objective:
  # measured, 500 iterations without convergence); w1 = 0.01 picks the least effort among them
  - {name: stability, description: "stability only (w1 = 0.01: a tie-break)", weights: {effort: 0.01, stability: 0.99}}
  # the book's lift in 3-D (issue 19): 53 active DOFs, only the toes held (flat with the
  # feet, as in every case). Effort and stability alone leave the lateral and axial DOFs
  # almost free: the optimal stage then ran out of 400 iterations (7 + 400, 77 s compiled),
  # the objective creeping 1e-5 per iteration while the pelvis turned 14 deg and the hips
  # rotated +-14 deg for a centred box. The book's discomfort (sec. 3.7, deviation from
  # the neutral posture over the range; no joint-limit penalties) on those DOFs picks the
  # most neutral of the nearly equal lifts: at weight 0.01, 7 + 225 iterations (68 s); at
  # 0.1, 7 + 56 (16 s), the same objective to 1e-4 (0.9141 / 0.9142). With the box carried
  # level (hand_distance max_roll_deg): 8 + 91 iterations, bench_lifting.py 38.9 s with an
  # empty compile cache, 18.5 s warm
  - name: box_9kg_3d
    description: "book Table 8.1 (w1 = 0.1, w2 = 0.9) in 3-D: the lateral and axial DOFs free (53 active), their discomfort as a tie-break"
    freeze: ["toe_*"]
    add_terms:
      - type: discomfort
        mode: cost
        name: lateral_discomfort
        weight: 0.1
        limit_penalty: false
        dofs: ["spine*_bending", "spine*_rotation", "neck*_bending", "neck*_rotation", "shoulder_rotation_*", "forearm_*",
               "wrist_deviation_*", "ankle_inversion_*", "hip_adduction_*", "hip_rotation_*"]
  # the Millard et al. (2017) stoop lifts (trial t169, stoop1 and stoop2; the validation
  # stage compares with them): the subject, the 15 kg box and its measured start and end
  # (python -m predyn.validate.lifting geometry ../shared/data: the mean of the two trials)
  - name: millard2017_stoop
    description: "Millard, Sreenivasa, Mombaur (2017) Front. Robot. AI 4:41, doi:10.3389/frobt.2017.00041: stoop lift of a 15 kg box"
    body: {stature_m: 1.73, mass_kg: 81.68, sex: male, source: "vuaHuman3d.lua metadata (shared data MANIFEST sec. 4)"}
    box:
      # the box's rotational inertia off here: with it on, the optimal stage ran out of 800
      # iterations (measured); the neglected moment is max_box_moment_Nm of the summary
      rotational_inertia: false
      mass_kg: 15.0
      # depth x height from the authors' box model (0.25 x 0.35 m drawing); width: the
      # RFIN-LFIN distance while carried (0.31-0.32 m) less the hands' thickness
      size_m: {width: 0.30, height: 0.35, depth: 0.25}
      # the box CSV gives the box's COM; its geometric centre is 0.05 m above it
      # (authors' model): h = 0.128 + 0.05 and 0.666 + 0.05 m, d from the ankle markers' midpoint
      # the box's centre (the CSV's pose) at rest before lift-off and at the end, and the
      # handles 0.141 m above it: the finger markers RFIN/LFIN there at lift-off and at the
      # end (`python -m predyn.validate.lifting geometry`: h1_m, h2_m, hands_above_box_m,
      # mean of the two trials). With the handles at the centre's height the grip was 14 cm
      # lower than the subject's hands: standing upright could not reach it at the end.
      start: {height_m: 0.128, distance_m: 0.371}
      end: {height_m: 0.666, distance_m: 0.239}
      # The model's hand point (the palm, 0.051 m below the wrist) holds the handle; the
      # finger markers sit on the knuckles, 0.03 m further from the wrist (metacarpal III
      # head at 0.45 of the hand's length, Buchholz, Armstrong & Goldstein 1992, J Biomech
      # 25:149; the model's hand 0.183 m): the handles 0.141 + 0.03 m above the centre.
      # With 0.141 the grip was 3 cm beyond the reach of the model's arms standing: an
      # upright end then crawled to 800 optimal iterations; with 0.171, 65 (measured)
      handle_height_m: 0.171
      source: "Millard et al. (2017) stoop1/stoop2 box trajectories (*_15kgBox_2D.csv) and finger markers, mean of the two trials"
    # the box ends below the hips, 0.24 m in front of the ankles: looking at it takes more
    # than the 50 deg cone (the static end posture is infeasible with it), so 80 deg here
    term_options:
      vision: {max_angle_deg: 80.0}
      # the box starts on the floor, below the knees and thighs: they may pass over it
      box_clearance:
        spheres:
          - {name: ankle_r, points: [ankle_r], radius_m: 0.05}
          - {name: ankle_l, points: [ankle_l], radius_m: 0.05}
          - {name: shank_r, points: [knee_r, ankle_r], radius_m: 0.055}
          - {name: shank_l, points: [knee_l, ankle_l], radius_m: 0.055}
          - {name: knee_r, points: [knee_r], radius_m: 0.06, faces: [rear, top]}
          - {name: knee_l, points: [knee_l], radius_m: 0.06, faces: [rear, top]}
          - {name: thigh_r, points: [hip_r, knee_r], radius_m: 0.075, faces: [rear, top]}
          - {name: thigh_l, points: [hip_l, knee_l], radius_m: 0.075, faces: [rear, top]}
          - {name: chest, points: [sternum], radius_m: 0.03, faces: [rear, top]}
          - {name: neck, points: [neck_lower], radius_m: 0.06, faces: [rear, top]}
    # the wider stance needs hip adduction and ankle inversion (33 active DOFs; the
    # sagittal 29 make the start infeasible: measured)
    freeze: ["toe_*", pelvis_tz, pelvis_list, pelvis_rotation, "spine*_bending", "spine*_rotation", "neck*_bending", "neck*_rotation",
             "shoulder_rotation_*", "forearm_*", "wrist_deviation_*"]
    # from the box's lift-off to its arrival within 2 mm of its highest point (mean 1.119 s)
    duration_s: 1.12
    feet:
      # ankle markers 0.297 m apart (lateral malleoli, ~3.5 cm outside the joint centres);
      # toe-out 8.05 deg (heel-toe marker lines), mean of both feet and trials
      distance_m: 0.23
      angle_deg: 8.0
      source: "Millard et al. (2017) stoop1/stoop2 C3D markers RANK, LANK, RHEE, LHEE, RTOE, LTOE"
