# Validation of predicted walking (issue 8 sec. 6): each case of the walking task
# (results/predict/walking/<case>/, rule predict_wholebody) as a stride of the left side
# against the Schwartz 2008 bands (determinants, joint moments N m/kg, GRF in body weights)
# -> results/validate/walking/<case>/schwartz.parquet, and against the processed measured
# walk (validate.walking.trial, default subject01_walk1: rules cycles, grf, inverse_dynamics)
# -> measured.parquet; figures under results/figures/validate/walking/<case>/. Needs the
# shared data (HAVE_DATA). Logic: predyn.validate.walking_stage. Include after validate.smk.
# Optional config validate.walking (schema: validate.schema.yaml, properties.walking; defaults in
# predyn.validate.walking_stage.DEFAULTS): trial, speed_group (Free), speed_groups {case: group},
# full_stride_cases ([stride]), schwartz_z (1), band_z, min_cycles_band (3), min_plate_fraction.
import re

from predyn.validate import walking_stage as validate_ws

WALKING_CASES = [c for t, c, _ in WB_CASES if t == "walking"]
VALIDATE_WALKING = (config.get("validate") or {}).get("walking") or {}
VALIDATE_WALKING_TRIAL = VALIDATE_WALKING.get("trial", "subject01_walk1")
VALIDATE_WALKING_MEASURED = VALIDATE_WALKING_TRIAL in MOCAP_WITH_FORCES


rule validate_walking:
    input:
        unpack(
            lambda w: validate_ws.rule_inputs(
                w.case,
                WB_FILE[("walking", w.case)],
                DATA_DIR,
                VALIDATE_WALKING_TRIAL if VALIDATE_WALKING_MEASURED else None,
            )
        ),
    output:
        schwartz="results/validate/walking/{case}/schwartz.parquet",
        measured="results/validate/walking/{case}/measured.parquet",
        figures=report(
            directory("results/figures/validate/walking/{case}"),
            patterns=["{figure}.png"],
            caption="../report/validate_walking.rst",
            category="Validation",
            subcategory="walking {case}",
            labels={"case": "{case}", "figure": "{figure}"},
        ),
    log:
        "results/logs/validate/walking_{case}.log",
    wildcard_constraints:
        case=(
            "|".join(re.escape(c) for c in WALKING_CASES)
            if HAVE_DATA and WALKING_CASES
            else "(?!)"
        ),
    conda:
        "../envs/predyn.yaml"
    params:
        trial=VALIDATE_WALKING_TRIAL,
        settings={k: v for k, v in VALIDATE_WALKING.items() if k != "trial"},
        validate=config.get("validate") or {},
    script:
        "../scripts/validate_walking.py"


if HAVE_DATA:
    ALL_TARGETS += expand(
        "results/validate/walking/{case}/{f}",
        case=WALKING_CASES,
        f=["schwartz.parquet", "measured.parquet"],
    )
    ALL_TARGETS += expand("results/figures/validate/walking/{case}", case=WALKING_CASES)
