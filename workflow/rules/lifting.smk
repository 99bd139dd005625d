# Box lifting (issue 11; book ch. 8): both stages of a lifting case in one job, its tables
# (the contract's plus grf, zmp and box) and figures. Logic: predyn.tasks.lifting.
from predyn.identify.weights import weights_from_inputs
from predyn.tasks.lifting import load_lifting_task
from predyn.tasks.spec import check_task_folders

_LIFT_SPECS = {
    f: load_lifting_task(f) for f in config["predict"].get("lifting_tasks", [])
}
# one task name per results/predict/<task>/ across predict, whole-body and lifting files
check_task_folders(_TASK_SPECS, _WB_SPECS, _LIFT_SPECS)
LIFT_CASES = [(s.name, c, f) for f, s in _LIFT_SPECS.items() for c in s.cases]
LIFT_FILE = {(t, c): f for t, c, f in LIFT_CASES}

ALL_TARGETS += [f"results/predict/{t}/{c}/summary.parquet" for t, c, _ in LIFT_CASES]


rule predict_lifting:
    input:
        task=lambda w: LIFT_FILE[(w.task, w.case)],
        # an identified weights table (weights_from) is made by rule identify first
        weights=lambda w: weights_from_inputs(LIFT_FILE[(w.task, w.case)], w.case),
    output:
        summary="results/predict/{task}/{case}/summary.parquet",
        profiles="results/predict/{task}/{case}/profiles.parquet",
        grf="results/predict/{task}/{case}/grf.parquet",
        zmp="results/predict/{task}/{case}/zmp.parquet",
        box="results/predict/{task}/{case}/box.parquet",
        feasible_x="results/predict/{task}/{case}/feasible_x.parquet",
        recording="results/predict/{task}/{case}/recording.rrd",
        figures=directory("results/figures/predict/{task}/{case}"),
    log:
        "results/logs/predict/{task}/{case}/lifting.log",
    wildcard_constraints:
        task="|".join(sorted({t for t, _, _ in LIFT_CASES})) or "NO_LIFTING_TASK",
    conda:
        "../envs/predyn.yaml"
    params:
        nlp_parameters={},
    script:
        "../scripts/predict_lifting.py"
