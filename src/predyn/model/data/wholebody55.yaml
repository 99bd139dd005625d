# Geometry, joint conventions/limits and markers of predyn's 55-DOF whole-body model
# (book sec. 2.13 and 7.4.1, FORMULATION sec. 2). Read by predyn.model.anthropometry together
# with deleva1996.yaml (segment lengths, masses, centres of mass, radii of gyration).
#
# Lengths that de Leva (1996) does not give (widths, foot geometry, marker offsets) are stated
# here as fractions of the REFERENCE stature (de Leva's reference subject, 1.741 m male /
# 1.735 m female) and scaled with everything else. Each entry names its source; entries marked
# "approx." are predyn's own estimates from typical adult anatomy (good to about +-1 cm for a
# 50th-percentile adult) and should be replaced by measured values where a study has them.
#
# Global frame at the home posture: X forward, Y up, Z to the right; the model stands upright,
# legs straight, arms hanging at the sides with the forearms in neutral rotation (thumbs
# forward, palms facing the thighs), head level.

geometry:
  ankle_height: 0.039          # lateral-malleolus height / stature; Drillis, Contini & Bluestein (1964), as reproduced in Winter (2009) Biomechanics and Motor Control of Human Movement, 4th ed., Fig. 4.1 ("0.039H")
  foot_breadth: 0.055          # / stature; Winter (2009) Fig. 4.1 ("0.055H")
  hip_breadth: 0.191           # bitrochanteric breadth / stature; Winter (2009) Fig. 4.1 ("0.191H"); used for the greater-trochanter markers
  foot_heel_to_ajc: 0.23       # ankle joint centre ahead of the heel, fraction of foot length (HEEL-TTIP); approx.
  foot_heel_to_mtp: 0.73       # 1st/2nd metatarsal heads (ball, toe joint axis) ahead of the heel, fraction of foot length; approx. (heel-to-ball length ~ 73 % of foot length)
  foot_heel_to_mtp5: 0.63      # 5th metatarsal head ahead of the heel, fraction of foot length; approx.
  foot_heel_breadth: 0.65      # heel breadth / foot breadth; approx.
  foot_heel_pad: 0.10          # heel contact points (medial/lateral) ahead of the heel, fraction of foot length; approx.
  mtp_height: 0.012            # toe-joint axis above the sole / stature (~21 mm); approx.; the foot's long axis is taken through it, parallel to the sole
  heel_marker_height: 0.017    # / stature; approx.
  toe_marker_height: 0.018     # 2nd metatarsal head, dorsum / stature; approx.
  # Hip joint centre from the mid-ASIS point, Hara et al. (2016) Sci Rep 6:37707 (mm, LL = leg
  # length ASIS-medial malleolus, taken as the vertical distance ASIS - lateral malleolus):
  # x = 11 - 0.063 LL (anterior), y = -9 - 0.078 LL (superior), z = 8 + 0.086 LL (lateral).
  hara2016: {x: [11.0, -0.063], y: [-9.0, -0.078], z: [8.0, 0.086]}
  bell1990_hjc_medial: 0.14    # HJC lies 14 % of the inter-ASIS distance medial to the ASIS; Bell, Pedersen & Brand (1990) J Biomech 23:617-621; gives the ASIS width from the HJC width
  pelvic_depth: 0.089          # ASIS-PSIS horizontal distance / stature (~155 mm); approx.
  pelvic_tilt_deg: 10.0        # PSIS above ASIS by depth * sin(10 deg) (standing anterior tilt); approx.
  psis_half_width: 0.026       # / stature; approx.
  knee_epicondyle: 0.0285      # lateral femoral epicondyle (skin) lateral of the knee joint centre / stature; approx.
  malleolus_lateral: 0.020     # lateral malleolus lateral of the ankle joint centre / stature; approx.
  malleolus_posterior: 0.006   # lateral malleolus behind the ankle joint centre / stature; approx.
  # (the malleolus height is ankle_height; the ankle joint centre is below it by de Leva's
  #  length(KJC-AJC) - length(KJC-LMAL), i.e. de Leva's 1996b joint-centre definition)
  sjc_half_width: 0.0995       # shoulder joint centre lateral of the mid-sagittal plane / stature: biacromial breadth ~0.227 H minus ~0.014 H per side from the acromion tip to the joint centre; approx.
  sc_half_width: 0.015         # sterno-clavicular joint lateral of the mid-sagittal plane / stature; approx.
  sc_forward: 0.040            # sterno-clavicular joint ahead of the spine line / stature; approx.
  acromion_above_sjc: 0.0195   # / stature; de Leva (1996b, J Biomech 29:1231) puts the SJC 10.4 % of the acromion-radiale distance (~0.188 H) below the acromion
  acromion_lateral: 0.0145     # acromion lateral of the SJC / stature; approx.
  elbow_epicondyle: 0.018      # lateral humeral epicondyle lateral of the elbow joint centre / stature; approx.
  wrist_half_breadth: 0.016    # radial/ulnar styloids either side of the wrist joint centre / stature; approx.
  palm_fraction: 0.6           # palm centre (hand point) at 60 % of WJC-MET3 from the wrist; approx.
  c7_behind: 0.032             # C7 spinous process behind the spine line at the C7/T1 level / stature; approx.
  jugular_forward: 0.045       # suprasternale (jugular notch) ahead of the spine line / stature; approx.
  xiphoid_forward: 0.075       # xiphoid process ahead of the spine line / stature; approx.
  upper_neck_fraction: 0.5     # upper-neck (atlanto-occipital) joint at this fraction of CERV-VERT above the C7/T1 level; approx.
  eye_below_vertex: 0.064      # 1 - 0.936; eye height 0.936 H, Winter (2009) Fig. 4.1
  eye_forward: 0.050           # eyes ahead of the head's vertical axis / stature; approx.
  head_front: {forward: 0.050, below_vertex: 0.040, lateral: 0.035}   # temple markers / stature; approx.
  head_back: {backward: 0.055, below_vertex: 0.050, lateral: 0.035}   # back-of-head markers / stature; approx.

