"""Snakemake adapter: box mass x strength percentile of a lifting case (rule lifting_mass_strength)."""

from predyn.io.script import start_log

sm = snakemake  # noqa: F821
start_log(sm)

import sys  # noqa: E402

from predyn.tasks import lifting_study as ls  # noqa: E402
from predyn.tasks.lifting import load_lifting_task  # noqa: E402

study = sm.params.study
df, meta = ls.mass_strength_study(load_lifting_task(sm.input.task), study["masses_kg"], study["percentiles"], study["case"],
                                  root=".", surfaces=sm.input.surfaces,
                                  progress=lambda m: print(f"[predyn lifting_mass_strength] {m}", file=sys.stderr))
ls.write_mass_strength(sm.output.table, df, meta, {"task_file": sm.input.task})
ls.plot_mass_strength(df, sm.output.figure)
