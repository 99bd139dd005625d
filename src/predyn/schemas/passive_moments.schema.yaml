$schema: https://json-schema.org/draft/2020-12/schema
title: passive joint moments (predyn.dynamics.passive)
description: >
  Double-exponential passive joint moments per DOF, M_ref = k1 exp(k2 (theta - theta_upper))
  + k3 exp(k4 (theta - theta_lower)) - damping theta_dot, theta = sign q (rad).
type: object
required: [source, citation]
additionalProperties: false
properties:
  source: {type: string}
  citation: {type: string}
  licence: {type: string}
  notes: {type: string}
  damping_Nms_per_rad: {type: number, minimum: 0}
  riener_edrich:
    type: object
    required: [hip, knee, ankle]
    additionalProperties: false
    description: "coefficients of the Riener & Edrich (1999) leg moments (predyn.dynamics.passive.RienerEdrichLeg)"
    properties:
      hip: {type: array, items: {type: number}, minItems: 7, maxItems: 7}
      knee: {type: array, items: {type: number}, minItems: 11, maxItems: 11}
      ankle: {type: array, items: {type: number}, minItems: 7, maxItems: 7}
  riener_edrich_legs:
    type: array
    items:
      type: object
      required: [hip, knee, ankle]
      additionalProperties: false
      properties: {hip: {type: string}, knee: {type: string}, ankle: {type: string}}
  dofs:
    type: array
    minItems: 1
    items:
      type: object
      required: [dofs, k, theta_deg]
      additionalProperties: false
      properties:
        reference_coordinate: {type: string, description: the coordinate the coefficients were published for}
        dofs: {type: array, items: {type: string}, minItems: 1, description: shell patterns of model DOF names}
        k: {type: array, items: {type: number}, minItems: 4, maxItems: 4, description: "k1 (N m), k2 (1/rad), k3 (N m), k4 (1/rad)"}
        theta_deg:
          type: array
          items: {type: number}
          minItems: 2
          maxItems: 2
          description: theta_lower, theta_upper of the reference coordinate (deg)
        sign: {enum: [1, -1], description: reference coordinate = sign x model DOF}
        summed: {type: boolean, description: "the DOFs form one chain: the reference coordinate is sign x the sum of their angles and the moment acts on each (default false: each DOF alone)"}
