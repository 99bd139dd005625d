# Whole-body prediction with ground contact (walking): both stages of a case in one job,
# since the build (per-node derivatives) is the larger part of a short solve.
from predyn.identify.weights import weights_from_inputs
from predyn.tasks.wholebody import load_wholebody_task

_WB_SPECS = {
    f: load_wholebody_task(f) for f in config["predict"].get("wholebody_tasks", [])
}
WB_CASES = [(s.name, c, f) for f, s in _WB_SPECS.items() for c in s.cases]
WB_FILE = {(t, c): f for t, c, f in WB_CASES}

ALL_TARGETS += [f"results/predict/{t}/{c}/summary.parquet" for t, c, _ in WB_CASES]


rule predict_wholebody:
    input:
        task=lambda w: WB_FILE[(w.task, w.case)],
        # an identified weights table (weights_from) is made by rule identify first
        weights=lambda w: weights_from_inputs(WB_FILE[(w.task, w.case)], w.case),
    output:
        summary="results/predict/{task}/{case}/summary.parquet",
        profiles="results/predict/{task}/{case}/profiles.parquet",
        grf="results/predict/{task}/{case}/grf.parquet",
        zmp="results/predict/{task}/{case}/zmp.parquet",
        feasible_x="results/predict/{task}/{case}/feasible_x.parquet",
        recording="results/predict/{task}/{case}/recording.rrd",
        figures=directory("results/figures/predict/{task}/{case}"),
    log:
        "results/logs/predict/{task}/{case}/wholebody.log",
    wildcard_constraints:
        task="|".join(sorted({t for t, _, _ in WB_CASES})) or "NO_WHOLEBODY_TASK",
    conda:
        "../envs/predyn.yaml"
    params:
        data_dir=str(DATA_DIR) if HAVE_DATA else None,
        nlp_parameters={},
    script:
        "../scripts/predict_wholebody.py"


# -- cause-and-effect studies (config key wholebody_studies; opt in) ---------------------
from predyn.tasks.wholebody_study import check_studies, start_input, study_points
from predyn.workflow_support import config_files

# checked here (task, case, each value against the task field it sets); errors name the
# config file that gives wholebody_studies
WB_STUDIES = check_studies(
    config.get("wholebody_studies", []),
    config_source("wholebody_studies", config_files(workflow)),
)
WB_STUDY_POINTS = {n: [d for d, _ in study_points(s)] for n, s in WB_STUDIES.items()}
ALL_TARGETS += [
    f"results/studies/_aggregate/{n}/comparison.parquet" for n in WB_STUDIES
]


rule wholebody_study_case:
    input:
        unpack(lambda w: start_input(WB_STUDIES[w.study], w.point)),
        task=lambda w: WB_STUDIES[w.study]["task"],
    output:
        summary="results/studies/{study}/{point}/summary.parquet",
        profiles="results/studies/{study}/{point}/profiles.parquet",
        grf="results/studies/{study}/{point}/grf.parquet",
        zmp="results/studies/{study}/{point}/zmp.parquet",
        feasible_x="results/studies/{study}/{point}/feasible_x.parquet",
        solution_x="results/studies/{study}/{point}/solution_x.parquet",
        recording="results/studies/{study}/{point}/recording.rrd",
        outcome="results/studies/{study}/{point}/outcome.parquet",
    log:
        "results/logs/studies/{study}/{point}.log",
    wildcard_constraints:
        study="|".join(sorted(WB_STUDIES)) or "NO_WHOLEBODY_STUDY",
    conda:
        "../envs/predyn.yaml"
    params:
        study=lambda w: WB_STUDIES[w.study],
        data_dir=str(DATA_DIR) if HAVE_DATA else None,
    script:
        "../scripts/wholebody_study_case.py"


rule wholebody_study_aggregate:
    input:
        outcomes=lambda w: [
            f"results/studies/{w.study}/{p}/outcome.parquet"
            for p in WB_STUDY_POINTS[w.study]
        ],
    output:
        table="results/studies/_aggregate/{study}/comparison.parquet",
        figure="results/studies/_aggregate/{study}/outcomes.png",
    log:
        "results/logs/studies/{study}/aggregate.log",
    wildcard_constraints:
        study="|".join(sorted(WB_STUDIES)) or "NO_WHOLEBODY_STUDY",
    conda:
        "../envs/predyn.yaml"
    params:
        parameter=lambda w: WB_STUDIES[w.study]["parameter"],
    script:
        "../scripts/wholebody_study_aggregate.py"