# Spine joints: spine1 at the omphalion level (~L3/L4), spine2 midway omphalion-xiphion
# (~T12/L1), spine3 at the xiphion level (~T9/T10), spine4 ("spine end", where the arms and the
# head branch off) midway xiphion-C7 (~T4/T5); the lower neck joint at the C7/T1 level. The
# trunk sub-segments of de Leva are split between the spine links at those levels (see
# anthropometry.py: piecewise-constant mass density along the segment, so each part keeps the
# published mass and centre of mass of the whole; the inertia about the whole segment's centre of
# mass is preserved exactly).

# Degrees of freedom, in the book's order (z1..z55). `axis` is the joint axis in the global
# frame at the home posture, for the right side where the DOF is sided (the left side mirrors:
# (x, y, z) -> (-x, -y, z) for an axial vector reflected in the sagittal plane, so the same q
# means the same anatomical motion on both sides). Axes are chosen so that q > 0 is the
# anatomical positive direction named in `anatomical` (sign +1), except for the global
# rotations (rotations about global Z, X, Y in that order). Limits in degrees (metres for the
# translations) of q; Table 5.1 / 7.3 of the book where it gives them (signs mapped to these
# axes: the book's flexion-negative hip becomes [-41, 102] here, its plantar-positive ankle
# [-54.5, 20]), otherwise AAOS average normal ranges (Greene & Heckman 1994, The Clinical
# Measurement of Joint Motion, AAOS) or the source named.
dofs:
  pelvis_tx: {type: prismatic, axis: [1, 0, 0], limits: [-10, 10], source: "global DOF, wide limits"}
  pelvis_ty: {type: prismatic, axis: [0, 1, 0], limits: [-10, 10], source: "global DOF; neutral = standing pelvis height (computed: feet flat on y = 0 at the neutral posture)"}
  pelvis_tz: {type: prismatic, axis: [0, 0, 1], limits: [-10, 10], source: "global DOF, wide limits"}
  pelvis_tilt: {type: revolute, axis: [0, 0, 1], limits: [-180, 180], anatomical: {name: pelvic_tilt_anterior, sign: -1}, source: "global DOF"}
  pelvis_list: {type: revolute, axis: [1, 0, 0], limits: [-180, 180], anatomical: {name: pelvic_obliquity_right_up, sign: -1}, source: "global DOF"}
  pelvis_rotation: {type: revolute, axis: [0, 1, 0], limits: [-180, 180], anatomical: {name: pelvic_rotation_right_forward, sign: 1}, source: "global DOF"}
  hip_flexion: {type: revolute, axis: [0, 0, 1], limits: [-41, 102], neutral: 3.5, anatomical: {name: hip_flexion}, source: "book Table 5.1/7.3 hip flexion/extension -102..41 (flexion negative there)"}
  hip_adduction: {type: revolute, axis: [1, 0, 0], limits: [-46, 34], anatomical: {name: hip_adduction}, source: "book Table 5.1/7.3 hip abduct/adduct -46..34"}
  hip_rotation: {type: revolute, axis: [0, 1, 0], limits: [-49, 32], anatomical: {name: hip_internal_rotation}, source: "book Table 5.1/7.3 hip external/internal -49..32"}
  knee_flexion: {type: revolute, axis: [0, 0, -1], limits: [7, 138], neutral: 7.0, anatomical: {name: knee_flexion}, source: "book Table 5.1/7.3 knee extension/flexion 7..138; the neutral is the lower limit (straight-leg home q = 0 lies outside)"}
  ankle_dorsiflexion: {type: revolute, axis: [0, 0, 1], limits: [-54.5, 20], neutral: 3.5, anatomical: {name: ankle_dorsiflexion}, source: "book Table 5.1/7.3 ankle dorsi/plantar -20..54.5 (plantarflexion positive there)"}
  ankle_inversion: {type: revolute, axis: [1, 0, 0], limits: [-15, 35], anatomical: {name: ankle_inversion}, source: "AAOS: inversion 35, eversion 15"}
  toe_flexion: {type: revolute, axis: [0, 0, -1], limits: [-70, 45], anatomical: {name: toe_flexion}, source: "AAOS 1st MTP: flexion 45, extension 70"}
  spine1_flexion: {type: revolute, axis: [0, 0, -1], limits: [-9.5, 21], anatomical: {name: spine1_flexion}, source: "book Table 5.1/7.3 spine bend -9.5..21 (per spine joint)"}
  spine1_bending: {type: revolute, axis: [1, 0, 0], limits: [-11, 11], anatomical: {name: spine1_lateral_bending_right}, source: "book Table 5.1/7.3 spine tilt -11..11"}
  spine1_rotation: {type: revolute, axis: [0, -1, 0], limits: [-13.5, 13.5], anatomical: {name: spine1_axial_rotation_right}, source: "book Table 5.1/7.3 spine rotate -13.5..13.5"}
  spine2_flexion: {type: revolute, axis: [0, 0, -1], limits: [-9.5, 21], anatomical: {name: spine2_flexion}, source: "book Table 5.1/7.3"}
  spine2_bending: {type: revolute, axis: [1, 0, 0], limits: [-11, 11], anatomical: {name: spine2_lateral_bending_right}, source: "book Table 5.1/7.3"}
  spine2_rotation: {type: revolute, axis: [0, -1, 0], limits: [-13.5, 13.5], anatomical: {name: spine2_axial_rotation_right}, source: "book Table 5.1/7.3"}
  spine3_flexion: {type: revolute, axis: [0, 0, -1], limits: [-9.5, 21], anatomical: {name: spine3_flexion}, source: "book Table 5.1/7.3"}
  spine3_bending: {type: revolute, axis: [1, 0, 0], limits: [-11, 11], anatomical: {name: spine3_lateral_bending_right}, source: "book Table 5.1/7.3"}
  spine3_rotation: {type: revolute, axis: [0, -1, 0], limits: [-13.5, 13.5], anatomical: {name: spine3_axial_rotation_right}, source: "book Table 5.1/7.3"}
  spine4_flexion: {type: revolute, axis: [0, 0, -1], limits: [-9.5, 21], anatomical: {name: spine4_flexion}, source: "book Table 5.1/7.3"}
  spine4_bending: {type: revolute, axis: [1, 0, 0], limits: [-11, 11], anatomical: {name: spine4_lateral_bending_right}, source: "book Table 5.1/7.3"}
  spine4_rotation: {type: revolute, axis: [0, -1, 0], limits: [-13.5, 13.5], anatomical: {name: spine4_axial_rotation_right}, source: "book Table 5.1/7.3"}
  clavicle_elevation: {type: revolute, axis: [-1, 0, 0], limits: [-10, 45], anatomical: {name: clavicle_elevation}, source: "sterno-clavicular elevation 45, depression 10: Neumann (2010) Kinesiology of the Musculoskeletal System, 2nd ed., ch. 5"}
  clavicle_protraction: {type: revolute, axis: [0, 1, 0], limits: [-30, 20], anatomical: {name: clavicle_protraction}, source: "sterno-clavicular protraction 15-20, retraction 15-30: Neumann (2010) ch. 5"}
  shoulder_flexion: {type: revolute, axis: [0, 0, 1], limits: [-19, 111], anatomical: {name: shoulder_flexion}, source: "book Table 5.1/7.3 shoulder aft/fore -19..111"}
  shoulder_abduction: {type: revolute, axis: [-1, 0, 0], limits: [-23, 123.5], anatomical: {name: shoulder_abduction}, source: "book Table 5.1/7.3 shoulder adduct/abduct -23..123.5"}
  shoulder_rotation: {type: revolute, axis: [0, 1, 0], limits: [-90, 70], anatomical: {name: shoulder_internal_rotation}, source: "AAOS: internal 70, external 90"}
  elbow_flexion: {type: revolute, axis: [0, 0, 1], limits: [0, 150], anatomical: {name: elbow_flexion}, source: "AAOS: flexion 150"}
  forearm_pronation: {type: revolute, axis: [0, 1, 0], limits: [-80, 80], anatomical: {name: forearm_pronation}, source: "AAOS: pronation 80, supination 80 from the neutral (thumb-forward) position"}
  wrist_flexion: {type: revolute, axis: [1, 0, 0], limits: [-70, 80], anatomical: {name: wrist_flexion}, source: "AAOS: flexion 80, extension 70"}
  wrist_deviation: {type: revolute, axis: [0, 0, 1], limits: [-30, 20], anatomical: {name: wrist_radial_deviation}, source: "AAOS: radial 20, ulnar 30"}
  neck_lower_flexion: {type: revolute, axis: [0, 0, -1], limits: [-30, 30], anatomical: {name: neck_lower_flexion}, source: "AAOS cervical flexion 45 / extension 45, split 2:1 lower:upper (approx., after White & Panjabi 1990, Clinical Biomechanics of the Spine)"}
  neck_lower_bending: {type: revolute, axis: [1, 0, 0], limits: [-35, 35], anatomical: {name: neck_lower_lateral_bending_right}, source: "AAOS cervical lateral bending 45, split 35:10 lower:upper (approx.)"}
  neck_lower_rotation: {type: revolute, axis: [0, -1, 0], limits: [-60, 60], anatomical: {name: neck_axial_rotation_right}, source: "AAOS cervical rotation 60 (the whole cervical rotation: see the note below)"}
  neck_upper_flexion: {type: revolute, axis: [0, 0, -1], limits: [-15, 15], anatomical: {name: neck_upper_flexion}, source: "see neck_lower_flexion"}
  neck_upper_bending: {type: revolute, axis: [1, 0, 0], limits: [-10, 10], anatomical: {name: neck_upper_lateral_bending_right}, source: "see neck_lower_bending"}
  # The book gives the upper neck two DOFs without naming them. Axial rotation is kept at the
  # lower neck only: a second axial rotation at the upper neck would be coaxial with it at the
  # home posture across a massless neck link, leaving the mass matrix singular there.

