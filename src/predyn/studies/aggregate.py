"""A study's cases as one table: read exactly the declared per-case files as a hive
dataset, build the comparison table (one row per case), draw the study figures.

Reading: `pyarrow.dataset.dataset(files, partitioning=hive with the study's declared
parameter types, partition_base_dir=results/studies/<study>)`, never the directory (it
also holds recordings). Rows come out in the study's declared case order.

Columns that depend on the run, not on the inputs (timings, cache hits) are listed in
RUN_DEPENDENT; timings are named as such (`*_s` for seconds, `timing_` for derived
ratios, e.g. timing_cost_ratio); everything else is reproducible to the bit.
"""

from __future__ import annotations

import html
import json

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.dataset as ds

__all__ = [
    "RUN_DEPENDENT",
    "comparison_html",
    "comparison_table",
    "column_units",
    "comparison_units",
    "partition_schema",
    "plot_curves",
    "plot_outcomes",
    "outcome_columns",
    "outcomes_figure",
    "read_cases",
]

RUN_DEPENDENT = ("wall_s", "build_s", "solve_s", "solve_s_feasible", "solve_s_optimal", "timing_cost_ratio", "nlp_cache")
_ARROW = {"integer": pa.int64(), "number": pa.float64(), "string": pa.string()}


def partition_schema(study):
    """Arrow schema of the hive keys: one field per parameter, typed from its values."""
    from predyn.studies.spec import PARAMETERS

    return pa.schema(
        [pa.field(p, _ARROW[study.dtype(p)], metadata={"unit": PARAMETERS[p].unit}) for p in study.parameters]
    )


def read_cases(study, files, base_dir):
    """One pyarrow Table of the given per-case files (all of one kind: summary.parquet or
    profiles.parquet), with columns study, case_path, <parameters...>, <file columns...>,
    in declared case order (then file row order). Field units are kept."""
    files = [str(f) for f in files]
    part = ds.partitioning(partition_schema(study), flavor="hive")
    dset = ds.dataset(files, format="parquet", partitioning=part, partition_base_dir=str(base_dir))
    frags = list(dset.get_fragments())
    order = {c.path: i for i, c in enumerate(study.cases)}
    tables = []
    for frag in frags:
        rel = frag.path[len(str(base_dir)) :].strip("/").rsplit("/", 1)[0]
        if rel not in order:
            raise ValueError(f"{frag.path}: not a case of study {study.name} (declared: {sorted(order)})")
        t = frag.to_table(schema=dset.schema)
        tables.append((order[rel], rel, t))
    tables.sort(key=lambda x: x[0])
    if not tables:
        raise ValueError(f"study {study.name}: no case files given")
    file_fields = [f for f in dset.schema if f.name not in study.parameters]
    pfields = list(partition_schema(study))
    out = []
    for _, rel, t in tables:
        n = t.num_rows
        cols = [pa.array([study.name] * n, pa.string()), pa.array([rel] * n, pa.string())]
        cols += [t.column(f.name).combine_chunks().cast(f.type) for f in pfields]
        cols += [t.column(f.name).combine_chunks() for f in file_fields]
        out.append(pa.Table.from_arrays(cols, schema=pa.schema(
            [pa.field("study", pa.string(), metadata={"unit": ""}), pa.field("case_path", pa.string(), metadata={"unit": ""}), *pfields, *file_fields]
        )))
    return pa.concat_tables(out)


def column_units(table):
    """{column: unit} from a pyarrow table's field metadata."""
    return {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in table.schema}


