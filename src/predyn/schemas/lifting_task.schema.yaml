$schema: "https://json-schema.org/draft/2020-12/schema"
$id: "predyn/lifting_task"
title: predyn box-lifting task (whole body, feet fixed, a box carried by both hands)
description: >
  Lengths in m, masses in kg, torques in N m, time in s, angles in degrees where a field
  says _deg (initial-guess ramps and bumps too). Each case is one prediction written to
  results/predict/<task>/<case>/; a case's fields are merged over the task-level ones.
  Term entries: see predyn.predict.terms and predyn.predict.lifting_terms (each checked
  against its own type's fields).
type: object
required: [task, kind, model, box, feet, duration_s, transcription, terms, cases, torque_limits_Nm]
additionalProperties: false
$defs:
  optimal_starts:
    description: >-
      the optimal stage from n starts (the feasible point, then copies moved by N(0, sd) rad
      or m, seeds seed + 1, ...), the lowest objective kept: local optima chosen by rounding
      (docs/realism.md); warm-started solves (studies' continuations, identification) use one
    type: object
    additionalProperties: false
    required: [n]
    properties:
      n: {type: integer, minimum: 1}
      sd: {type: number, exclusiveMinimum: 0}
      seed: {type: integer, minimum: 0}
  passive_moments:
    description: "passive joint moments in the dynamics (predyn.dynamics.passive): the effort and torque limits then see the active torques; null: none"
    oneOf:
      - {type: "null"}
      - type: object
        required: [table]
        additionalProperties: false
        properties:
          table: {type: string, description: "a passive-moment table (schema passive_moments), relative to the project root"}
          damping_Nms_per_rad: {type: number, minimum: 0}
  place:
    type: object
    required: [height_m, distance_m]
    additionalProperties: false
    properties:
      height_m: {type: number, description: "box centre above the ground (m)"}
      distance_m: {type: number, description: "box centre in front of the ankles' midpoint (m)"}
      lateral_m: {type: number, description: "box centre to the right of the midline (m; default 0)"}
  box:
    type: object
    additionalProperties: false
    properties:
      mass_kg: {type: number, exclusiveMinimum: 0}
      size_m:
        type: object
        required: [width, height, depth]
        additionalProperties: false
        properties:
          width: {type: number, exclusiveMinimum: 0, description: "across the body, between the handles (m)"}
          height: {type: number, exclusiveMinimum: 0}
          depth: {type: number, exclusiveMinimum: 0, description: "front to back (m)"}
      start: {$ref: "#/$defs/place"}
      end: {$ref: "#/$defs/place"}
      handle_height_m: {type: number, description: "the handles' height above the box's centre (m; default 0: at the centre's height)"}
      rotational_inertia: {type: boolean, description: "the box's I alpha + omega x I omega in the hands' load (default false; see predyn.predict.carried)"}
      source: {type: string}
  feet:
    type: object
    additionalProperties: false
    properties:
      points: {type: array, items: {type: string}, minItems: 2, description: "contact points of both feet (model names ending _r / _l)"}
      distance_m: {type: number, exclusiveMinimum: 0, description: "between the ankles (default: the neutral stance)"}
      angle_deg: {type: number, description: "toe-out of each foot (deg)"}
      source: {type: string}
  body:
    type: object
    required: [stature_m, mass_kg]
    additionalProperties: false
    properties:
      stature_m: {type: number, exclusiveMinimum: 0}
      mass_kg: {type: number, exclusiveMinimum: 0}
      sex: {enum: [male, female]}
      source: {type: string}
  transcription:
    type: object
    additionalProperties: false
    properties:
      control_points: {type: integer, minimum: 4}
      between: {type: integer, minimum: 0}
      gauss: {type: integer, minimum: 1}
      phase_points: {type: integer, minimum: 0, description: "extra constraint points inside the lift"}
      scaling: {enum: [jacobi, none]}
      dynamic_constraints: {enum: [grid, quadrature]}
      cost_hessian: {enum: [exact, gauss_newton], description: "the objective's Hessian in the optimal stage: exact, or 2 J^T J of its residuals (positive semi-definite)"}
      compile: {enum: [auto, tcc, gcc, none], description: "Jacobians and Hessians of the node groups as compiled code, the same numbers as the virtual machine's (auto: every large one with tcc when it is on PATH, else none: 2-3x faster, about 2 s of compiling per large function; gcc: only the inverse dynamics' Jacobian and Hessian, which every dynamics node shares, with gcc -O1 into the persistent cache: 15x faster, about 30 s of compiling once per body; default none)"}
  term:
    type: object
    required: [type]
  initial:
    type: object
    additionalProperties: false
    properties:
      ramp: {type: object, additionalProperties: {type: array, items: {type: number}, minItems: 2, maxItems: 2}}
      bump: {type: object, additionalProperties: {type: number}}
      static_ends: {type: boolean, description: "solve the start and end postures as static problems first (default true)"}
properties:
  task: {type: string, pattern: "^[A-Za-z0-9_\\-]+$"}
  kind: {const: lifting}
  description: {type: string}
  source: {type: string}
  model: {type: string}
  body: {$ref: "#/$defs/body"}
  freeze: {type: array, items: {type: string}, description: "DOF name patterns held at the neutral posture"}
  box: {$ref: "#/$defs/box"}
  feet: {$ref: "#/$defs/feet"}
  duration_s: {type: number, exclusiveMinimum: 0}
  torque_limits_Nm:
    oneOf:
      - {type: number, exclusiveMinimum: 0}
      - {type: object, additionalProperties: {type: number, exclusiveMinimum: 0}}
  transcription: {$ref: "#/$defs/transcription"}
  terms: {type: array, items: {$ref: "#/$defs/term"}, minItems: 1}
  initial: {$ref: "#/$defs/initial"}
  normalise_objectives: {type: boolean, description: "each cost term divided by its value at the feasible solution (default false)"}
  weights_from: {type: string, description: "a weights table of rule identify (results/identify/<task>/<name>/weights.parquet, relative to the project root): its weights set on the cost terms it names (a term's name, else its type)"}
  passive_moments: {$ref: "#/$defs/passive_moments"}
  ipopt: {type: object, description: "IPOPT options of both stages (without the ipopt. prefix)"}
  ipopt_feasible: {type: object}
  ipopt_optimal: {type: object}
  optimal_starts: {$ref: "#/$defs/optimal_starts"}
  output:
    type: object
    additionalProperties: false
    properties:
      profile_points: {type: integer, minimum: 2}
  cases:
    type: array
    minItems: 1
    items:
      type: object
      required: [name]
      additionalProperties: false
      properties:
        name: {type: string, pattern: "^[A-Za-z0-9_.\\-]+$"}
        description: {type: string}
        freeze: {type: array, items: {type: string}, description: "DOF name patterns held at the neutral posture (replaces the task's)"}
        body: {$ref: "#/$defs/body"}
        box: {$ref: "#/$defs/box"}
        feet: {$ref: "#/$defs/feet"}
        duration_s: {type: number, exclusiveMinimum: 0}
        transcription: {$ref: "#/$defs/transcription"}
        terms: {type: array, items: {$ref: "#/$defs/term"}}
        add_terms: {type: array, items: {$ref: "#/$defs/term"}, description: "terms appended to the task's (or the case's own) terms"}
        initial: {$ref: "#/$defs/initial"}
        ipopt: {type: object}
        ipopt_feasible: {type: object}
        ipopt_optimal: {type: object}
        optimal_starts: {$ref: "#/$defs/optimal_starts"}
        normalise_objectives: {type: boolean}
        term_options: {type: object, additionalProperties: {type: object}, description: "term type or name -> fields set over the task's terms"}
        weights: {type: object, additionalProperties: {type: number, minimum: 0}, description: "cost term name -> weight (over the terms' own)"}
        weights_from: {type: string, description: "a weights table of rule identify (results/identify/<task>/<name>/weights.parquet, relative to the project root): its weights set on the cost terms it names (a term's name, else its type)"}
        passive_moments: {$ref: "#/$defs/passive_moments"}
