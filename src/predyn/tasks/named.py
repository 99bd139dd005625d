"""A case's solution by name: the control points of its active DOFs and auxiliary
variables as a dict, so a stage (or another build of the same case) starts from it."""

from __future__ import annotations

import numpy as np

__all__ = ["map_named", "named_trajectory"]


def map_named(setup, named):
    """Flat x of this build from a named trajectory (as stored by a previous stage):
    {'dof_names', 'n_control', 'P', aux...}; a build that differs is an error naming what."""
    lay = setup.layout
    if "dof_names" in named and tuple(named["dof_names"]) != lay.dof_names:
        a, b = set(named["dof_names"]), set(lay.dof_names)
        raise ValueError(f"warm start: active DOFs differ (only in the start: {sorted(a - b)}, only in this build: {sorted(b - a)})")
    P = np.asarray(named["P"], float)
    if P.shape != (lay.n_active, lay.n_control):
        raise ValueError(f"warm start: control points {P.shape} but this build has {(lay.n_active, lay.n_control)}")
    missing = [n for n in lay.aux_names if n not in named]
    if missing:
        raise ValueError(f"warm start: auxiliary variables {missing} missing")
    if lay.extra_channels and "E" not in named:
        # a start without the reaction channels (a build with the book's split): zero
        named = {**named, "E": np.zeros((lay.extra_channels, lay.n_control))}
    return lay.pack(named)


def named_trajectory(setup, x):
    out = setup.layout.unpack(x)
    out["dof_names"] = list(setup.layout.dof_names)
    out["n_control"] = setup.layout.n_control
    out["T"] = setup.layout.duration
    return out
