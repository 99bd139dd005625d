$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Cost-weight identifications (rule identify, predyn.identify): each entry finds the weights
  of `terms` (normalised to sum 1) that make the prediction of `task`/`case` match the
  `train` references; `test` references are evaluated only, never fitted. Writes
  results/identify/<task>/<name>/{weights,history,fit}.parquet.
type: array
items:
  type: object
  required: [name, task, case, terms, train]
  additionalProperties: false
  properties:
    name: {type: string, pattern: "^[A-Za-z0-9_\\-]+$"}
    description: {type: string}
    task: {type: string, description: "a task file (config/tasks/*.yaml): small engine, wholebody (walking) or lifting"}
    case: {type: string}
    terms:
      description: >-
        candidate cost terms: small engine, objective types (or term entries {type, ...}) that
        replace the case's terms; whole body, names of the case's cost terms (a term's name,
        else its type)
      type: array
      minItems: 1
      items:
        oneOf:
          - {type: string}
          - {type: object, required: [type]}
    add_terms:
      description: "whole body: cost terms appended to the case's terms (entries of predyn.predict.terms with a name; mode cost)"
      type: array
      items: {type: object, required: [type, name]}
    drop_terms:
      description: "whole body: names of the case's cost terms left out of the prediction (a fit over the task's other terms)"
      type: array
      items: {type: string}
    inner_start:
      description: >-
        whole body: where each inner solve starts. previous (default): the last solution and
        its multipliers (fast; the optimum reached can depend on the path of weights);
        guess: the task's feasible point from its initial guess, as the task's own
        prediction starts, so a weight vector's loss is that of the prediction a case with
        those weights makes
      enum: [previous, guess]
    start: {$ref: "#/$defs/weights", description: "the outer loop's start (default: the default weights)"}
    default: {$ref: "#/$defs/weights", description: "the task's default weights the fit is compared with (default: the file's)"}
    train: {type: array, minItems: 1, items: {$ref: "#/$defs/reference"}}
    test: {type: array, items: {$ref: "#/$defs/reference"}}
    determinants: {type: array, items: {type: string}, minItems: 1, description: "the loss's curves (default: the engine's)"}
    n_points: {type: integer, minimum: 11}
    side: {enum: [mean, r, l], description: "lifting: sided determinants as the mean of both sides or one side"}
    optimizer:
      type: object
      additionalProperties: false
      properties:
        method: {enum: [Nelder-Mead, Powell]}
        step: {type: number, exclusiveMinimum: 0}
        xatol: {type: number, exclusiveMinimum: 0}
        fatol: {type: number, exclusiveMinimum: 0}
        maxfev: {type: integer, minimum: 1}
$defs:
  weights:
    type: object
    additionalProperties: {type: number, minimum: 0}
    minProperties: 1
  reference:
    type: object
    additionalProperties: false
    oneOf:
      - required: [oracle]
      - required: [trial]
      - required: [schwartz2008]
    properties:
      name: {type: string, pattern: "^[A-Za-z0-9_.\\-]+$"}
      oracle:
        type: object
        required: [weights]
        additionalProperties: false
        properties:
          weights: {$ref: "#/$defs/weights"}
          params: {type: object, description: "NLP parameters of the oracle's condition (e.g. load:hand_load: [0, -20, 0])"}
      trial: {type: string, description: "a mocap trial (results/mocap/<trial>/)"}
      schwartz2008: {enum: [VerySlow, Slow, Free, Fast, VeryFast]}
