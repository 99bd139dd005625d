"""Snakemake adapter for one case of a study (rule `study_case`): both prediction stages in
one process, through the compiled-NLP cache and predyn.tasks.outputs.run_case (as the
prediction rules), written like the prediction rules' outputs."""

from predyn.io.script import start_log

sm = snakemake  # noqa: F821
start_log(sm)

import sys  # noqa: E402

from predyn.tasks.outputs import run_case  # noqa: E402

case = sm.params.case


def progress(msg):
    print(f"[predyn study {case['study']}/{case['path']}] {msg}", file=sys.stderr)


run_case(
    sm.input.task,
    case["case"],
    ("feasible", "optimal"),
    sm.output.items(),
    overrides=case["overrides"],
    values=case["values"],
    options=case["options"],
    cache=sm.config["studies"]["cache"],  # not a param: changing where the cache lives reruns nothing
    meta_extra={"study": case["study"], "study_case": case["path"], "study_values": case["values"]},
    progress=progress,
)
