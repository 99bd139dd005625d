# Cost-weight identification (issue 17 sec. 3; predyn.identify): bilevel inverse optimal
# control (Mombaur, Truong & Laumond 2010), a derivative-free outer loop over the log-ratios
# of the candidate terms' weights around the task's prediction. Config section `identify:`
# (a list; schema src/predyn/schemas/identify.schema.yaml); the default config runs the
# two-link oracle, config/identify_walking.yaml and config/identify_lifting.yaml the
# whole-body identifications (opt in). Writes results/identify/<task>/<name>/
# {weights,history,fit}.parquet. Include after mocap.smk (MOCAP_TRIALS, HAVE_DATA).
import re

from predyn.identify import spec as identify_spec

IDENTIFY = identify_spec.check(config.get("identify") or [], CONFIG_FILE)
IDENTIFY_ENTRY = {(t, e["name"]): e for t, e in IDENTIFY}
# an identification that reads published or processed data needs the shared data
IDENTIFY_RUN = [
    k for k, e in IDENTIFY_ENTRY.items() if HAVE_DATA or not identify_spec.needs_data(e)
]


rule identify:
    input:
        unpack(
            lambda w: identify_spec.rule_inputs(
                IDENTIFY_ENTRY[(w.task, w.name)], DATA_DIR, MOCAP_TRIALS
            )
        ),
    output:
        weights="results/identify/{task}/{name}/weights.parquet",
        history="results/identify/{task}/{name}/history.parquet",
        fit="results/identify/{task}/{name}/fit.parquet",
    log:
        "results/logs/identify/{task}/{name}.log",
    wildcard_constraints:
        task="|".join(re.escape(t) for t, _ in IDENTIFY_RUN) or "(?!)",
        name="|".join(re.escape(n) for _, n in IDENTIFY_RUN) or "(?!)",
    conda:
        "../envs/predyn.yaml"
    params:
        entry=lambda w: IDENTIFY_ENTRY[(w.task, w.name)],
        data_dir=str(DATA_DIR),
        mocap_trials=MOCAP_TRIALS,
    script:
        "../scripts/identify.py"


ALL_TARGETS += [f"results/identify/{t}/{n}/weights.parquet" for t, n in IDENTIFY_RUN]
