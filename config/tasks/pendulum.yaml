task: pendulum
description: >
  Single pendulum driven by tau = 0.1 sin 5t from rest at q = 0 (horizontal); the four cases
  of the book's Table 5.2. Boundary and intermediate states come from our own tight-tolerance
  forward integration of the model (the book prints qd(1.79) = -2.85 rad/s; integration gives +2.85).
source: "Xiang, Arora, Abdel-Malek (2019), sec. 5.9, Table 5.2, eqs. 5.32-5.38"
model: config/models/pendulum.yaml
angle_unit: rad
truth:
  type: forward_integration
  torque: {amplitude: [0.1], omega: [5.0]}
  q0: [0.0]
  qd0: [0.0]
transcription: {control_points: 12, between: 3, gauss: 4}
constraints:
  - {type: joint_limits, lower: [-6.283185307179586], upper: [3.141592653589793]}
# book eq. 5.34: -10 <= tau <= 10 N m
torque_limits: 10.0
output: {profile_points: 201}
cases:
  - name: case1
    description: simple swing, T = 0.43 s, boundary conditions only
    duration: 0.43
    constraints:
      - {type: state, at: start, q: truth, qd: truth}
      - {type: state, at: end, q: truth, qd: truth}
    variants:
      effort: {terms: [{type: effort}]}
      minmax: {terms: [{type: minmax}]}
      mintime:
        terms: [{type: mintime}]
        # free T; the end state is the truth's at 0.43 s; |tau| <= 0.1 N m, the true torque's amplitude
        duration: {free: true, initial: 0.43, bounds: [0.05, 2.0], nominal: 0.43}
        torque_limits: 0.1
      constant: {terms: [{type: constant}]}
  - name: case2
    description: oscillating motion, T = 1.79 s, boundary conditions only
    duration: 1.79
    transcription: {control_points: 20}
    constraints:
      - {type: state, at: start, q: truth, qd: truth}
      - {type: state, at: end, q: truth, qd: truth}
    variants: &oscillating
      effort: {terms: [{type: effort}]}
      minmax: {terms: [{type: minmax}]}
  - name: case3
    description: case 2 plus the state q(0.76) from the truth
    duration: 1.79
    transcription: {control_points: 20}
    constraints:
      - {type: state, at: start, q: truth, qd: truth}
      - {type: state, at: end, q: truth, qd: truth}
      - {type: state, at: 0.76, q: truth}
    variants: *oscillating
  - name: case4
    description: case 3 plus the state q(1.21) from the truth
    duration: 1.79
    transcription: {control_points: 20}
    constraints:
      - {type: state, at: start, q: truth, qd: truth}
      - {type: state, at: end, q: truth, qd: truth}
      - {type: state, at: 0.76, q: truth}
      - {type: state, at: 1.21, q: truth}
    variants: *oscillating
