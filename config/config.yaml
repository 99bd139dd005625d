# Default study: what `snakemake -j2` computes with no arguments.
# Published data (motion capture, strength and fatigue tables) live outside the project.
data_dir: ../shared/data

predict:
  # task files under config/tasks/; each lists its cases
  tasks:
    - config/tasks/pendulum.yaml
    - config/tasks/arm2_time_optimal.yaml
    - config/tasks/arm2_lift.yaml
  # whole-body tasks with ground contact (both stages in one job per case)
  wholebody_tasks:
    - config/tasks/walking.yaml
    - config/tasks/running.yaml  # a stance and a flight phase (issue 18)
    - config/tasks/stairs.yaml  # stair ascent: the feet on treads at two heights (issue 18)
  # box lifting (feet fixed, a box carried by both hands)
  lifting_tasks:
    - config/tasks/lifting.yaml
  # compiled-solver cache: the optimal stage (and any rerun) loads the solver the feasible
  # stage compiled (needs tcc). Off by default: for the two-link lift the first build grows
  # from 1.2 s to 4.5 s (C generation + tcc) while the optimal stage's drops to 0.01 s, and
  # tcc's code solves at about half the VM's speed; worth it for reruns and larger grids.
  cache: {dir: null, compiler: auto}

strength:
  # Strength surfaces [FORMULATION §11]; schema: workflow/schemas/strength.schema.yaml.
  reference_body: {mass_kg: 78.0, height_m: 1.75, gravity: 9.81}  # 50th %ile male; g of Anderson's c1
  anderson2007:
    table: config/strength/anderson2007_table3.csv  # project copy; provenance in the .yaml beside it
    shared_table: strength/anderson2007_table3_params.csv  # under data_dir; tests compare the copy
    sexes: [male, female]
    age_groups: ["18-25", "55-65", ">65"]
    include_passive: false  # book surfaces are active strength (passive and gravity subtracted)
  # Assumed isokinetic-protocol ranges (Anderson's angle conventions), not from the paper.
  joints:
    hip: {angle_range_deg: [-10, 90], velocity_max_deg_s: 300}
    knee: {angle_range_deg: [0, 100], velocity_max_deg_s: 300}
    ankle: {angle_range_deg: [-30, 20], velocity_max_deg_s: 300}
  protocol:
    angle_step_deg: 10
    velocities_deg_s: [0, 30, 60, 90, 120, 150, 180, 210, 240, 270, 300]  # eccentric: the negatives
  eccentric_factor: 1.2  # eccentric = 1.2 x isometric at each angle, any speed [book 6.4]
  cv: {default: 0.3, joints: {}}  # percentiles: (1 + z CV) mean; Anderson rows use SD(c1)/c1
  fit:
    angle_shapes: [peak, sigmoid]  # peak = TableCurve's logistic peak; sigmoid = FORMULATION §11 (comparison)
    default_form: peak             # the reading used wherever a surface is used (issue 9 sec. 4)
    extended_domain: {angle_margin_deg: 20, velocity_factor: 2}  # positivity checked here too
    enforce_positive_extended: false  # true: kept positive there by a hinge penalty (costs R2: knee ext. 0.99 -> 0.95)
    anderson_model: true  # also fit Anderson's own form to every source, for comparison
    n_starts: 8
    r2_threshold: 0.95
  dynamometer_tables:
    - name: example_synthetic
      path: config/strength/example_dynamometer_synthetic.csv
      angle_unit: deg  # velocity in deg/s
  figures: true

