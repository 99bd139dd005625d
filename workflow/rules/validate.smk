# Validation stage [FORMULATION sec. 13, book ch. 9]: comparisons configured under
# validate.comparisons (a trial's IK vs a reference IK, a normative band or another trial)
# -> results/validate/<comparison>.parquet (determinant, metric, value, unit) and figures
# under results/figures/validate/<comparison>/; the synthetic trial's recovery of its known
# joint angles -> results/validate/synthetic_recovery.parquet. Comparisons whose trials or
# data are absent are skipped with a message. Helpers: predyn.validate.comparisons.
from predyn.validate import comparisons as validate_cmp

VALIDATE = config.setdefault("validate", {})
validate(VALIDATE, "../schemas/validate.schema.yaml")
VALIDATE_COMPARISONS = validate_cmp.comparisons(VALIDATE)
VALIDATE_AVAILABLE = validate_cmp.available_comparisons(
    VALIDATE, MOCAP_AVAILABLE, MOCAP_TRIALS, DATA_DIR, log=DATA_LOG
)


rule validate:
    input:
        unpack(
            lambda w: validate_cmp.comparison_inputs(
                VALIDATE_COMPARISONS[w.comparison], MOCAP_TRIALS, DATA_DIR
            )
        ),
    output:
        table="results/validate/{comparison}.parquet",
        figures=report(
            directory("results/figures/validate/{comparison}"),
            patterns=["{figure}.png"],
            caption="../report/validate_comparison.rst",
            category="Validation",
            subcategory="{comparison}",
            labels={"figure": "{figure}"},
        ),
    log:
        "results/logs/validate/{comparison}.log",
    wildcard_constraints:
        comparison="|".join(VALIDATE_AVAILABLE) or "(?!)",
    conda:
        "../envs/predyn.yaml"
    params:
        comparison=lambda w: VALIDATE_COMPARISONS[w.comparison],
        validate=VALIDATE,
        trials=MOCAP_TRIALS,
    script:
        "../scripts/validate_compare.py"


rule synthetic_recovery:
    input:
        joints=f"results/mocap/{SYNTHETIC['trial']}/joints.parquet",
        subject=f"results/mocap/{SYNTHETIC['trial']}/subject.yaml",
        truth=mocap_wf.synthetic_outputs(MOCAP)["truth"],
    output:
        table="results/validate/synthetic_recovery.parquet",
    log:
        "results/logs/validate/synthetic_recovery.log",
    conda:
        "../envs/predyn.yaml"
    params:
        dofs=SYNTHETIC.get("recovery_dofs"),  # default: the model's DOF group "determinants"
        tolerance_deg=SYNTHETIC.get("recovery_tolerance_deg", 1.0),
    script:
        "../scripts/validate_synthetic.py"


ALL_TARGETS += expand(
    "results/validate/{comparison}.parquet", comparison=VALIDATE_AVAILABLE
)
if SYNTHETIC["enabled"]:
    ALL_TARGETS += rules.synthetic_recovery.output
