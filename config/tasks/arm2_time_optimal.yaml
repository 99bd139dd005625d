task: arm2_time
description: >
  Time-optimal rest-to-rest motion of the two-link arm without gravity, |tau| <= 10 N m
  (book 4.7: T = 0.3934 s; literature 0.3945 and 0.394 s). Torque bounds hold only at the
  constraint points, so fine discretisations converge to about 0.392 s.
source: "Xiang, Arora, Abdel-Malek (2019), sec. 4.7, eq. 4.98"
model: config/models/arm2.yaml
angle_unit: rad
gravity: [0.0, 0.0, 0.0]
transcription: {control_points: 32, between: 2, gauss: 4}
torque_limits: 10.0
output: {profile_points: 201}
cases:
  - name: time_optimal
    duration: {free: true, initial: 1.0, bounds: [0.05, 5.0]}
    terms: [{type: mintime}]
    initial: {type: linear}
    constraints:
      - {type: state, at: start, q: [0.0, -2.0], qd: [0.0, 0.0]}
      - {type: state, at: end, q: [1.0, -1.0], qd: [0.0, 0.0]}
convergence:
  case: time_optimal
  control_points: [8, 12, 16, 24, 32, 48]
  between: [1, 4, 8]
  initial_guesses:
    - {type: linear, T: 1.0}
    - {type: linear, T: 0.2}
    - {type: linear, T: 3.0}
    - {type: linear, T: 0.6, bump: [1.0, -1.0]}
    - {type: neutral, T: 1.5}