# DOF groups: the model's own names for sets of DOFs that tasks, the mocap stage and the
# tests refer to (declared once here; copied into the model file, read as Skeleton.dof_groups).
#   determinants: the DOFs the walking determinants read (hip/knee/ankle flexion, hip
#   adduction, pelvis orientation); determinants_lifting (no hip adduction) adds the
#   trunk, shoulder and elbow flexions.
dof_groups:
  virtual: [pelvis_tx, pelvis_ty, pelvis_tz, pelvis_tilt, pelvis_list, pelvis_rotation]
  leg_r: [hip_flexion_r, hip_adduction_r, hip_rotation_r, knee_flexion_r, ankle_dorsiflexion_r, ankle_inversion_r, toe_flexion_r]
  leg_l: [hip_flexion_l, hip_adduction_l, hip_rotation_l, knee_flexion_l, ankle_dorsiflexion_l, ankle_inversion_l, toe_flexion_l]
  legs: [hip_flexion_r, hip_adduction_r, hip_rotation_r, knee_flexion_r, ankle_dorsiflexion_r, ankle_inversion_r, toe_flexion_r,
         hip_flexion_l, hip_adduction_l, hip_rotation_l, knee_flexion_l, ankle_dorsiflexion_l, ankle_inversion_l, toe_flexion_l]
  spine: [spine1_flexion, spine1_bending, spine1_rotation, spine2_flexion, spine2_bending, spine2_rotation,
          spine3_flexion, spine3_bending, spine3_rotation, spine4_flexion, spine4_bending, spine4_rotation]
  arm_r: [clavicle_elevation_r, clavicle_protraction_r, shoulder_flexion_r, shoulder_abduction_r, shoulder_rotation_r,
          elbow_flexion_r, forearm_pronation_r, wrist_flexion_r, wrist_deviation_r]
  arm_l: [clavicle_elevation_l, clavicle_protraction_l, shoulder_flexion_l, shoulder_abduction_l, shoulder_rotation_l,
          elbow_flexion_l, forearm_pronation_l, wrist_flexion_l, wrist_deviation_l]
  arms: [clavicle_elevation_r, clavicle_protraction_r, shoulder_flexion_r, shoulder_abduction_r, shoulder_rotation_r,
         elbow_flexion_r, forearm_pronation_r, wrist_flexion_r, wrist_deviation_r,
         clavicle_elevation_l, clavicle_protraction_l, shoulder_flexion_l, shoulder_abduction_l, shoulder_rotation_l,
         elbow_flexion_l, forearm_pronation_l, wrist_flexion_l, wrist_deviation_l]
  neck: [neck_lower_flexion, neck_lower_bending, neck_lower_rotation, neck_upper_flexion, neck_upper_bending]
  determinants: [hip_flexion_r, hip_flexion_l, knee_flexion_r, knee_flexion_l, ankle_dorsiflexion_r, ankle_dorsiflexion_l,
                 pelvis_tilt, pelvis_list, pelvis_rotation, hip_adduction_r, hip_adduction_l]
  determinants_lifting: [hip_flexion_r, hip_flexion_l, knee_flexion_r, knee_flexion_l, ankle_dorsiflexion_r,
                         ankle_dorsiflexion_l, pelvis_tilt, pelvis_list, pelvis_rotation, spine1_flexion, spine2_flexion,
                         spine3_flexion, spine4_flexion, shoulder_flexion_r, shoulder_flexion_l, elbow_flexion_r,
                         elbow_flexion_l]