fatigue:
  # Three-compartment model (FORMULATION 12, book 6.7-6.8). Published F, R, L and the
  # Frey-Law & Avin 2010 power models are read from the project copy below (cited there).
  constants: config/fatigue/constants.yaml
  endurance:
    regions: [general, ankle, knee, trunk, elbow, hand_grip, shoulder]
    intensities: {start: 0.10, stop: 1.00, step: 0.05}
    check_range: [0.20, 0.90]  # judged against the power model here, 1% steps
    check_step: 0.01
    tolerance: 0.15
    fits:
      # the issue's criterion: relative (log) ET error, 20-90 %
      - {name: log_20_90, error: log, range: [0.20, 0.90], step: 0.01}
      # the best achievable worst-case error over 20-90 % (is 15 % reachable at all?)
      - {name: minimax_20_90, error: minimax_rel, range: [0.20, 0.90], step: 0.01}
      # ET error in seconds, 10-90 % by 10 %: reproduces the published F, R (Frey-Law 2012)
      - {name: abs_10_90, error: absolute, range: [0.10, 0.90], step: 0.10}
    # the primary fit (issue 9 sec. 4): ET error in seconds, as Frey-Law et al. 2012 fitted
    # (it recovers their F, R within 7 %); the log fit drives R to 0 (a muscle that never recovers)
    primary_fit: abs_10_90
    # 3CC-r (rest-recovery multiplier r; Looft et al. 2018): r per region from this table
    # (under data_dir; pooled sexes), fitted the same way as the primary fit
    rest_recovery:
      table: fatigue/rakshit2021_3CCr_params_UNVERIFIED.csv
      sex: pooled
      groups: {ankle: "Ankle (joint group)", knee: "Knee (joint group)", elbow: "Elbow (joint group)",
               hand_grip: "Hand-Grip (listed as Wrist-Flexor)"}   # shoulder omitted: the source copies the knee
  tasks:
    # published F, R where available (elbow, shoulder, ankle, general), else this fit
    parameters: {source: published, fit: abs_10_90}
    solver: {rtol: 1.0e-10, atol: 1.0e-12, method: DOP853}
    intermittent:
      - {name: elbow_50pct_10on_10off, joint_region: elbow, level: 0.5, on_s: 10, off_s: 10, cycles: 30, recovery_s: 600, dt_s: 0.1}
      - {name: shoulder_30pct_30on_30off, joint_region: shoulder, level: 0.3, on_s: 30, off_s: 30, cycles: 20, recovery_s: 600, dt_s: 0.1}
      - {name: elbow_50pct_sustained, joint_region: elbow, level: 0.5, on_s: 300, off_s: 0, cycles: 1, recovery_s: 600, dt_s: 0.1}
    # predicted motions (predict stage profiles.parquet), repeated; may be empty ([]).
    # Included in the default targets only if a predict rule produces the profiles.
    dynamic:
      - name: arm2_lift
        profiles: results/predict/arm2/lift/profiles.parquet
        repeats: 20
        rest_s: 2.0
        recovery_s: 120
        rest_dt_s: 0.05  # sample step during rest/recovery
        dofs:
          q1:
            joint_region: shoulder
            strength:
              source: auto
              fits: results/strength/fits.parquet
              select:
                positive: {model: logistic, form: peak, joint: shoulder, direction: flexion, sex: male, age_group: 18-25}
                negative: {model: logistic, form: peak, joint: shoulder, direction: extension, sex: male, age_group: 18-25}
              constant_Nm: {positive: 68.6, negative: 68.6}
              citation: >-
                flexion 68.6 N m = the mean static (isometric) shoulder flexion torque of 26 young men
                at 45 deg of flexion, seated upright (KIN-COM dynamometer), as printed in the abstract of
                'Dynamic shoulder flexion strength for use in occupational risk analysis and clinical
                assessment' (stored abstract page:
                https://discovery.researcher.life/article/dynamic-shoulder-flexion-strength-for-use-in-occupational-risk-analysis-and-clinical-assessment/b47a5faff0d03305b1b2502dd9eae97c;
                same abstract: 89.9 N m static at 0 deg, 46.9 / 75.3 N m concentric / eccentric at 45 deg
                and 50 deg/s; authors and journal not resolved from that page). Extension: no source
                found; taken equal to flexion (ASSUMED)
          q2:
            joint_region: elbow
            strength:
              source: auto
              fits: results/strength/fits.parquet
              select:
                positive: {model: logistic, form: peak, joint: elbow, direction: flexion, sex: male, age_group: 18-25}
                negative: {model: logistic, form: peak, joint: elbow, direction: extension, sex: male, age_group: 18-25}
              constant_Nm: {positive: 63.0, negative: 52.8}
              citation: >-
                male isometric elbow flexion / extension peak torque at 65 deg, Frey-Law et al. 2012
                J Appl Biomech 28(6):726-737 Tables 4-5 as transcribed in
                shared/data/strength/freylaw2012_elbow_peak_torque_65deg_UNVERIFIED.csv (UNVERIFIED)

