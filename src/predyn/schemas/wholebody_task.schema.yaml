$schema: "https://json-schema.org/draft/2020-12/schema"
$id: "predyn/wholebody_task"
title: predyn whole-body task with ground contact (walking)
description: >
  Lengths in m, speeds in m/s, torques in N m, angles in degrees where a field says _deg
  (initial-guess ramps and bumps too). Each case is one prediction written to
  results/predict/<task>/<case>/; a case's fields are merged over the task-level ones.
  Term entries: see predyn.predict.terms (type, mode: cost | path | endpoint, weight, phases, at).
type: object
required: [task, kind, model, contact_groups, gait, transcription, terms, cases]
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
  gait:
    type: object
    additionalProperties: false
    properties:
      speed_m_s: {type: number, exclusiveMinimum: 0}
      step_length_m: {type: number, exclusiveMinimum: 0}
      step_width_m: {type: number, exclusiveMinimum: 0, description: "lateral distance between the two heels' centres (m); default: the model's neutral stance"}
      steps: {enum: [1, 2], description: "1: a symmetric step (mirror symmetry); 2: a stride (cyclic, no mirror symmetry)"}
      source: {type: string}
      phases:
        type: array
        minItems: 1
        description: "the step's phases in order from u = 0 (predyn.tasks.phases): durations (fractions of the step) sum to 1"
        items:
          type: object
          required: [name, duration]
          additionalProperties: false
          properties:
            name: {type: string}
            duration:
              description: "fraction of the step, or free within bounds (fractions of the step; initial places the phase in the normalised time, the initials sum to 1)"
              oneOf:
                - {type: number, exclusiveMinimum: 0, maximum: 1}
                - type: object
                  additionalProperties: false
                  required: [initial, min, max]
                  properties:
                    initial: {type: number, exclusiveMinimum: 0, maximum: 1}
                    min: {type: number, exclusiveMinimum: 0, maximum: 1}
                    max: {type: number, exclusiveMinimum: 0, maximum: 1}
            contacts: {type: array, items: {type: string}, description: "contact groups on the ground; empty: a flight"}
            balance: {enum: [zmp, flight], description: "zmp (default with contacts): the ZMP terms hold; flight (no contacts): no ground reaction"}
            reaction: {enum: [split, free], description: "a double support's ground reactions: split (default), the book's split of one wrench by distance; free, each foot's own wrench (NLP variables), continuous through the switches"}
            touch_down: {enum: [l, r], description: "with reaction free: the foot that strikes at the phase's start"}
            heights_m:
              type: object
              additionalProperties: false
              properties: {l: {oneOf: [{type: number}, {const: rise}]}, r: {oneOf: [{type: number}, {const: rise}]}}
              description: "ground height under each foot in this phase (m; a stair's tread; default 0)"
      rise_m: {type: number, description: "the step ends this much higher (m; stairs: the riser); pelvis_ty advances by it"}
  transcription:
    type: object
    additionalProperties: false
    properties:
      control_points: {type: integer, minimum: 4}
      knots: {enum: [uniform, phases], description: "uniform knot intervals (default), or a knot at every phase switch (predyn.predict.bspline.breakpoints_at)"}
      between: {type: integer, minimum: 0}
      gauss: {type: integer, minimum: 1}
      phase_points: {type: integer, minimum: 0, description: "extra constraint points inside each phase"}
      time_blend: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "with free phase durations: the clock's change at a switch spans 2 x time_blend of the shortest phase, centred on the switch or on its contact side next to a flight (default 0.25; predyn.predict.time_warp)"}
      scaling: {enum: [jacobi, none], description: "variable scaling of the optimal stage (default jacobi)"}
      dynamic_constraints: {enum: [grid, quadrature], description: "where path terms that read the dynamics are imposed"}
      compile: {enum: [auto, tcc, gcc, none], description: "Jacobians and Hessians of the node groups as compiled code, the same numbers as the virtual machine's (auto: every large one with tcc when it is on PATH, else none: 2-3x faster, about 2 s of compiling per large function; gcc: only the inverse dynamics' Jacobian and Hessian, which every dynamics node shares, with gcc -O1 into the persistent cache: 15x faster, about 30 s of compiling once per body; default none)"}
      hessian: {enum: [split, ad], description: "Lagrangian Hessian of the nodes that read the dynamics: split (default; by the chain rule through the inverse dynamics, 2-3x fewer operations) or ad (AD of the whole node function); the same numbers up to round-off"}
      id_jacobian: {enum: [closed_form, ad], description: "Jacobian of the inverse dynamics in the split nodes' Hessian and constraint Jacobian: ad (default) or closed_form (SpatialDynamics.id_derivatives where it applies: 1.6x faster constraint Jacobians, but the walking build takes longer and round-off moves the walking step to another local optimum)"}
      cost_hessian: {enum: [exact, gauss_newton], description: "the objective's Hessian in the optimal stage: exact (default), or 2 J^T J of its residuals (positive semi-definite; the constraints' curvature stays exact)"}
  body:
    type: object
    required: [stature_m, mass_kg]
    additionalProperties: false
    description: "the whole-body model built for this body (predyn.model.anthropometry) instead of the task's model file"
    properties:
      stature_m: {type: number, exclusiveMinimum: 0}
      mass_kg: {type: number, exclusiveMinimum: 0}
      sex: {enum: [male, female]}
      source: {type: string}
  load:
    type: object
    required: [name]
    oneOf: [{required: [point]}, {required: [frame, position_m]}]
    additionalProperties: false
    properties:
      name: {type: string}
      point: {type: string, description: "a named point of the model"}
      frame: {type: string, description: "a joint frame of the model (with position_m)"}
      position_m: {type: array, items: {type: number}, minItems: 3, maxItems: 3, description: "point in that frame (m)"}
      mass_lb: {type: number, minimum: 0, description: "a downward weight of this many pounds"}
      force_N: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
  term:
    type: object
    required: [type]
    properties:
      type: {type: string, description: "a term type of predyn.predict.terms.TERMS (checked with its own fields)"}
      mode: {enum: [cost, path, endpoint]}
      weight: {type: number, minimum: 0}
  initial:
    type: object
    additionalProperties: false
    properties:
      ramp: {type: object, additionalProperties: {type: array, items: {type: number}, minItems: 2, maxItems: 2}}
      bump: {type: object, additionalProperties: {type: number}}
      normative:
        type: object
        additionalProperties: false
        description: "leg angles from the Schwartz 2008 mean curves (when data_dir has them)"
        properties:
          speed_group: {enum: [VerySlow, Slow, Free, Fast, VeryFast]}
          dofs: {type: array, items: {type: string}}
