$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  predyn study configuration (config/config.yaml). Each stage's section is validated in
  detail by its own schema (workflow/schemas/<stage>.schema.yaml) in its rule file.
type: object
required: [data_dir, predict]
properties:
  data_dir:
    type: string
    description: "published data directory (shared/data); rules that need it are skipped when absent"
  predict: {type: object}
  strength: {type: object}
  fatigue: {type: object}
  mocap: {type: object}
  validate: {type: object}
  studies: {type: object}
  posture: {type: object}
  identify:
    description: "cost-weight identifications (rule identify; each entry checked against src/predyn/schemas/identify.schema.yaml)"
    type: array
    items: {type: object, required: [name, task, case, terms, train]}
  wholebody_studies:
    description: "cause-and-effect studies of whole-body tasks (opt in: config/studies_walking.yaml)"
    type: array
    items:
      type: object
      required: [name, task, case, parameter, values]
      additionalProperties: false
      properties:
        name: {type: string, pattern: "^[A-Za-z0-9_\\-]+$"}
        task: {type: string}
        case: {type: string}
        parameter: {enum: [backpack_lb, knee_flexion_max_deg, body_percentile]}
        anthropometry: {type: string, description: "body_percentile: the table of stature and mass percentiles (config/anthropometry/*.yaml)"}
        sex: {enum: [male, female], default: male}
        values: {type: array, items: {type: number}, minItems: 1}
        warm_start:
          description: "guess: every point from the task's initial guess; previous: each from the solution of the one listed before it (a continuation)"
          enum: [guess, previous]
          default: guess
  lifting_studies:
    description: "studies of the lifting task: Pareto front, box mass x strength, repeated lifts (opt in: config/studies_lifting.yaml)"
    type: object
    required: [task]
    additionalProperties: false
    properties:
      task: {type: string}
      surfaces: {type: string, description: "the strength stage's fits table (rule fit_strength)"}
      pareto:
        type: object
        required: [case, w1]
        additionalProperties: false
        properties:
          case: {type: string}
          w1: {type: array, items: {type: number, minimum: 0, maximum: 1}, minItems: 2, uniqueItems: true}
      mass_strength:
        type: object
        required: [case, masses_kg, percentiles]
        additionalProperties: false
        properties:
          case: {type: string}
          masses_kg: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1}
          percentiles: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 100}, minItems: 1}
      repeated:
        type: object
        required: [cases]
        additionalProperties: false
        properties:
          percentile: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 100}
          cases:
            type: array
            items:
              type: object
              required: [name, case, period_s, n_lifts]
              additionalProperties: false
              properties:
                name: {type: string, pattern: "^[A-Za-z0-9_\\-]+$"}
                case: {type: string}
                period_s: {type: number, exclusiveMinimum: 0}
                n_lifts: {type: integer, minimum: 1}