def comparison_table(study, summary, profiles):
    """One row per case: parameters, solver status of both stages, objective, T, peak |tau|
    per DOF, build and solve times. summary, profiles: tables from read_cases (pyarrow or
    pandas). Returns a DataFrame in declared case order."""
    s = summary.to_pandas() if isinstance(summary, pa.Table) else summary
    p = profiles.to_pandas() if isinstance(profiles, pa.Table) else profiles
    dofs = list(dict.fromkeys(p["dof"].astype(str)))
    rows = []
    for case in study.cases:
        cs = s[s["case_path"] == case.path]
        feas = cs[cs["stage"] == "feasible"].iloc[0]
        opt = cs[cs["stage"] == "optimal"].iloc[0]
        prof = p[p["case_path"] == case.path]
        row = {"study": study.name, "case_path": case.path, **case.values}
        row.update(
            task=str(opt["task"]),
            case=str(opt["case"]),
            status_feasible=str(feas["status"]),
            success_feasible=bool(feas["success"]),
            status=str(opt["status"]),
            success=bool(opt["success"]),
            objective=float(opt["objective"]),
            T=float(opt["T"]),
            iterate_T=float(opt["iterate_T"]) if "iterate_T" in opt.index else float("nan"),
            iterations_feasible=int(feas["iterations"]),
            iterations=int(opt["iterations"]),
            max_violation=float(opt["max_violation"]),
        )
        # a case whose optimal stage failed has no result: peak |tau| is NaN, the last
        # iterate's is kept as iterate_peak_tau_* (diagnosis only)
        ok = bool(opt["success"])
        for d in dofs:
            tau = prof.loc[prof["dof"].astype(str) == d, "tau"].to_numpy(float)
            peak = float(np.max(np.abs(tau))) if tau.size else float("nan")
            row[f"peak_tau_{d}"] = peak if ok else float("nan")
            row[f"iterate_peak_tau_{d}"] = float("nan") if ok else peak
        solve = float(feas["solve_s"]) + float(opt["solve_s"])
        row.update(
            build_s=float(opt["build_s"]),
            solve_s_feasible=float(feas["solve_s"]),
            solve_s_optimal=float(opt["solve_s"]),
            solve_s=solve,
            timing_cost_ratio=(float(opt["build_s"]) + solve) / solve if solve > 0 else float("nan"),
            nlp_cache=str(opt["nlp_cache"]) if "nlp_cache" in opt.index else "",
        )
        rows.append(row)
    return pd.DataFrame(rows)


def comparison_units(study, summary, profiles):
    """{column: unit} of the comparison table (from the per-case files' field units)."""
    from predyn.studies.spec import PARAMETERS

    su = column_units(summary) if isinstance(summary, pa.Table) else {}
    p = profiles.to_pandas() if isinstance(profiles, pa.Table) else profiles
    kinds = dict(zip(p["dof"].astype(str), p["dof_type"].astype(str))) if "dof_type" in p.columns else {}
    units = {p_: PARAMETERS[p_].unit for p_ in study.parameters}
    units.update(objective=su.get("objective", ""), T="s", iterate_T="s", max_violation=su.get("max_violation", "constraint units"))
    for d in dict.fromkeys(p["dof"].astype(str)):
        units[f"peak_tau_{d}"] = units[f"iterate_peak_tau_{d}"] = "N" if kinds.get(d) == "prismatic" else "N m"
    units.update(build_s="s", solve_s_feasible="s", solve_s_optimal="s", solve_s="s", timing_cost_ratio="")
    return units


def _fmt(v):
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (float, np.floating)):
        return "nan" if not np.isfinite(v) else f"{v:.4g}"
    return str(v)


def comparison_html(study, comparison, units, path):
    """The comparison table as a self-contained HTML page (for the report)."""
    from predyn.io import atomic_output

    cols = [c for c in comparison.columns if c not in ("study",)]
    head = "".join(
        f"<th>{html.escape(c)}" + (f"<br><small>({html.escape(units[c])})</small>" if units.get(c) else "") + "</th>" for c in cols
    )
    body = []
    for _, r in comparison.iterrows():
        cls = "" if r["success"] else ' class="fail"'
        body.append(f"<tr{cls}>" + "".join(f"<td>{html.escape(_fmt(r[c]))}</td>" for c in cols) + "</tr>")
    params = ", ".join(study.parameters)
    text = f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>study {html.escape(study.name)}</title>
