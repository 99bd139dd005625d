# Validation of a predicted box lift (issue 11 sec. 3; book 8.6, FORMULATION secs. 10, 13): the
# lifting case (results/predict/lifting/<case>/: profiles, grf, box, summary) against the
# Millard 2017 stoop lifts processed by the mocap stage (results/mocap/<trial>/determinants and
# grf; the box pose CSV beside each trial's C3D under data_dir): the six determinants over
# 0-100 % lift height (E, R^2 at key frames, share inside the trials' min-max envelope) and the
# total vertical ground reaction (body weights) -> results/validate/lifting/<case>/; figures
# under results/figures/validate/lifting/<case>/. Needs the shared data (HAVE_DATA). Logic:
# predyn.validate.lifting. Include after mocap.smk and wholebody.smk.
# Optional config validate.lifting (schema: validate.schema.yaml, properties.lifting; defaults in
# predyn.validate.lifting.DEFAULTS): cases ([millard2017_stoop] unless wholebody lists lifting
# cases), trials ([stoop1, stoop2]), side (mean | r | l), n_points (101), rest_tol_m (0.002).
import re

from predyn.validate import lifting as validate_lift

VALIDATE_LIFTING = (config.get("validate") or {}).get("lifting") or {}
LIFTING_CASES = VALIDATE_LIFTING.get("cases") or [
    c for t, c, _ in LIFT_CASES if t == "lifting" and c == "millard2017_stoop"
]
LIFTING_TRIALS = [
    t
    for t in VALIDATE_LIFTING.get("trials", ["stoop1", "stoop2"])
    if t in MOCAP_WITH_FORCES
]


rule validate_lifting:
    input:
        unpack(
            lambda w: validate_lift.rule_inputs(
                w.case, LIFTING_TRIALS, DATA_DIR, MOCAP_TRIALS
            )
        ),
    output:
        determinants="results/validate/lifting/{case}/determinants.parquet",
        keyframes="results/validate/lifting/{case}/keyframes.parquet",
        grf="results/validate/lifting/{case}/grf.parquet",
        summary="results/validate/lifting/{case}/summary.parquet",
        figures=report(
            directory("results/figures/validate/lifting/{case}"),
            patterns=["{figure}.png"],
            caption="../report/validate_lifting.rst",
            category="Validation",
            subcategory="lifting {case}",
            labels={"case": "{case}", "figure": "{figure}"},
        ),
    log:
        "results/logs/validate/lifting_{case}.log",
    wildcard_constraints:
        case=(
            "|".join(re.escape(c) for c in LIFTING_CASES)
            if HAVE_DATA and LIFTING_TRIALS
            else "(?!)"
        ),
    conda:
        "../envs/predyn.yaml"
    params:
        trials={t: MOCAP_TRIALS[t] for t in LIFTING_TRIALS},
        task_file=lambda w: str(
            LIFT_FILE.get(("lifting", w.case), "config/tasks/lifting.yaml")
        ),
        settings={
            k: v for k, v in VALIDATE_LIFTING.items() if k not in ("cases", "trials")
        },
        validate=config.get("validate") or {},
    script:
        "../scripts/validate_lifting.py"


if HAVE_DATA and LIFTING_TRIALS:
    ALL_TARGETS += [
        f"results/validate/lifting/{c}/summary.parquet" for c in LIFTING_CASES
    ]