studies:
  # Batch studies (workflow/rules/studies.smk, schema workflow/schemas/studies.schema.yaml):
  # one case per combination under results/studies/<name>/<param>=<value>/...
  cache: {dir: .cache/predyn, compiler: auto}  # compiled solver shared by same-shape cases
  run:
    - name: arm2_lift_demo
      description: two-link lift, hand load 0-20 N x torque limit 8-12 N m (demonstration, CI)
      task: config/tasks/arm2_lift.yaml
      case: lift
      grid:
        load_N: [0, 10, 20]
        torque_limit_Nm: [8, 12]

mocap:
  # Motion-capture trials (issue 4; schema workflow/schemas/mocap.schema.yaml for defaults/trials)
  # data_dir (../shared/data by default); marker sets to the project.
  #
  # Lab axis conventions (predyn X forward, Y up, Z right):
  #   OpenSim TRC/MOT (subject01, Rajagopal walk): X forward, Y up, Z right -> [x, y, z]
  #     (the Rajagopal STATIC trial faces lab +Z: [z, y, -x])
  #   c3d.org Sample01: walking along +y, z up, x = right -> [y, z, x]
  #   Millard 2017 stoop lifts (Vicon): x forward, y left, z up -> [x, z, -y]
  defaults:
    filter: {cutoff_hz: 8.0, max_gap_s: 0.1}
    events: {method: auto, kinematic_method: zeni, force_threshold_n: 20.0, smooth_hz: 6.0}
    grf: {threshold_n: 20.0}
    # joint moments of trials with plates: 6 Hz on angles and forces alike (Kristianslund,
    # Krosshaug & van den Bogert 2012 J Biomech 45:666: different cutoffs make impact artefacts)
    inverse_dynamics: {cutoff_hz: 6.0, force_cutoff_hz: same}
  trials:
    - name: subject01_walk1
      description: "OpenSim Gait2354 example: treadmill walk (pelvis_tx ~ constant), 60 Hz, 151 frames"
      task: walking
      markers: mocap_walking/opensim_subject01/subject01_walk1.trc
      marker_set: config/mocap/markersets/opensim_subject01.yaml
      axes: [x, y, z]
      subject: {mass_kg: 72.6, height_m: 1.8034, source: "subject01_Setup_Scale.xml (MANIFEST sec. 1)"}
      static: {markers: mocap_walking/opensim_subject01/subject01_static.trc, axes: [x, y, z]}
      forces:
        file: mocap_walking/opensim_subject01/subject01_walk1_grf.mot
        plates: {ground_force_v: r, 1_ground_force_v: l}   # subject01_walk1_grf.xml: calcn_r, calcn_l
        external_loads: mocap_walking/opensim_subject01/subject01_walk1_grf.xml
      reference_ik:
        file: mocap_walking/opensim_subject01/subject01_walk1_ik_gait2354_OutputReference.mot
        format: opensim_mot
        model: gait2354 (OpenSim IK, t = 0.4-1.6 s)

    - name: rajagopal2016_walk
      description: "Rajagopal et al. 2016 example walk (subject11_noload_free_trial03), overground, 100 Hz, 238 frames"
      task: walking
      markers: mocap_walking/rajagopal2016_walk/motion_capture_walk.trc
      marker_set: config/mocap/markersets/rajagopal2016.yaml
      axes: [x, y, z]
      subject: {mass_kg: 85.0668, height_m: 1.829, source: "Scale/scale_setup_walk_scaleOnly.xml (MANIFEST sec. 2)"}
      static: {markers: mocap_walking/rajagopal2016_walk/static_walk_1.trc, axes: [z, y, -x]}
      forces:
        file: mocap_walking/rajagopal2016_walk/grf_walk.mot
        plates: {ground_force_r_v: r, ground_force_l_v: l}   # grf_walk.xml: calcn_r, calcn_l
        external_loads: mocap_walking/rajagopal2016_walk/grf_walk.xml

    - name: c3d_sample01_walk
      description: "c3d.org Sample01 (Eb015pr.c3d): slow gait (Parkinson's evaluation), 50 Hz, 450 frames, 2 type-2 plates at 200 Hz"
      task: walking
      markers: mocap_walking/c3d_org_sample01/Eb015pr.c3d
      marker_set: config/mocap/markersets/c3d_org_sample01.yaml
      axes: [y, z, x]
      subject: {mass_kg: 82.7, height_m: 1.63, sex: female,
                source: "Eb015pr.c3d SUBJECT:WEIGHT (kg) and SUBJECT:HEIGHT (declared mm, value in m)"}
      forces:
        file: mocap_walking/c3d_org_sample01/Eb015pr.c3d    # the plates of the C3D itself
        plates: {plate1: r, plate2: r}   # both struck by the right foot (header events RIC/RHS/RTO; marker check agrees)

    - name: stoop1
      description: "Millard et al. 2017 stoop lift of a 15 kg box, trial t169 frames 620-800, 50 Hz"
      task: lifting
      markers: mocap_lifting/millard2017_stoop/stoop1_t169_f620f800.c3d
      marker_set: config/mocap/markersets/plugin_gait.yaml
      axes: [x, z, -y]
      subject: {mass_kg: 81.68, height_m: 1.73, sex: male, source: "vuaHuman3d.lua metadata (MANIFEST sec. 4)"}
      static: {markers: mocap_lifting/millard2017_stoop/neu_t169_f250f350.c3d, axes: [x, z, -y]}
      forces:
        file: mocap_lifting/millard2017_stoop/stoop1_t169_f620f800_F1Cop1F2Cop2.csv
        time_offset_s: -12.4   # the CSV clock is the original trial's: frame 620 / 50 Hz
        plates: {plate1: none, plate2: both}   # plate 1: under the box (tared with it); plate 2: both feet
      lift: {markers: [RFIN, LFIN], start_frac: 0.05, end_frac: 0.95}
      reference_ik:
        file: mocap_lifting/millard2017_stoop/qIK_stoop1.csv
        format: qik_csv
        columns: mocap_lifting/millard2017_stoop/qIK_3D_column_names.csv
        model: vuaHuman3d (RBDL, 51 DOF; x front, y left, z up)

    - name: stoop2
      description: "Millard et al. 2017 stoop lift of a 15 kg box, trial t169 frames 1395-1590, 50 Hz"
      task: lifting
      markers: mocap_lifting/millard2017_stoop/stoop2_t169_f1395f1590.c3d
      marker_set: config/mocap/markersets/plugin_gait.yaml
      axes: [x, z, -y]
      subject: {mass_kg: 81.68, height_m: 1.73, sex: male, source: "vuaHuman3d.lua metadata (MANIFEST sec. 4)"}
      static: {markers: mocap_lifting/millard2017_stoop/neu_t169_f250f350.c3d, axes: [x, z, -y]}
      forces:
        file: mocap_lifting/millard2017_stoop/stoop2_t169_f1395f1590_F1Cop1F2Cop2.csv
        time_offset_s: -27.9   # frame 1395 / 50 Hz
        plates: {plate1: none, plate2: both}
      lift: {markers: [RFIN, LFIN], start_frac: 0.05, end_frac: 0.95}
      reference_ik:
        file: mocap_lifting/millard2017_stoop/qIK_stoop2.csv
        format: qik_csv
        columns: mocap_lifting/millard2017_stoop/qIK_3D_column_names.csv
        model: vuaHuman3d (RBDL, 51 DOF; x front, y left, z up)
  ik:
    # Optimization-based IK (predyn.mocap.ik; schema in predyn.mocap.workflow.IK_SCHEMA):
    # defaults < markersets.<marker set> < trials.<trial>; freeze_extra adds DOFs to freeze.
    defaults:
      method: ipopt            # ipopt (one nlpsol, exact Hessian) or trf (Gauss-Newton, box bounds)
      smoothness: 1.0e-4       # m^2/rad^2 toward the previous frame (0 = off)
      tol: 1.0e-10
      max_iter: 200
      progress_every: 50       # frames between progress messages (log)
      max_rate_hz: null        # subsample: IK at most this rate (every k-th frame); null = every frame
      filter: true             # Butterworth of mocap.defaults.filter before IK
      # unobserved by every protocol here: wrists (no hand markers but PiG's FIN), upper neck
      freeze: [wrist_flexion_r, wrist_deviation_r, wrist_flexion_l, wrist_deviation_l, neck_upper_flexion,
               neck_upper_bending]
      # the four spine joints move as one (their sum is the thorax-pelvis angle)
      couple:
        - [spine1_flexion, spine2_flexion, spine3_flexion, spine4_flexion]
        - [spine1_bending, spine2_bending, spine3_bending, spine4_bending]
        - [spine1_rotation, spine2_rotation, spine3_rotation, spine4_rotation]
      # IK limits wider than the model's (deg): data show slightly hyperextended knees, T-pose
      # statics need more shoulder/forearm rotation than the prediction limits allow
      limits_deg:
        hip_flexion_r: [-41, 140]    # stoop lifts flex the hip beyond the model's 102 deg
        hip_flexion_l: [-41, 140]
        knee_flexion_r: [-10, 140]
        knee_flexion_l: [-10, 140]
        ankle_dorsiflexion_r: [-60, 40]
        ankle_dorsiflexion_l: [-60, 40]
        shoulder_flexion_r: [-60, 180]
        shoulder_flexion_l: [-60, 180]
        shoulder_rotation_r: [-120, 100]
        shoulder_rotation_l: [-120, 100]
        forearm_pronation_r: [-120, 120]
        forearm_pronation_l: [-120, 120]
    markersets:
      synthetic:
        freeze_extra: [toe_flexion_r, toe_flexion_l, clavicle_elevation_r, clavicle_protraction_r,
                       clavicle_elevation_l, clavicle_protraction_l]
      opensim_subject01:
        freeze_extra: [toe_flexion_r, toe_flexion_l]   # Gait2354 locks the MTP too
      plugin_gait:
        freeze_extra: [toe_flexion_r, toe_flexion_l]
      c3d_org_sample01:   # lower-body protocol: everything above the pelvis is unobserved
        freeze_extra: [toe_flexion_r, toe_flexion_l, spine1_flexion, spine2_flexion, spine3_flexion, spine4_flexion,
                       spine1_bending, spine2_bending, spine3_bending, spine4_bending, spine1_rotation,
                       spine2_rotation, spine3_rotation, spine4_rotation, clavicle_elevation_r,
                       clavicle_protraction_r, clavicle_elevation_l, clavicle_protraction_l, shoulder_flexion_r,
                       shoulder_abduction_r, shoulder_rotation_r, elbow_flexion_r, forearm_pronation_r,
                       shoulder_flexion_l, shoulder_abduction_l, shoulder_rotation_l, elbow_flexion_l,
                       forearm_pronation_l, neck_lower_flexion, neck_lower_bending, neck_lower_rotation]
    trials: {}

  scaling:
    # Subject scaling from the static trial (predyn.mocap.scaling; SCALING_SCHEMA): segment
    # factor = mean lab/model distance of the marker pairs (a list = mean point), iterated with
    # the static IK; the static posture from the anatomical markers (+ pose_extra; the other
    # markers at guess_weight) with a prior toward neutral and feet flat on the floor; then
    # every marker's offset is calibrated at that posture (calibrate_all).
    defaults:
      max_iter: 6
      tol: 0.002
      static_prior: 1.0e-3     # m^2/rad^2 toward the neutral posture
      feet_flat: 10.0          # weight of the sole contact points at one floor height
      floor_y: auto
      guess_weight: 0.0
      calibrate_all: true
      dynamic_calibration: {frames: 40, iterations: 15, tol_m: 2.0e-4}   # trials without a static
    markersets:
      synthetic:
        segments:
          pelvis: [[asis_r, asis_l]]
          thigh: [[trochanter_r, knee_lat_r], [trochanter_l, knee_lat_l]]
          shank: [[knee_lat_r, malleolus_lat_r], [knee_lat_l, malleolus_lat_l]]
          foot: [[heel_marker_r, toe_marker_r], [heel_marker_l, toe_marker_l]]
          trunk: [[[asis_r, asis_l, psis_r, psis_l], [acromion_r, acromion_l]], [[asis_r, asis_l, psis_r, psis_l], c7]]
          head: [[[head_front_r, head_front_l], [head_back_r, head_back_l]]]
          upper_arm: [[acromion_r, elbow_lat_r], [acromion_l, elbow_lat_l]]
          forearm: [[elbow_lat_r, [wrist_radial_r, wrist_ulnar_r]], [elbow_lat_l, [wrist_radial_l, wrist_ulnar_l]]]
      opensim_subject01:
        pose_extra: [V.Sacral]   # the third pelvis marker (two ASIS leave the tilt open)
        segments:
          pelvis: [[R.ASIS, L.ASIS]]
          thigh: [[R.ASIS, R.Knee.Lat], [L.ASIS, L.Knee.Lat]]
          shank: [[R.Knee.Lat, R.Ankle.Lat], [L.Knee.Lat, L.Ankle.Lat]]
          trunk: [[[R.ASIS, L.ASIS], [R.Acromium, L.Acromium]]]
          upper_arm: [[R.Acromium, R.Elbow], [L.Acromium, L.Elbow]]
          forearm: [[R.Elbow, [R.Wrist.Lat, R.Wrist.Med]], [L.Elbow, [L.Wrist.Lat, L.Wrist.Med]]]
      rajagopal2016:
        guess_weight: 0.2        # single wrist / forearm markers: the guesses pose the forearms
        pose_weights:            # the lab's virtual joint centres and medial markers (IK weight 0) pose the static
          R_HJC: 20
          L_HJC: 20
          R.KneeJoint: 20
          L.KneeJoint: 20
          R.MKnee: 10
          L.MKnee: 10
          R.MAnkle: 10
          L.MAnkle: 10
          R.MElbow: 5
          L.MElbow: 5
        segments:
          pelvis: [[R.ASIS, L.ASIS]]
          thigh: [[R_HJC, R.KneeJoint], [L_HJC, L.KneeJoint]]
          shank: [[R.Knee, R.Ankle], [L.Knee, L.Ankle]]
          trunk: [[[R.ASIS, L.ASIS], [R.Shoulder, L.Shoulder]]]
          upper_arm: [[R.Shoulder, R.Elbow], [L.Shoulder, L.Elbow]]
      plugin_gait:
        segments:
          pelvis: [[RASI, LASI]]
          thigh: [[RASI, RKNE], [LASI, LKNE]]
          shank: [[RKNE, RANK], [LKNE, LANK]]
          trunk: [[[RASI, LASI], [RSHO, LSHO]]]
          head: [[[LFHD, RFHD], [LBHD, RBHD]]]
          upper_arm: [[RSHO, RELB], [LSHO, LELB]]
          forearm: [[RELB, [RWRA, RWRB]], [LELB, [LWRA, LWRB]]]

  synthetic:
    # predyn's own trial with a known answer (predyn.mocap.synthetic.DEFAULTS for the rest):
    # written by rule synthetic_trial under dir, processed as trial `trial` like the others.
    enabled: true
    trial: synthetic_walk
    dir: results/mocap/synthetic
    format: c3d                # the IK reads the C3D (the TRC beside it holds the same markers)
    rate_hz: 100.0
    noise_sd_m: 0.0015
    seed: 20240611
    axes: [x, z, -y]           # lab Z up: predyn X = lab x, Y = lab z, Z = -lab y
    # a 0.3 s dropout (IK copes; its frames are invalid in joints.parquet) after the last full cycle
    gap: {marker: toe_marker_l, start_s: 1.85, duration_s: 0.3}
    recovery_tolerance_deg: 1.0

