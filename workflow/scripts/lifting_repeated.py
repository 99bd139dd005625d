"""Snakemake adapter: a lift repeated with fatigue in the loop (rule lifting_repeated)."""

from predyn.io.script import start_log

sm = snakemake  # noqa: F821
start_log(sm)

import sys  # noqa: E402

from predyn.fatigue.repeated import plot_repeated  # noqa: E402
from predyn.tasks import lifting_study as ls  # noqa: E402
from predyn.tasks.lifting import load_lifting_task  # noqa: E402

spec, name = sm.params.spec, sm.wildcards.case
res, pred = ls.repeated_lifts(load_lifting_task(sm.input.task), spec["case"], spec["period_s"], spec["n_lifts"], root=".",
                              percentile=sm.params.percentile, surfaces=sm.input.surfaces, constants=sm.input.constants,
                              fatigue_fit=sm.input.fatigue_fit, source=sm.params.parameters.get("source", "published"),
                              fit=sm.params.parameters.get("fit", "abs_10_90"),
                              progress=lambda m: print(f"[predyn lifting_repeated {name}] {m}", file=sys.stderr))
ls.write_repeated_case(sm.output.table, res, pred, name, {"task_file": sm.input.task, "lifting_case": spec["case"]})
plot_repeated(res, sm.output.figure, title=f"{name}: {spec['case']} every {spec['period_s']:g} s")
