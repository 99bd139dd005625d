# Passive joint moments with the hip, knee and ankle coupled: Riener & Edrich (1999) for
# hip flexion, knee flexion and ankle dorsiflexion (their biarticular passive tissue: e.g.
# the gastrocnemius resists dorsiflexion more with the knee straight), Anderson (1999) /
# Falisse et al. (2019) joint-limit moments for the other DOFs (as config/passive/anderson1999.yaml).
# Riener & Edrich's coefficients as implemented in gurchiek/nms-dyn
# (rienerEdrich1999Passive{Hip,Knee,Ankle}Moment.m, used by Miller et al. 2012's sprinting
# study), in its signs (dorsiflexion +, knee flexion +, hip flexion +, moments + toward
# them); the knee's hyperextension term exp(2.220 - 1.50 k) as there (not checked against
# the paper's table). Angles in deg inside the exponentials:
#   hip:   [a0, a_k, a_h, b0, b_k, b_h, c]  exp(a0 + a_k k + a_h h) - exp(b0 + b_k k + b_h h) + c
#   knee:  [a0, a_a, a_k, a_h, b0, b_a, b_k, b_h, c, d0, d_k]  ... + c + exp(d0 + d_k k)
#   ankle: [a0, a_a, a_k, b0, b_a, b_k, c]  exp(a0 + a_a a + a_k k) - exp(b0 + b_a a + b_k k) + c
source: "Riener R, Edrich T (1999) Identification of passive elastic joint moments in the lower extremities. J Biomech 32:539-544; Anderson FC (1999) PhD thesis, coefficients as in Falisse et al. (2019)"
citation: "Riener & Edrich (1999) J Biomech 32:539; Falisse et al. (2019) J R Soc Interface 16:20190402"
licence: "coefficients are published numbers"
damping_Nms_per_rad: 0.1
riener_edrich:
  hip: [1.4655, -0.0034, -0.0750, 1.3403, -0.0226, 0.0305, 8.072]
  knee: [1.800, 0.0460, -0.0352, 0.0217, -3.971, 0.0004, 0.0495, -0.0128, -4.820, 2.220, -1.50]
  ankle: [-7.9763, -0.1949, 0.0008, 2.1016, 0.0843, -0.0176, 1.792]
riener_edrich_legs:
  - {hip: hip_flexion_r, knee: knee_flexion_r, ankle: ankle_dorsiflexion_r}
  - {hip: hip_flexion_l, knee: knee_flexion_l, ankle: ankle_dorsiflexion_l}
dofs:
  - {reference_coordinate: hip_adduction, dofs: ["hip_adduction_*"], k: [-0.03, 14.94, 0.03, -14.94], theta_deg: [-28.648, 28.648], sign: 1}
  - {reference_coordinate: hip_rotation, dofs: ["hip_rotation_*"], k: [-0.03, 14.94, 0.03, -14.94], theta_deg: [-52.712, 52.712], sign: 1}
  - {reference_coordinate: subtalar_angle, dofs: ["ankle_inversion_*"], k: [-60.21, 16.32, 60.21, -16.32], theta_deg: [-37.242, 37.242], sign: 1}
  - {reference_coordinate: mtp_angle, dofs: ["toe_flexion_*"], k: [-0.9, 14.87, 0.18, -70.08], theta_deg: [0.0, 65.0], sign: -1}
  # the lumbar set (OpenSim's one joint from pelvis to torso) on the model's four spine
  # joints as one chain: of the summed angle, acting on each (frozen ones count as their
  # neutral 0). Per joint, nothing stopped the lift's spine from ending at the four joints'
  # extension limits (-38 deg in all)
  - {reference_coordinate: lumbar_extension, dofs: ["spine?_flexion"], summed: true, k: [-0.35, 30.72, 0.25, -20.36], theta_deg: [-30.0, 9.740], sign: -1}
  - {reference_coordinate: lumbar_bending, dofs: ["spine?_bending"], summed: true, k: [-0.25, 20.36, 0.25, -20.36], theta_deg: [-20.0, 20.0], sign: 1}
  - {reference_coordinate: lumbar_rotation, dofs: ["spine?_rotation"], summed: true, k: [-0.25, 20.36, 0.25, -20.36], theta_deg: [-20.0, 20.0], sign: 1}
