$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  The `validate` section of the study config [FORMULATION sec. 13, book ch. 9]:
  comparisons of predictions or processed trials with references (another IK result, a
  normative band, other trials), written to results/validate/<comparison>.parquet
  (determinant, metric, value, unit) with figures; rating studies (Wilcoxon signed-rank,
  exact binomial). Angles in degrees in the comparisons (the determinants' unit).
type: object
additionalProperties: false
$defs:
  name: {type: string, pattern: "^[A-Za-z0-9_\\-]+$"}
  speed_group: {enum: [VerySlow, Slow, Free, Fast, VeryFast], description: "a Schwartz 2008 speed group"}
  source:
    description: "one side of a comparison"
    type: object
    additionalProperties: false
    minProperties: 1
    maxProperties: 2
    properties:
      trial: {$ref: "#/$defs/name", description: "a mocap trial (its determinants / cycles)"}
      reference_ik: {$ref: "#/$defs/name", description: "the reference IK shipped with a trial (mocap.trials[].reference_ik)"}
      prediction:
        type: object
        additionalProperties: false
        required: [task, case]
        properties:
          task: {type: string}
          case: {type: string}
      normative: {enum: [schwartz2008]}
      speed_group: {enum: [auto, VerySlow, Slow, Free, Fast, VeryFast], description: "normative: group (auto = closest cycle timing)"}
properties:
  key_frames_pct:
    type: array
    items: {type: number, minimum: 0, maximum: 100}
    minItems: 2
    default: [0, 20, 40, 60, 80, 100]
  band_z:
    description: "band = mean +- band_z SD (1.96: 95 % band of subjects; 1: a table's +-1 SD)"
    type: number
    exclusiveMinimum: 0
    default: 1.96
  normative:
    type: object
    additionalProperties: false
    properties:
      schwartz2008:
        type: object
        additionalProperties: false
        required: [dir]
        properties:
          dir: {type: string, description: "under data_dir"}
          table: {enum: [joint_rotations, joint_moments, joint_power, grf, emg], default: joint_rotations}
  comparisons:
    type: array
    items:
      type: object
      additionalProperties: false
      required: [name, subject, reference]
      properties:
        name: {$ref: "#/$defs/name", description: "results/validate/<name>.parquet"}
        description: {type: string}
        subject: {$ref: "#/$defs/source"}
        reference: {$ref: "#/$defs/source"}
        domain: {enum: [time, cycle], default: cycle, description: "compare on the common time grid or on % of cycle"}
        determinants:
          type: array
          items: {type: string}
          minItems: 1
        reference_columns:
          description: "reference column -> determinant (with sign and offset), e.g. for OpenSim coordinates"
          type: object
          additionalProperties:
            type: object
            additionalProperties: false
            required: [column]
            properties:
              column: {type: string}
              sign: {enum: [-1, 1], default: 1}
              unit: {enum: [rad, deg, m], default: rad}
        metrics:
          type: array
          items:
            enum: [rms, correlation, rms_offset_removed, offset, integral_sq_error, percentage_error, band_share,
                   r2_keyframes, r2_pearson_keyframes, rms_vs_mean, correlation_vs_mean]
        thresholds:
          description: "pass marks reported next to the metrics (informative)"
          type: object
          additionalProperties: {type: number}
  lifting:
    description: >
      validation of the predicted box lifts (rule validate_lifting, predyn.validate.lifting;
      defaults in predyn.validate.lifting.DEFAULTS)
    type: object
    additionalProperties: false
    properties:
      cases:
        description: "lifting cases to validate (default [millard2017_stoop])"
        type: array
        items: {$ref: "#/$defs/name"}
        minItems: 1
        uniqueItems: true
      trials:
        description: "mocap trials with force plates to compare with (default [stoop1, stoop2])"
        type: array
        items: {$ref: "#/$defs/name"}
        minItems: 1
        uniqueItems: true
      side: {enum: [mean, r, l], description: "sided determinants: mean of right and left, or one side (default mean)"}
      n_points: {type: integer, minimum: 2, description: "grid points over 0..100 % lift height (default 101)"}
      key_frames_pct:
        type: array
        items: {type: number, minimum: 0, maximum: 100}
        minItems: 2
      rest_tol_m: {type: number, exclusiveMinimum: 0, description: "0 % and 100 % lift height this far inside the box's rise (default 0.002 m)"}
      gravity: {type: number, exclusiveMinimum: 0, description: "m/s^2, for body weights (default the model's 9.8062)"}
  walking:
    description: >
      validation of the predicted walking cases (rule validate_walking,
      predyn.validate.walking_stage; defaults in predyn.validate.walking_stage.DEFAULTS)
    type: object
    additionalProperties: false
    properties:
      trial: {$ref: "#/$defs/name", description: "the processed measured walk (default subject01_walk1)"}
      speed_group: {$ref: "#/$defs/speed_group", description: "Schwartz 2008 group (default Free)"}
      speed_groups:
        description: "per case: {case: group}"
        type: object
        additionalProperties: {$ref: "#/$defs/speed_group"}
      full_stride_cases:
        description: "cases whose tables already cover a stride (default [stride])"
        type: array
        items: {type: string}
      schwartz_z: {type: number, exclusiveMinimum: 0}
      band_z: {type: number, exclusiveMinimum: 0}
      min_cycles_band: {type: integer, minimum: 1}
      min_plate_fraction: {type: number, minimum: 0, maximum: 1}
      n_points: {type: integer, minimum: 2}
      key_frames_pct:
        type: array
        items: {type: number, minimum: 0, maximum: 100}
        minItems: 2
  ratings:
    description: "rating studies (book 9.5.4.1)"
    type: array
    items:
      type: object
      additionalProperties: false
      required: [name, test]
      properties:
        name: {$ref: "#/$defs/name"}
        test: {enum: [wilcoxon, binomial]}
        file: {type: string, description: "CSV with columns x, y (wilcoxon) or success (0/1, binomial)"}
        x: {type: array, items: {type: number}}
        y: {type: array, items: {type: number}}
        k: {type: integer, minimum: 0}
        n: {type: integer, minimum: 1}
        p: {type: number, minimum: 0, maximum: 1, default: 0.5}
        alternative: {enum: [two-sided, less, greater], default: two-sided}
