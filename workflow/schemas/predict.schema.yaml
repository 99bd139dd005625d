$schema: "https://json-schema.org/draft/2020-12/schema"
description: "the `predict` section of the study config"
type: object
required: [tasks]
additionalProperties: false
properties:
  tasks:
    description: "task files (config/tasks/*.yaml, schema src/predyn/schemas/task.schema.yaml)"
    type: array
    minItems: 1
    items: {type: string}
  wholebody_tasks:
    description: >
      whole-body task files with ground contact (config/tasks/walking.yaml; schema
      src/predyn/schemas/wholebody_task.schema.yaml); both stages of a case run in one job
    type: array
    items: {type: string}
  lifting_tasks:
    description: >
      box-lifting task files (config/tasks/lifting.yaml; schema
      src/predyn/schemas/lifting_task.schema.yaml); both stages of a case run in one job
    type: array
    items: {type: string}
  cache:
    description: >
      compiled-solver cache shared by the two stages of a case (predyn.predict.cache):
      the feasible stage compiles the NLP, the optimal stage loads it; dir null = off
    type: object
    additionalProperties: false
    properties:
      dir: {type: ["string", "null"]}
      compiler: {type: string, description: "auto (tcc if on PATH, else off), a compiler name, or a command line"}
