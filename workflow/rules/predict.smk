# Prediction: feasibility first (J = constant), then the physical objective warm started.
# The case tables (PREDICT_CASES, TRUTH_TASKS, CONVERGENCE_TASKS) are built in common.smk.


wildcard_constraints:
    task="[A-Za-z0-9_\-]+",
    case="[A-Za-z0-9_.\-]+",


# the two-stage rules below serve the tasks of predict.tasks only (whole-body tasks have
# their own rule, wholebody.smk)
PREDICT_TASK_RE = "|".join(sorted({t for t, _, _ in PREDICT_CASES}))

from predyn.workflow_support import case_outputs

ALL_TARGETS += case_outputs(
    "results/predict/{task}/{case}/summary.parquet", PREDICT_CASES
)
ALL_TARGETS += case_outputs("results/figures/predict/{task}/{case}.png", PREDICT_CASES)


rule feasible:
    input:
        task=lambda w: CASE_FILE[(w.task, w.case)],
    output:
        x="results/predict/{task}/{case}/feasible_x.parquet",
        summary="results/predict/{task}/{case}/feasible_summary.parquet",
    log:
        "results/logs/predict/{task}/{case}/feasible.log",
    wildcard_constraints:
        task=PREDICT_TASK_RE,
    conda:
        "../envs/predyn.yaml"
    params:
        stage="feasible",
        nlp_parameters={},
    script:
        "../scripts/predict.py"


rule optimal:
    input:
        task=lambda w: CASE_FILE[(w.task, w.case)],
        x="results/predict/{task}/{case}/feasible_x.parquet",
        summary="results/predict/{task}/{case}/feasible_summary.parquet",
    output:
        summary="results/predict/{task}/{case}/summary.parquet",
        profiles="results/predict/{task}/{case}/profiles.parquet",
        recording="results/predict/{task}/{case}/recording.rrd",
        figure=report(
            "results/figures/predict/{task}/{case}.png",
            caption="../report/predict_profiles.rst",
            category="Prediction",
            subcategory="{task}",
            labels={"case": "{case}", "figure": "profiles"},
        ),
    log:
        "results/logs/predict/{task}/{case}/optimal.log",
    wildcard_constraints:
        task=PREDICT_TASK_RE,
    conda:
        "../envs/predyn.yaml"
    params:
        stage="optimal",
        nlp_parameters={},
    script:
        "../scripts/predict.py"


ALL_TARGETS += [f"results/predict/{t}/errors.parquet" for t in TRUTH_TASKS]


rule truth_errors:
    input:
        task=lambda w: TRUTH_TASKS[w.task],
        profiles=lambda w: [
            f"results/predict/{t}/{c}/profiles.parquet"
            for t, c, _ in PREDICT_CASES
            if t == w.task
        ],
    output:
        table="results/predict/{task}/errors.parquet",
        figures=report(
            directory("results/figures/predict/{task}/truth_compare"),
            patterns=["{name}.png"],
            caption="../report/predict_truth.rst",
            category="Prediction",
            subcategory="{task}",
            labels={"case": "{name}", "figure": "against the known solution"},
        ),
    log:
        "results/logs/predict/{task}/truth_errors.log",
    conda:
        "../envs/predyn.yaml"
    script:
        "../scripts/truth_errors.py"


ALL_TARGETS += [f"results/predict/convergence/{k}.parquet" for k in CONVERGENCE_TASKS]


rule convergence:
    input:
        task=lambda w: CONVERGENCE_TASKS[w.study],
    output:
        grid="results/predict/convergence/{study}.parquet",
        starts="results/predict/convergence/{study}_starts.parquet",
        figure=report(
            "results/figures/predict/convergence/{study}.png",
            caption="../report/predict_convergence.rst",
            category="Prediction",
            subcategory="convergence",
            labels={"case": "{study}", "figure": "convergence"},
        ),
    log:
        "results/logs/predict/convergence/{study}.log",
    conda:
        "../envs/predyn.yaml"
    script:
        "../scripts/convergence.py"
