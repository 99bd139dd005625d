"""Snakemake adapter for rule identify (issue 17 sec. 3): one cost-weight identification
(predyn.identify.stage.run); writes weights, history and fit."""

from predyn.io.script import start_log

sm = snakemake  # noqa: F821
start_log(sm)

import sys  # noqa: E402

from predyn.identify import stage  # noqa: E402


def progress(msg):
    print(f"[predyn identify {sm.wildcards.task}/{sm.wildcards.name}] {msg}", file=sys.stderr, flush=True)


files = {k: str(v) for k, v in sm.input.items()}
result = stage.run(sm.params.entry, files, data_dir=sm.params.data_dir, mocap_trials=sm.params.mocap_trials, progress=progress)
stage.write(result, {"weights": sm.output.weights, "history": sm.output.history, "fit": sm.output.fit})
s = result["summary"]
progress(f"wrote {sm.output.weights} ({s['n_evaluations']} evaluations, {s['n_inner_solves']} inner solves)")
