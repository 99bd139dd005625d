$schema: "https://json-schema.org/draft/2020-12/schema"
$id: "predyn/task"
title: predyn task (a model, a transcription, and cases of objectives and constraints)
description: >
  Angles and angular velocities in `angle_unit` (rad or deg); times in s; forces in N;
  torques in N m. Each case is one prediction written to results/predict/<task>/<case>/.
  A case with `variants` expands into one case per variant named `<name>_<variant>`; a
  variant may replace `terms`, `duration` and `torque_limits` and append `constraints`.
type: object
required: [task, model, cases]
additionalProperties: false
properties:
  task: {type: string, pattern: "^[A-Za-z0-9_\\-]+$"}
  description: {type: string}
  source: {type: string}
  model: {type: string, description: "skeleton file, relative to the project root"}
  angle_unit: {enum: [rad, deg], default: rad}
  gravity: {$ref: "#/$defs/vec3"}
  transcription: {$ref: "#/$defs/transcription"}
  truth: {$ref: "#/$defs/truth"}
  loads:
    type: array
    items: {$ref: "#/$defs/load"}
  constraints:
    description: "constraints shared by every case"
    type: array
    items: {$ref: "#/$defs/constraint"}
  torque_limits: {$ref: "#/$defs/torque_limits"}
  output: {$ref: "#/$defs/output"}
  convergence: {$ref: "#/$defs/convergence"}
  cases:
    type: array
    minItems: 1
    items: {$ref: "#/$defs/case"}
