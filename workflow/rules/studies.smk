# Batch studies [issue 5]: a task case over a grid (or table) of parameter values.
#   study_case       one case, both stages (feasible, optimal) in one job, the prediction
#                    code path; outputs under results/studies/<study>/<p1>=<v1>/.../
#   study_aggregate  the study's cases as one dataset, a comparison table and figures under
#                    results/studies/_aggregate/<study>/ and results/figures/studies/<study>/
# Cases with the same problem shape share a compiled solver (studies.cache, see
# src/predyn/predict/cache.py).
import re
from pathlib import Path

from predyn.schemas import validate as predyn_validate
from predyn.schemas.checks import config_source
from predyn.studies import load_studies
from predyn.studies import optin
from predyn.workflow_support import config_files

# errors in the studies section name the config file that gives it (the last --configfile
# with a `studies` key, else config/config.yaml)
STUDIES_FILE = config_source("studies", config_files(workflow))
# predyn's validator first (a failed oneOf says what is expected), then Snakemake's
# (fills the schema's defaults)
predyn_validate(
    config.setdefault("studies", {}),
    str(Path(workflow.basedir) / "schemas" / "studies.schema.yaml"),
    STUDIES_FILE,
    prefix="studies",
)
validate(config["studies"], "../schemas/studies.schema.yaml")
# table rows: checked against study_table.schema.yaml, errors name the file line; study
# values against the task field they set, errors name STUDIES_FILE
STUDIES = load_studies(
    config["studies"],
    source=STUDIES_FILE,
    table_schema=str(Path(workflow.basedir) / "schemas" / "study_table.schema.yaml"),
)
STUDY_ENTRY = {e["name"]: e for e in config["studies"]["run"]}
STUDY_CASES = {
    (s.name, c.path): c.as_params(s) for s in STUDIES.values() for c in s.cases
}
STUDY_NAMES = "|".join(re.escape(s) for s in STUDIES) or "(?!)"
STUDY_POINT = r"[A-Za-z0-9_.+-]+=[A-Za-z0-9_.+-]+(/[A-Za-z0-9_.+-]+=[A-Za-z0-9_.+-]+)*"


for _s in STUDIES:
    ALL_TARGETS += [
        f"results/studies/_aggregate/{_s}/comparison.parquet",
        f"results/figures/studies/{_s}/outcomes.png",
    ]


rule study_case:
    input:
        task=lambda w: STUDY_CASES[(w.study, w.point)]["task"],
    output:
        summary="results/studies/{study}/{point}/summary.parquet",
        profiles="results/studies/{study}/{point}/profiles.parquet",
        recording="results/studies/{study}/{point}/recording.rrd",
        x="results/studies/{study}/{point}/feasible_x.parquet",
    log:
        "results/logs/studies/{study}/{point}/case.log",
    wildcard_constraints:
        study=STUDY_NAMES,
        point=STUDY_POINT,
    conda:
        "../envs/predyn.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=15,
    params:
        case=lambda w: STUDY_CASES[(w.study, w.point)],
    script:
        "../scripts/study_case.py"


rule study_aggregate:
    input:
        summaries=lambda w: [
            f"results/studies/{w.study}/{c.path}/summary.parquet"
            for c in STUDIES[w.study].cases
        ],
        profiles=lambda w: [
            f"results/studies/{w.study}/{c.path}/profiles.parquet"
            for c in STUDIES[w.study].cases
        ],
    output:
        summary="results/studies/_aggregate/{study}/summary.parquet",
        profiles="results/studies/_aggregate/{study}/profiles.parquet",
        comparison="results/studies/_aggregate/{study}/comparison.parquet",
        table=report(
            "results/studies/_aggregate/{study}/comparison.html",
            caption="../report/study_comparison.rst",
            category="Studies",
            subcategory="{study}",
            labels={"study": "{study}", "figure": "comparison table"},
        ),
        curves=report(
            "results/figures/studies/{study}/curves.png",
            caption="../report/study_curves.rst",
            category="Studies",
            subcategory="{study}",
            labels={"study": "{study}", "figure": "curves per case"},
        ),
        outcomes=report(
            "results/figures/studies/{study}/outcomes.png",
            caption="../report/study_outcomes.rst",
            category="Studies",
            subcategory="{study}",
            labels={"study": "{study}", "figure": "outcomes against parameters"},
        ),
    log:
        "results/logs/studies/{study}/aggregate.log",
    wildcard_constraints:
        study=STUDY_NAMES,
    conda:
        "../envs/predyn.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=10,
    params:
        entry=lambda w: STUDY_ENTRY[w.study],
        base_dir=lambda w: f"results/studies/{w.study}",
    script:
        "../scripts/study_aggregate.py"


# A target of an opt-in study (config/studies_*.yaml) that this run's config lacks: this
# rule's input function stops the run before any job, naming the --configfile that
# provides the study (predyn.studies.optin). Configured studies do not match it.
rule optin_study_not_configured:
    input:
        lambda w: optin.check_targets(
            [w.target], config, config_files=workflow.configfiles
        ),
    output:
        "{target}",
    log:
        "results/logs/studies/optin_study_not_configured/{target}.log",
    wildcard_constraints:
        target=optin.missing_pattern(config),
    localrule: True
    conda:
        "../envs/predyn.yaml"
    shell:
        "false"
