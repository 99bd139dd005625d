task: arm2
description: >
  Lifting with the two-link arm: gravity 9.8062 m/s^2, a constant downward 10 N at the hand,
  free T, J = integral of [(1 - u) + u sum tau^2] dt with u = 0.01, |tau| <= 10 N m,
  rest-to-rest; start from linear interpolation (book 4.8, eq. 4.100).
source: "Xiang, Arora, Abdel-Malek (2019), sec. 4.8, eqs. 4.99-4.100"
model: config/models/arm2.yaml
angle_unit: rad
transcription: {control_points: 16, between: 4, gauss: 4}
torque_limits: 10.0
loads:
  - {name: hand_load, point: hand, force: [0.0, -10.0, 0.0]}
output: {profile_points: 201}
cases:
  - name: lift
    duration: {free: true, initial: 1.0, bounds: [0.05, 5.0]}
    terms: [{type: time_energy, u: 0.01}]
    initial: {type: linear}
    constraints:
      - {type: state, at: start, q: [1.32, -2.37], qd: [0.0, 0.0]}
      - {type: state, at: end, q: [2.80, -2.37], qd: [0.0, 0.0]}