<style>
body {{ font-family: sans-serif; font-size: 13px; }}
table {{ border-collapse: collapse; }}
th, td {{ border: 1px solid #bbb; padding: 3px 6px; text-align: right; }}
th {{ background: #eee; }}
tr.fail td {{ background: #fde2e2; }}
</style></head><body>
<h3>Study {html.escape(study.name)}: {html.escape(study.task)} case {html.escape(study.case)}, {len(study.cases)} cases over {html.escape(params)}</h3>
<table><thead><tr>{head}</tr></thead><tbody>
{chr(10).join(body)}
</tbody></table>
<p>peak_tau_*: max |tau| over the optimal motion (NaN when the optimal stage failed; iterate_T and
iterate_peak_tau_* are the failed last iterate's, for diagnosis only); solve_s: both stages;
timing_cost_ratio = (build_s + solve_s) / solve_s (a timing: differs between runs);
nlp_cache: off (the compiled whole-NLP cache is retired; the column stays for the table's readers). Red rows: the optimal stage did not succeed.</p>
</body></html>
"""
    with atomic_output(path) as tmp:
        tmp.write_text(text)
    return path


def plot_curves(study, profiles, path):
    """q and tau of every case overlaid (one row per DOF)."""
    from predyn.io import plot_compare

    p = profiles.to_pandas() if isinstance(profiles, pa.Table) else profiles
    preds = {c.path.replace("/", ", "): p[p["case_path"] == c.path] for c in study.cases}
    title = f"study {study.name}: {study.task.rsplit('/', 1)[-1]} / {study.case}, {len(study.cases)} cases"
    return plot_compare(None, preds, path, title=title)


def is_timing(column):
    """A timing or run-dependent column (seconds of build/solve/wall time, timing_ ratios,
    cache hits): not a study outcome, never plotted as one."""
    c = str(column)
    return c in RUN_DEPENDENT or c.startswith("timing_") or (c.endswith("_s") and c.startswith(("solve", "build", "wall")))


def outcome_columns(comparison):
    """The scalar outcomes plotted against each parameter: objective, T and peak |tau| per
    DOF (timings such as solve_s, wall_s, timing_* are not outcomes: they differ between runs)."""
    cols = ["objective", "T", *[c for c in comparison.columns if str(c).startswith("peak_tau_")]]
    return [c for c in cols if c in comparison.columns and not is_timing(c)]


def outcomes_figure(study, comparison, units):
    """The Figure of plot_outcomes: outcome_columns against each parameter, one line per
    combination of the other parameters (each column's legend above its axes, outside
    them); x = failed case. Every
    axis names its unit ("-" for dimensionless values)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    outcomes = outcome_columns(comparison)
    params = list(study.parameters)
    fig = Figure(figsize=(3.8 * len(params) + 0.8, 1.9 * len(outcomes) + 1.4), layout="constrained")
    FigureCanvasAgg(fig)
    axes = np.atleast_2d(fig.subplots(len(outcomes), len(params), squeeze=False))
    fig.suptitle(f"study {study.name}: outcomes against each parameter")
    for c, par in enumerate(params):
        others = [q for q in params if q != par]
        groups = comparison.groupby(others, sort=False) if others else [((), comparison)]
        for r, out in enumerate(outcomes):
            ax = axes[r, c]
            for k, (key, g) in enumerate(groups):
                key = key if isinstance(key, tuple) else (key,)
                label = ", ".join(f"{q}={v}" for q, v in zip(others, key)) or None
                xs = g[par].to_numpy()
                ys = g[out].to_numpy(float)
                order = np.argsort(xs, kind="stable") if g[par].dtype.kind in "if" else np.arange(len(xs))
                xs, ys, ok = xs[order], ys[order], g["success"].to_numpy(bool)[order]
                ax.plot(xs, ys, color=f"C{k}", lw=1.2, marker="o", ms=4, label=label)
                if (~ok).any():
                    ax.plot(xs[~ok], ys[~ok], ls="none", marker="x", ms=8, color="black", label="failed case")
            ax.set_ylabel(f"{out} ({units.get(out) or '-'})", fontsize="small")
            ax.grid(True, lw=0.3)
            if r == len(outcomes) - 1:
                ax.set_xlabel(f"{par} ({units.get(par) or '-'})")
    for c in range(len(params)):  # each column's own legend (its groups), above its top axes
        entries = dict(zip(*reversed(axes[0, c].get_legend_handles_labels())))  # label -> handle, once each
        if entries:
            axes[0, c].legend(list(entries.values()), list(entries), loc="lower left", bbox_to_anchor=(0.0, 1.02), borderaxespad=0.0, fontsize="x-small",
                              frameon=False, ncol=2)
    return fig


def plot_outcomes(study, comparison, units, path):
    """outcomes_figure saved to `path` (no timings among the outcomes)."""
    from predyn.io import save_figure

    return save_figure(outcomes_figure(study, comparison, units), path)


def study_metadata(study):
    """Schema metadata of the aggregated tables."""
    return {
        "study": study.name,
        "study_task_file": study.task,
        "study_case": study.case,
        "study_parameters": json.dumps(list(study.parameters)),
        "study_kinds": json.dumps(study.kinds(), sort_keys=True),
        "study_cases": json.dumps([c.path for c in study.cases]),
    }
