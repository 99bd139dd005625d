"""A predicted case's contract tables (DESIGN "Contract"), the one place both engines make
them: the small free-time engine (predyn.tasks.outputs) and the whole-body engine
(predyn.tasks.wholebody_run).

`profiles_table` turns the joint arrays of a solution on a time grid into the long
profiles table; `write_case_tables` writes a case's summary, profiles and the engine's
own tables (grf, zmp, named solutions, ...) together, with the case's metadata, so that
an error in any of them leaves none written, then the engine's other files (recording,
figures).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["PROFILE_COLUMNS", "SUMMARY_UNITS", "profiles_table", "write_case_tables"]

# the columns of profiles.parquet (schemas/profiles.table.yaml), in their order
PROFILE_COLUMNS = ("time", "dof", "q", "qd", "qdd", "tau", "dof_type")

# units of summary.parquet's open columns that every engine writes (the engine adds the
# objective's: that of its objective terms, and those of its own columns)
SUMMARY_UNITS = {"max_violation": "constraint units", "objective_terms": ""}


def profiles_table(model, times, q, qd, qdd, tau):
    """Long table (time, dof, q, qd, qdd, tau, dof_type) of a motion on a time grid: one
    row per (dof, time), the DOFs in the model's order. times (N,) s; q, qd, qdd, tau
    (n_dof, N) in SI (rad or m, ..., N m or N), rows in model.dof_names order."""
    times = np.asarray(times).ravel()
    q, qd, qdd, tau = (np.asarray(a) for a in (q, qd, qdd, tau))
    names = model.dof_names
    for key, a in (("q", q), ("qd", qd), ("qdd", qdd), ("tau", tau)):
        if a.shape != (len(names), len(times)):
            raise ValueError(f"profiles_table: {key} of shape {a.shape}, expected (n_dof, N) = {(len(names), len(times))}")
    frames = [pd.DataFrame({"time": times, "dof": n, "q": q[i], "qd": qd[i], "qdd": qdd[i], "tau": tau[i],
                            "dof_type": model.joints[i].type}) for i, n in enumerate(names)]
    return pd.concat(frames, ignore_index=True)


def write_case_tables(paths, metadata, *, summary=None, summary_units=None, profiles=None, solution_metadata=None,
                      tables=None, files=None):
    """Write a case's tables, then its other files.

    paths: {name: path} of the files to write ("summary", "profiles", the names of
        `tables` and `files`).
    metadata: the case's provenance, in every table's schema metadata.
    summary: the stage rows (a DataFrame or a list of row dicts), checked against the
        summary contract with `summary_units` ({column: unit}; SUMMARY_UNITS and the
        engine's).
    profiles: the long profiles table (`profiles_table`), checked against its contract;
        `solution_metadata` (which stage's solution it holds, ...) is added to its metadata.
    tables: {name: (data, units, schema or None, extra metadata or None)}: the engine's
        own tables (grf, zmp, named solutions, ...), with the case metadata plus theirs.
    files: {name: writer(path)} the engine's non-table outputs (recording, figures),
        written in order after every table is in place.

    The tables are written as one (predyn.io.write_tables): a table that fails its
    checks leaves none of them written. Returns the written tables' Paths.
    """
    from predyn.io.tables import write_tables  # the output layer: imported by the writers only

    entries = []
    if summary is not None:
        rows = summary if isinstance(summary, pd.DataFrame) else pd.DataFrame(list(summary))
        entries.append((paths["summary"], rows, summary_units, metadata, "summary"))
    if profiles is not None:
        entries.append((paths["profiles"], profiles, {}, {**metadata, **(solution_metadata or {})}, "profiles"))
    for name, (data, units, schema, extra) in (tables or {}).items():
        entries.append((paths[name], data, units, {**metadata, **(extra or {})}, schema))
    written = write_tables(entries)
    for name, writer in (files or {}).items():
        writer(paths[name])
    return written