$defs:
  vec3:
    type: array
    items: {type: number}
    minItems: 3
    maxItems: 3
  numbers:
    type: array
    items: {type: number}
  per_dof:
    description: "one number per DOF (in model order), a single number for every DOF, or a mapping {DOF name: number}"
    anyOf:
      - {type: number}
      - {type: array, items: {type: number}}
      - {type: object, additionalProperties: {type: number}}
  transcription:
    type: object
    additionalProperties: false
    properties:
      control_points: {type: integer, minimum: 4}
      between: {type: integer, minimum: 0, description: "constraint points inside each knot interval"}
      gauss: {type: integer, minimum: 1, description: "quadrature nodes per knot interval"}
      torque_variables:
        type: boolean
        description: "torques as B-spline variables tied by tau - ID = 0 at the Greville abscissae (book 5.2)"
  duration:
    description: "a positive number of seconds (fixed T), or {free: true, initial: s, bounds: [lower, upper] s, nominal: s} (free T)"
    oneOf:
      - {type: number, exclusiveMinimum: 0, description: "fixed T, s"}
      - type: object
        required: [free]
        additionalProperties: false
        properties:
          free: {const: true}
          initial: {type: number, exclusiveMinimum: 0}
          bounds:
            type: array
            items: {type: number, exclusiveMinimum: 0}
            minItems: 2
            maxItems: 2
          nominal: {type: number, exclusiveMinimum: 0, description: "time (s) the truth's end state is taken at"}
  truth:
    type: object
    description: "a reference motion by forward integration of the model under a known torque"
    required: [type, torque]
    additionalProperties: false
    properties:
      type: {const: forward_integration}
      torque:
        description: "tau_i(t) = amplitude_i sin(omega_i t + phase_i), N m"
        type: object
        required: [amplitude, omega]
        additionalProperties: false
        properties:
          amplitude: {$ref: "#/$defs/per_dof"}
          omega: {$ref: "#/$defs/per_dof"}
          phase: {$ref: "#/$defs/per_dof"}
      q0: {$ref: "#/$defs/per_dof"}
      qd0: {$ref: "#/$defs/per_dof"}
      rtol: {type: number, exclusiveMinimum: 0}
      atol: {type: number, exclusiveMinimum: 0}
  value:
    description: "one number per listed DOF (all DOFs without `dofs`), a single number for each, a mapping {DOF name: number}, or 'truth'"
    anyOf:
      - {$ref: "#/$defs/per_dof"}
      - {const: truth}
  constraint:
    type: object
    required: [type]
    properties:
      type: {enum: [state, joint_limits, point]}
    allOf:
      - if: {properties: {type: {const: state}}}
        then:
          required: [at]
          additionalProperties: false
          properties:
            type: {}
            at:
              description: "start, end, or a time in s >= 0 (fixed duration only)"
              oneOf:
                - {enum: [start, end]}
                - {type: number, minimum: 0}
            q: {$ref: "#/$defs/value"}
            qd: {$ref: "#/$defs/value"}
            dofs: {type: array, items: {type: string}}
      - if: {properties: {type: {const: joint_limits}}}
        then:
          additionalProperties: false
          properties:
            type: {}
            lower: {$ref: "#/$defs/per_dof"}
            upper: {$ref: "#/$defs/per_dof"}
      - if: {properties: {type: {const: point}}}
        then:
          required: [point, at, target]
          additionalProperties: false
          properties:
            type: {}
            point: {type: string}
            at: {description: "start, end, or a time in s >= 0", oneOf: [{enum: [start, end]}, {type: number, minimum: 0}]}
            target: {$ref: "#/$defs/vec3"}
            axes: {type: array, items: {enum: [0, 1, 2]}}
            tolerance: {type: number, minimum: 0}
            velocity: {type: boolean}
  torque_limits:
    description: "|tau_i| <= value (N m) at the constraint points: a positive number for every DOF, one per DOF, or a mapping {DOF name: number}"
    anyOf:
      - {type: number, exclusiveMinimum: 0}
      - {type: array, items: {type: number, exclusiveMinimum: 0}}
      - {type: object, additionalProperties: {type: number, exclusiveMinimum: 0}}
  term:
    type: object
    required: [type]
    additionalProperties: false
    properties:
      type: {enum: [constant, effort, mintime, minmax, time_energy]}
      weight: {type: number, minimum: 0}
      u: {type: number, minimum: 0, maximum: 1, description: "time_energy mixing constant"}
      normalise: {type: boolean, description: "effort divided by the torque limits"}
  load:
    type: object
    required: [name, point, force]
    additionalProperties: false
    properties:
      name: {type: string, pattern: "^[A-Za-z0-9_]+$"}
      point: {type: string, description: "a named point of the model"}
      force: {$ref: "#/$defs/vec3", description: "constant global force, N"}
  initial:
    type: object
    additionalProperties: false
    properties:
      type: {enum: [linear, neutral, truth]}
      T: {type: number, exclusiveMinimum: 0}
      bump: {$ref: "#/$defs/per_dof", description: "added sin(pi u) amplitude per DOF"}
  output:
    type: object
    additionalProperties: false
    properties:
      profile_points: {type: integer, minimum: 2}
  convergence:
    type: object
    description: "a discretisation study of one case (control points x constraint points)"
    required: [case, control_points, between]
    additionalProperties: false
    properties:
      case: {type: string}
      control_points: {type: array, items: {type: integer, minimum: 4}}
      between: {type: array, items: {type: integer, minimum: 0}}
      initial_guesses:
        type: array
        items: {$ref: "#/$defs/initial"}
  variant:
    type: object
    additionalProperties: false
    properties:
      terms: {type: array, minItems: 1, items: {$ref: "#/$defs/term"}}
      duration: {$ref: "#/$defs/duration"}
      torque_limits: {$ref: "#/$defs/torque_limits"}
      constraints: {type: array, items: {$ref: "#/$defs/constraint"}}
      initial: {$ref: "#/$defs/initial"}
  case:
    type: object
    required: [name, duration]
    additionalProperties: false
    properties:
      name: {type: string, pattern: "^[A-Za-z0-9_\\-]+$"}
      description: {type: string}
      duration: {$ref: "#/$defs/duration"}
      terms: {type: array, minItems: 1, items: {$ref: "#/$defs/term"}}
      constraints: {type: array, items: {$ref: "#/$defs/constraint"}}
      torque_limits: {$ref: "#/$defs/torque_limits"}
      transcription: {$ref: "#/$defs/transcription"}
      initial: {$ref: "#/$defs/initial"}
      variants:
        type: object
        additionalProperties: {$ref: "#/$defs/variant"}