validate:
  # Comparisons (schema workflow/schemas/validate.schema.yaml)
  key_frames_pct: [0, 20, 40, 60, 80, 100]
  band_z: 1.96
  normative:
    schwartz2008: {dir: normative/schwartz2008, table: joint_rotations}
  comparisons:
    - name: subject01_vs_opensim_ik
      description: "predyn IK vs OpenSim's reference IK of the same trial (Gait2354), t = 0.4-1.6 s"
      subject: {trial: subject01_walk1}
      reference: {reference_ik: subject01_walk1}
      domain: time
      determinants: [hip_flexion_r, hip_flexion_l, knee_flexion_r, knee_flexion_l, ankle_dorsiflexion_r, ankle_dorsiflexion_l]
      reference_columns:   # OpenSim coordinates (read in rad): knee_angle is negative in flexion
        hip_flexion_r: {column: hip_flexion_r, sign: 1}
        hip_flexion_l: {column: hip_flexion_l, sign: 1}
        knee_flexion_r: {column: knee_angle_r, sign: -1}
        knee_flexion_l: {column: knee_angle_l, sign: -1}
        ankle_dorsiflexion_r: {column: ankle_angle_r, sign: 1}
        ankle_dorsiflexion_l: {column: ankle_angle_l, sign: 1}
      metrics: [correlation, rms, rms_offset_removed, offset]
      thresholds: {correlation: 0.95, rms_offset_removed: 5.0}
    - name: stoop1_vs_authors_ik
      description: >-
        predyn IK vs Millard et al.'s RBDL IK; reference angles = each segment's rotation about the
        lateral axis (y left; from its x-y-z Euler angles: predyn.mocap.workflow.qik_sagittal), trunk =
        MiddleTrunk then UpperTrunk (thorax relative to pelvis, as predyn's trunk_flexion)
      subject: {trial: stoop1}
      reference: {reference_ik: stoop1}
      domain: time
      determinants: [hip_flexion_r, knee_flexion_r, ankle_dorsiflexion_r, trunk_flexion, shoulder_flexion_r, elbow_flexion_r]
      reference_columns:   # *_sagittal_rad: derived columns (predyn.mocap.workflow.qik_sagittal)
        hip_flexion_r: {column: Thigh_R_sagittal_rad, sign: -1}
        knee_flexion_r: {column: Shank_R_sagittal_rad, sign: 1}
        ankle_dorsiflexion_r: {column: Foot_R_sagittal_rad, sign: -1}
        trunk_flexion: {column: Trunk_sagittal_rad, sign: 1}
        shoulder_flexion_r: {column: UpperArm_R_sagittal_rad, sign: -1}
        elbow_flexion_r: {column: LowerArm_R_sagittal_rad, sign: -1}
      metrics: [correlation, rms, rms_offset_removed, offset]
    - name: stoop2_vs_authors_ik
      subject: {trial: stoop2}
      reference: {reference_ik: stoop2}
      domain: time
      determinants: [hip_flexion_r, knee_flexion_r, ankle_dorsiflexion_r, trunk_flexion, shoulder_flexion_r, elbow_flexion_r]
      reference_columns:   # *_sagittal_rad: derived columns (predyn.mocap.workflow.qik_sagittal)
        hip_flexion_r: {column: Thigh_R_sagittal_rad, sign: -1}
        knee_flexion_r: {column: Shank_R_sagittal_rad, sign: 1}
        ankle_dorsiflexion_r: {column: Foot_R_sagittal_rad, sign: -1}
        trunk_flexion: {column: Trunk_sagittal_rad, sign: 1}
        shoulder_flexion_r: {column: UpperArm_R_sagittal_rad, sign: -1}
        elbow_flexion_r: {column: LowerArm_R_sagittal_rad, sign: -1}
      metrics: [correlation, rms, rms_offset_removed, offset]
    - name: walking_vs_schwartz2008
      description: "walking determinants of the processed trials vs the Schwartz 2008 band (closest speed group)"
      subject: {trial: subject01_walk1}
      reference: {normative: schwartz2008, speed_group: auto}
      domain: cycle
      determinants: [hip_flexion_r, hip_flexion_l, knee_flexion_r, knee_flexion_l, ankle_dorsiflexion_r, ankle_dorsiflexion_l,
                     pelvic_tilt, pelvic_rotation]
      metrics: [band_share, r2_keyframes, r2_pearson_keyframes, rms_vs_mean, correlation_vs_mean]
    - name: rajagopal_vs_schwartz2008
      subject: {trial: rajagopal2016_walk}
      reference: {normative: schwartz2008, speed_group: auto}
      domain: cycle
      determinants: [hip_flexion_r, hip_flexion_l, knee_flexion_r, knee_flexion_l, ankle_dorsiflexion_r, ankle_dorsiflexion_l,
                     pelvic_tilt, pelvic_rotation]
      metrics: [band_share, r2_keyframes, r2_pearson_keyframes, rms_vs_mean, correlation_vs_mean]
    - name: c3d_sample01_vs_schwartz2008
      subject: {trial: c3d_sample01_walk}
      reference: {normative: schwartz2008, speed_group: auto}
      domain: cycle
      determinants: [hip_flexion_r, knee_flexion_r, ankle_dorsiflexion_r, pelvic_tilt, pelvic_rotation]
      metrics: [band_share, r2_keyframes, r2_pearson_keyframes, rms_vs_mean, correlation_vs_mean]

identify:
  # Cost-weight identification (rule identify, predyn.identify; schema
  # src/predyn/schemas/identify.schema.yaml): bilevel inverse optimal control, Nelder-Mead
  # over the log-ratios of the weights. The default run identifies the two-link lift's
  # (book 4.8) time and effort weights from an oracle: the lift predicted with the book's
  # u = 0.01 (J = 0.99 T + 0.01 int tau^2 dt) treated as measured, recovered from equal
  # weights; tested on the same lift with a 20 N hand load (never fitted). About 10 s.
  # Whole-body identifications are opt in: config/identify_walking.yaml, identify_lifting.yaml.
  - name: arm2_oracle
    description: "two-link lift (arm2_lift.yaml, case lift): min time + effort, the book's u = 0.01 as the oracle"
    task: config/tasks/arm2_lift.yaml
    case: lift
    terms: [mintime, effort]
    default: {mintime: 0.5, effort: 0.5}
    start: {mintime: 0.5, effort: 0.5}
    train:
      - {name: oracle_10N, oracle: {weights: {mintime: 0.99, effort: 0.01}}}
    test:
      - {name: oracle_20N, oracle: {weights: {mintime: 0.99, effort: 0.01}, params: {"load:hand_load": [0.0, -20.0, 0.0]}}}

posture:
  # Posture prediction (issue 10; workflow/rules/posture.smk, schema workflow/schemas/posture.schema.yaml):
  # every case of each task file -> results/posture/<task>/<case>/
  tasks:
    - config/tasks/posture_arm3.yaml
    - config/tasks/posture_upper21.yaml
    - config/tasks/posture_upper15.yaml