properties:
  task: {type: string, pattern: "^[A-Za-z0-9_\\-]+$"}
  kind: {const: wholebody}
  description: {type: string}
  source: {type: string}
  model: {type: string}
  dynamics: {enum: [spatial, lagrangian], description: "formulation of the inverse dynamics (same torques)"}
  frozen_as_bounds: {type: boolean, description: "frozen DOFs as variables with equal bounds (default: constants)"}
  freeze: {type: array, items: {type: string}, description: "DOF name patterns held at the neutral posture"}
  contact_groups: {type: object, additionalProperties: {type: array, items: {type: string}, minItems: 1}}
  symmetry:
    type: object
    additionalProperties: false
    properties:
      negate: {type: array, items: {type: string}}
  gait: {$ref: "#/$defs/gait"}
  torque_limits_Nm:
    oneOf:
      - {type: number, exclusiveMinimum: 0}
      - {type: object, additionalProperties: {type: number, exclusiveMinimum: 0}}
  torque_limits_source: {type: string}
  torque_limits_body:
    type: object
    required: [stature_m, mass_kg]
    additionalProperties: false
    description: "the body the torque limits are for: a case with another body scales them by mass x stature"
    properties:
      stature_m: {type: number, exclusiveMinimum: 0}
      mass_kg: {type: number, exclusiveMinimum: 0}
  passive_moments: {$ref: "#/$defs/passive_moments"}
  weights_from: {type: string, description: "a weights table of rule identify (results/identify/<task>/<name>/weights.parquet, relative to the project root): its weights set on the cost terms it names (a term's name, else its type)"}
  normalise_objectives: {type: boolean, description: "each cost term divided by its value at the feasible solution in the optimal stage (default: true with weights_from, whose identified weights are for normalised terms; else false)"}
  transcription: {$ref: "#/$defs/transcription"}
  loads: {type: array, items: {$ref: "#/$defs/load"}}
  terms: {type: array, items: {$ref: "#/$defs/term"}, minItems: 1}
  initial: {$ref: "#/$defs/initial"}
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
        gait: {$ref: "#/$defs/gait"}
        transcription: {$ref: "#/$defs/transcription"}
        loads: {type: array, items: {$ref: "#/$defs/load"}}
        terms: {type: array, items: {$ref: "#/$defs/term"}}
        add_terms: {type: array, items: {$ref: "#/$defs/term"}, description: "terms appended to the task's (or the case's own) terms"}
        term_options: {type: object, additionalProperties: {type: object}, description: "term type or name -> fields set over the task's terms"}
        weights: {type: object, additionalProperties: {type: number, minimum: 0}, description: "cost term name -> weight (over the terms' own)"}
        initial: {$ref: "#/$defs/initial"}
        ipopt: {type: object}
        ipopt_feasible: {type: object}
        ipopt_optimal: {type: object}
        optimal_starts: {$ref: "#/$defs/optimal_starts"}
        dynamics: {enum: [spatial, lagrangian]}
        frozen_as_bounds: {type: boolean}
        passive_moments: {$ref: "#/$defs/passive_moments"}
        body: {$ref: "#/$defs/body"}
        weights_from: {type: string, description: "a weights table of rule identify (results/identify/<task>/<name>/weights.parquet, relative to the project root): its weights set on the cost terms it names (a term's name, else its type)"}
        normalise_objectives: {type: boolean, description: "each cost term divided by its value at the feasible solution in the optimal stage (default: true with weights_from, whose identified weights are for normalised terms; else false)"}