# The book's Table 7.1 (= Table 2.2): link lengths (cm) and masses (kg) of its 50th-percentile
# male (GEBOD, Cheng et al. 1994). The book does not say which link is which; the labels of
# Fig. 2.26/7.2 survive only partly in the text. predyn's reading (`meaning`) and the model
# quantity compared with it (`length`, `mass`; names resolved in anthropometry.table71_rows).
# `count`: links per body (1 or 2 sides). With L1-L6 and L14-L18 counted twice the book's
# total is 75.8 kg, and its group masses then match de Leva's group fractions closely
# (trunk 43.7 % vs 43.5 %, head 7.6 % vs 6.9 %, arm 4.9 % vs 4.9 %, leg 19.4 % vs 19.9 %),
# which supports this reading. `tested`: the quantities of a row whose meaning is unambiguous; the test compares
# them with the tolerances given under `table71_tolerance`.
table71:
  L1:  {length_cm: 8.51,  mass_kg: 4.48, count: 2, meaning: "pelvis, per side: hip joint lateral offset", length: hip_offset, mass: null}
  L2:  {length_cm: 38.26, mass_kg: 9.54, count: 2, meaning: "thigh (hip-knee)", length: thigh_length, mass: thigh_mass, tested: [length, mass]}
  L3:  {length_cm: 39.46, mass_kg: 3.74, count: 2, meaning: "shank (knee-ankle)", length: shank_length, mass: shank_mass, tested: [length, mass]}
  L4:  {length_cm: 5.0,   mass_kg: 0.5,  count: 2, meaning: "ankle link (ankle joint height?)", length: ankle_height, mass: null}
  L5:  {length_cm: 9.01,  mass_kg: 0.7,  count: 2, meaning: "rear foot (ankle-ball?)", length: rearfoot_length, mass: rearfoot_mass}
  L6:  {length_cm: 7.56,  mass_kg: 0.23, count: 2, meaning: "forefoot (ball-toe tip)", length: forefoot_length, mass: toes_mass}
  L7:  {length_cm: 9.0,   mass_kg: 2.32, count: 1, meaning: "spine link 1", length: spine_link1, mass: spine1_mass}
  L8:  {length_cm: 5.63,  mass_kg: 2.32, count: 1, meaning: "spine link 2", length: spine_link2, mass: spine2_mass}
  L9:  {length_cm: 5.44,  mass_kg: 2.32, count: 1, meaning: "spine link 3", length: spine_link3, mass: spine3_mass}
  L10: {length_cm: 6.0,   mass_kg: 2.32, count: 1, meaning: "spine link 4", length: spine_link4, mass: spine4_mass}
  L11: {length_cm: 17.39, mass_kg: 3.0,  count: 1, meaning: "upper torso: spine end to neck base?", length: spine_end_to_neck, mass: null}
  L12: {length_cm: 16.76, mass_kg: 5.78, count: 1, meaning: "head and neck", length: neck_to_vertex, mass: head_mass, tested: [mass]}
  L13: {length_cm: 20.0,  mass_kg: 4.22, count: 1, meaning: "unknown (near the pelvis/global frame in the figure)", length: null, mass: null}
  L14: {length_cm: 17.1,  mass_kg: 1.03, count: 2, meaning: "clavicle (sterno-clavicular to shoulder)", length: clavicle_length, mass: clavicle_mass}
  L15: {length_cm: 4.41,  mass_kg: 2.8,  count: 2, meaning: "shoulder girdle offset (predyn: lumped into the upper trunk)", length: null, mass: null}
  L16: {length_cm: 25.86, mass_kg: 1.9,  count: 2, meaning: "upper arm (shoulder-elbow)", length: upper_arm_length, mass: upper_arm_mass, tested: [length, mass]}
  L17: {length_cm: 24.74, mass_kg: 1.34, count: 2, meaning: "forearm (elbow-wrist)", length: forearm_length, mass: forearm_mass, tested: [length, mass]}
  L18: {length_cm: 16.51, mass_kg: 0.5,  count: 2, meaning: "hand (wrist to fingertip?)", length: hand_length, mass: hand_mass, tested: [mass]}
# Group masses (sums of the book's links with their counts) against the model's.
table71_groups:
  total: {links: [L1, L2, L3, L4, L5, L6, L7, L8, L9, L10, L11, L12, L13, L14, L15, L16, L17, L18], mass: total_mass}
  trunk: {links: [L1, L7, L8, L9, L10, L11, L13, L14, L15], mass: trunk_mass}
  head: {links: [L12], mass: head_mass}
  arm: {links: [L16, L17, L18], per_side: true, mass: arm_mass}
  leg: {links: [L2, L3, L4, L5, L6], per_side: true, mass: leg_mass}
  foot: {links: [L4, L5, L6], per_side: true, mass: foot_mass, tolerance: mass}   # a single segment: the per-segment tolerance
# Relative tolerances of the comparison (|model/book - 1|), justified in the test module:
# different segment-parameter sets for the same population differ by up to ~30 % per segment
# mass (Dempster/Winter thigh 10.0 % vs de Leva 14.16 % of body mass) and ~10 % per limb
# length (joint-centre definitions); group masses are much closer (~5 %).
table71_tolerance: {length: 0.15, mass: 0.30, group: 0.10}
