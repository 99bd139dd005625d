"""A case's solution by name: the control points of its active DOFs and auxiliary
variables as a dict, so a stage (or another build of the same case) starts from it."""

from __future__ import annotations

import zlib

import numpy as np

__all__ = ["map_named", "named_multipliers", "named_trajectory"]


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


def named_trajectory(setup, x, result=None):
    """The named form of flat x. With `result` (an optimal stage's dict: its `lam_g`,
    `lam_x` and parameters `p`), the solution's multipliers come along under
    `multipliers`, per unit of the case's objective J (not of the stage's J / scale), so a
    later solve of the same build with other cost weights starts from the primal-dual
    point (predyn.tasks.wholebody_run.solve_stages)."""
    out = setup.layout.unpack(x)
    out["dof_names"] = list(setup.layout.dof_names)
    out["n_control"] = setup.layout.n_control
    out["T"] = setup.layout.duration
    w, s = objective_factor(setup, result["p"]) if result is not None and "lam_g" in result else (0.0, 1.0)
    if w:
        out["multipliers"] = {"lam_g": np.asarray(result["lam_g"], float) * s / w,
                              "lam_x": np.asarray(result["lam_x"], float) * s / w,
                              "constraints": _constraint_key(setup)}
    return out


def named_multipliers(setup, named, p):
    """(lam_g, lam_x) of a named start for a solve with parameters p (flat), or None when
    the start has none or they belong to another build (other constraint rows)."""
    m = (named or {}).get("multipliers")
    if not m or m.get("constraints") != _constraint_key(setup) or len(m["lam_x"]) != setup.layout.n_x:
        return None
    w, s = objective_factor(setup, p)
    return np.asarray(m["lam_g"], float) * w / s, np.asarray(m["lam_x"], float) * w / s


def objective_factor(setup, p):
    """(objective_weight, objective_scale) of flat parameters p: the stage minimises
    weight / scale x J."""
    P = setup.params
    return float(np.asarray(p)[P.slice("objective_weight")][0]), float(np.asarray(p)[P.slice("objective_scale")][0])


def _constraint_key(setup):
    """The build's constraint rows (count, CRC of their labels): multipliers fit only those."""
    return len(setup.nlp.lbg), zlib.crc32("\n".join(setup.nlp.glabels).encode())
