# Passive joint moments (ligaments, capsules, passive tissue): the double-exponential
# joint-limit moments of Anderson (1999), with the coefficients and the damping used by
# Falisse et al. (2019) (3dpredictsim, PassiveMoments/PassiveMomentsData.m, MIT licence).
# k and theta are for OpenSim's gait coordinates (theta in rad there; deg here: the
# published rad values x 180/pi). sign maps them to this project's DOFs
# (reference = sign x model): the model's knee, toe and trunk DOFs count flexion positive
# where OpenSim's knee_angle, mtp_angle and lumbar_extension count it negative. The
# adduction, rotation, subtalar and trunk bending/rotation sets are symmetric, so their
# sign does not matter.
source: "Anderson FC (1999) A dynamic optimization solution for a complete cycle of normal gait. PhD thesis, University of Texas at Austin; coefficients as in Falisse et al. (2019)"
citation: "Falisse A, Serrancoli G, Dembia CL, Gillis J, Jonkers I, De Groote F (2019) Rapid predictive simulations with complex musculoskeletal models suggest that diverse healthy and pathological human gaits can emerge from similar control strategies. J R Soc Interface 16:20190402"
licence: "coefficients are published numbers; the 3dpredictsim repository is MIT"
damping_Nms_per_rad: 0.1
dofs:
  - {reference_coordinate: hip_flexion, dofs: ["hip_flexion_*"], k: [-2.44, 5.05, 1.51, -21.88], theta_deg: [-39.998, 103.705], sign: 1}
  - {reference_coordinate: hip_adduction, dofs: ["hip_adduction_*"], k: [-0.03, 14.94, 0.03, -14.94], theta_deg: [-28.648, 28.648], sign: 1}
  - {reference_coordinate: hip_rotation, dofs: ["hip_rotation_*"], k: [-0.03, 14.94, 0.03, -14.94], theta_deg: [-52.712, 52.712], sign: 1}
  - {reference_coordinate: knee_angle, dofs: ["knee_flexion_*"], k: [-6.09, 33.94, 11.03, -11.33], theta_deg: [-137.510, 7.448], sign: -1}
  - {reference_coordinate: ankle_angle, dofs: ["ankle_dorsiflexion_*"], k: [-2.03, 38.11, 0.18, -12.12], theta_deg: [-42.399, 29.794], sign: 1}
  - {reference_coordinate: subtalar_angle, dofs: ["ankle_inversion_*"], k: [-60.21, 16.32, 60.21, -16.32], theta_deg: [-37.242, 37.242], sign: 1}
  - {reference_coordinate: mtp_angle, dofs: ["toe_flexion_*"], k: [-0.9, 14.87, 0.18, -70.08], theta_deg: [0.0, 65.0], sign: -1}
  # the lumbar set (OpenSim's one joint from pelvis to torso) on the model's four spine
  # joints as one chain: of the summed angle, acting on each (frozen ones count as their
  # neutral 0). Per joint, nothing stopped the lift's spine from ending at the four joints'
  # extension limits (-38 deg in all)
  - {reference_coordinate: lumbar_extension, dofs: ["spine?_flexion"], summed: true, k: [-0.35, 30.72, 0.25, -20.36], theta_deg: [-30.0, 9.740], sign: -1}
  - {reference_coordinate: lumbar_bending, dofs: ["spine?_bending"], summed: true, k: [-0.25, 20.36, 0.25, -20.36], theta_deg: [-20.0, 20.0], sign: 1}
  - {reference_coordinate: lumbar_rotation, dofs: ["spine?_rotation"], summed: true, k: [-0.25, 20.36, 0.25, -20.36], theta_deg: [-20.0, 20.0], sign: 1}
