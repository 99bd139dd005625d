"""Snakemake adapter: the effort-stability Pareto front of a lifting case (rule lifting_pareto)."""

from predyn.io.script import start_log

sm = snakemake  # noqa: F821
start_log(sm)

import sys  # noqa: E402

from predyn.tasks import lifting_study as ls  # noqa: E402
from predyn.tasks.lifting import load_lifting_task  # noqa: E402

study = sm.params.study
df, meta = ls.pareto_front(load_lifting_task(sm.input.task), study["case"], study["w1"], root=".",
                           progress=lambda m: print(f"[predyn lifting_pareto] {m}", file=sys.stderr))
ls.write_pareto(sm.output.table, df, meta, {"task_file": sm.input.task})
ls.plot_pareto(df, sm.output.figure, meta)
