"""Snakemake adapter for the two prediction stages (rules `feasible` and `optimal`): one
stage per job, through predyn.tasks.outputs.run_case (as the study rule)."""

from predyn.io.script import start_log

sm = snakemake  # noqa: F821
start_log(sm)

import sys  # noqa: E402

from predyn.tasks.outputs import run_case  # noqa: E402


def progress(msg):
    print(f"[predyn {sm.wildcards.task}/{sm.wildcards.case}] {msg}", file=sys.stderr)


run_case(
    sm.input.task,
    sm.wildcards.case,
    (sm.params.stage,),
    sm.output.items(),
    inputs=sm.input.items(),
    nlp_params=sm.params.get("nlp_parameters"),
    # not a param: where the cache lives reruns nothing; the optimal stage loads the solver
    # the feasible stage compiled (same NLP, same key)
    cache=sm.config["predict"].get("cache"),
    progress=progress,
)
