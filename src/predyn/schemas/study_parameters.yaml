# The study parameters of every task kind: the declarative half of the one registry
# (predyn.studies.registry binds each to the functions that apply its values).
#   kind: nlp (the points share one problem shape, one compiled solver) | structural (rebuild)
#   applies: nlp | bounds | body | task_field | cost_weight (how a value reaches the problem)
#   task_kinds: small (studies.run), wholebody (wholebody_studies), lifting (lifting_studies)
#   schema: JSON schema of a value (that of the task field it sets; a string
#     "<packaged schema>#<pointer>" refers to one); field: that field, for messages
load_N:
  kind: nlp
  unit: N
  applies: nlp
  task_kinds: [small]
  doc: >-
    magnitude of the task's external load, straight down (-Y): NLP parameter load:<name> = (0, -v, 0) N;
    the load is the task's only one or the study's options.load
  schema: {type: number, minimum: 0}
  field: the load's magnitude (N, downward)
torque_limit_Nm:
  kind: nlp
  unit: N m
  applies: nlp
  task_kinds: [small]
  doc: >-
    symmetric joint torque limit on every DOF: NLP parameters torque_lower = -v, torque_upper = v
    (the case's torque_limits is set to v as well, so terms normalised by it agree)
  schema: {type: number, exclusiveMinimum: 0}
  field: torque_limits (a symmetric limit, N m)
control_points:
  kind: structural
  unit: ""
  applies: task_field
  task_kinds: [small]
  dtype: integer
  doc: B-spline control points per DOF (transcription.control_points)
  schema: "task#/$defs/transcription/properties/control_points"
  field: transcription.control_points
backpack_lb:
  kind: nlp
  unit: lb
  applies: nlp
  task_kinds: [wholebody]
  doc: >-
    a downward point load of that many pounds on the task's `backpack` load (NLP parameter
    load:backpack; the task declares where it acts)
  schema: "wholebody_task#/$defs/load/properties/mass_lb"
  field: loads.<backpack>.mass_lb
knee_flexion_max_deg:
  kind: nlp
  unit: deg
  applies: bounds
  task_kinds: [wholebody]
  doc: "a knee brace: the upper limit of both knees' flexion (the control-point bounds)"
  field: the upper limit of knee_flexion_r/l (deg), above their lower limit
body_percentile:
  kind: structural
  unit: "%"
  applies: body
  task_kinds: [wholebody]
  doc: >-
    the body (stature, mass) of that percentile in the study's `anthropometry` table (for its `sex`):
    the whole-body model rebuilt for it, the task's torque limits scaled by mass x stature
  schema: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 100}
  field: the case's body, a percentile (%)
w1:
  kind: nlp
  unit: "1"
  applies: cost_weight
  task_kinds: [lifting]
  doc: weight of the normalised effort (cost_weight:effort); w2 = 1 - w1 that of the normalised stability
  schema: {type: number, minimum: 0, maximum: 1}
  field: cost weights of effort and stability
box_mass_kg:
  kind: structural
  unit: kg
  applies: task_field
  task_kinds: [lifting]
  doc: the carried box's mass (the case's box.mass_kg)
  schema: {type: number, exclusiveMinimum: 0}
  field: box.mass_kg
percentile:
  kind: structural
  unit: "%"
  applies: task_field
  task_kinds: [lifting]
  doc: strength percentile of a `strength_limits` path term added to the case's terms (surfaces of the strength stage)
  schema: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 100}
  field: terms.<strength_limits>.percentile
strength_capacity:
  kind: nlp
  unit: "1"
  applies: nlp
  task_kinds: [lifting]
  dtype: mapping
  doc: >-
    residual strength capacity per joint region (0-1), from the fatigue model between repeated lifts:
    NLP parameters strength_capacity:<region>
