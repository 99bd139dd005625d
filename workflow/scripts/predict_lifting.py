"""Snakemake adapter: both stages of one lifting case and its tables (rule predict_lifting)."""

from predyn.io.script import start_log

sm = snakemake  # noqa: F821
start_log(sm)

import sys  # noqa: E402

from predyn.tasks.lifting import build_lifting_case, load_lifting_task  # noqa: E402
from predyn.tasks.wholebody_run import case_metadata, solve_stages, write_case  # noqa: E402


def progress(msg):
    print(f"[predyn {sm.wildcards.task}/{sm.wildcards.case}] {msg}", file=sys.stderr)


task = load_lifting_task(sm.input.task)
setup = build_lifting_case(task, sm.wildcards.case, root=".", progress=progress)
params = dict(sm.params.get("nlp_parameters", {}) or {})
stages = solve_stages(setup, params, progress=progress)
write_case(setup, stages, dict(sm.output), case_metadata(setup, params, sm.input.task), progress)
