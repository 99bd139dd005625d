"""Figures from long profile tables (time, dof, q, qd, qdd, tau): matplotlib Agg,
no pyplot state, atomic and reproducible saves (no timestamps or software tags).

Angles are drawn in degrees for revolute DOFs (FORMULATION sec. 1: degrees only in config
files that say so and in figure axes); tables stay SI. Which DOFs are revolute comes from
`model` if given, else from a `dof_type` column, else every DOF is taken as revolute.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from predyn.io._atomic import atomic_output

__all__ = ["compare_figure", "legend_outside", "plot_compare", "plot_profiles", "profile_figure", "save_figure", "torque_limit_of"]

# column -> (SI unit revolute, SI unit prismatic, factor SI -> plotted for revolute, plotted unit revolute, prismatic)
_UNITS = {
    "q": ("rad", "m", 180.0 / np.pi, "deg", "m"),
    "qd": ("rad/s", "m/s", 180.0 / np.pi, "deg/s", "m/s"),
    "qdd": ("rad/s^2", "m/s^2", 180.0 / np.pi, "deg/s^2", "m/s^2"),
    "tau": ("N m", "N", 1.0, "N m", "N"),
}
_DPI = 100
_METADATA = {
    "png": {"Software": None},
    "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
    "svg": {"Creator": None, "Date": None},
}


def save_figure(fig, path, dpi=_DPI):
    """Save a matplotlib Figure atomically, without timestamps/software tags (png, pdf, svg)."""
    import matplotlib

    path = Path(path)
    fmt = path.suffix.lstrip(".").lower() or "png"
    if fmt not in _METADATA:
        raise ValueError(f"save_figure: unsupported format {fmt!r} for {path} (png, pdf, svg)")
    if fig.canvas is None or not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    with matplotlib.rc_context({"svg.hashsalt": "predyn", "svg.fonttype": "none"}), atomic_output(path) as tmp:
        fig.savefig(tmp, format=fmt, dpi=dpi, metadata=_METADATA[fmt])
    return path


def save_sagittal(fig, ax, path, title, xlabel="x, forward [m]"):
    """Finish a sagittal view of stick figures (the ground line, equal axes, labels in m)
    and save it (save_figure)."""
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("y, up [m]")
    ax.set_title(title)
    save_figure(fig, path)


def _dof_kinds(df, model=None):
    if model is not None:
        return {j.name: ("revolute" if j.revolute else "prismatic") for j in model.joints}
    if "dof_type" in df.columns:
        return dict(zip(df["dof"].astype(str), df["dof_type"].astype(str)))
    return {}


def _dof_order(frames, model=None):
    if model is not None:
        present = set().union(*(set(f["dof"].astype(str)) for f in frames))
        return [n for n in model.dof_names if n in present]
    seen = []
    for f in frames:
        for d in f["dof"].astype(str):
            if d not in seen:
                seen.append(d)
    return seen


def _unit(col, kind):
    _, _, _, unit_rev, unit_pri = _UNITS.get(col, ("", "", 1.0, "", ""))
    return unit_rev if kind != "prismatic" else unit_pri


def _series(df, dof, col, kind):
    sel = df[df["dof"].astype(str) == dof].sort_values("time", kind="stable")
    si_rev, si_pri, factor, unit_rev, unit_pri = _UNITS.get(col, ("", "", 1.0, "", ""))
    revolute = kind != "prismatic"
    y = sel[col].to_numpy(dtype=float) * (factor if revolute else 1.0)
    return sel["time"].to_numpy(dtype=float), y, (unit_rev if revolute else unit_pri)


def _grid(n_rows, n_cols, title):
    fig = Figure(figsize=(3.6 * n_cols + 0.6, 1.9 * n_rows + 0.8), layout="constrained")
    FigureCanvasAgg(fig)
    axes = np.atleast_2d(fig.subplots(n_rows, n_cols, sharex=True, squeeze=False))
    if title:
        fig.suptitle(title)
    return fig, axes


def _check(df, cols, what):
    missing = [c for c in ("time", "dof", *cols) if c not in df.columns]
    if missing:
        raise ValueError(f"{what}: profile table lacks columns {missing} (has {list(df.columns)})")


def legend_outside(fig, axes=None, **kw):
    """One legend for the figure, outside the axes (right of them; constrained layout makes
    room), so that it covers no curve. Entries are the axes' labelled artists, each label
    once, in order. Returns the Legend (None when nothing is labelled)."""
    axes = fig.axes if axes is None else list(np.ravel(axes))
    handles, labels = [], []
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    if not handles:
        return None
    if fig.get_layout_engine() is None:
        fig.set_layout_engine("constrained")
    return fig.legend(handles, labels, loc="outside right upper", fontsize=kw.pop("fontsize", "small"), frameon=False, **kw)


def torque_limit_of(torque_limits, dof, k):
    """The torque limit (|tau| <= limit, SI) of DOF `dof` (index k in the model's order): a
    scalar for all, a sequence in model order, or a mapping by DOF name; None if none."""
    if torque_limits is None:
        return None
    if isinstance(torque_limits, dict):
        v = torque_limits.get(dof)
    else:
        arr = np.atleast_1d(np.asarray(torque_limits, float))
        v = arr[0] if arr.size == 1 else (arr[k] if k is not None and k < arr.size else None)
    return None if v is None or not np.isfinite(float(v)) else float(v)


def _draw_limits(ax, lim, unit_label="torque limit"):
    for sign in (1.0, -1.0):
        ax.axhline(sign * lim, color="0.35", ls="--", lw=1.0, label=unit_label if sign > 0 else None)


def profile_figure(profiles_df, title=None, columns=("q", "tau"), model=None, torque_limits=None):
    """The Figure of plot_profiles: one row per DOF, one column per quantity (default q and
    tau) against time; every axis labelled with its unit. torque_limits (scalar, sequence in
    the model's DOF order or {dof: limit}; N m or N): dashed lines at +-limit on tau axes."""
    columns = tuple(columns)
    _check(profiles_df, columns, "plot_profiles")
    kinds = _dof_kinds(profiles_df, model)
    dofs = _dof_order([profiles_df], model)
    if not dofs:
        raise ValueError("plot_profiles: the profile table has no rows")
    order = list(model.dof_names) if model is not None else dofs
    fig, axes = _grid(len(dofs), len(columns), title)
    for r, dof in enumerate(dofs):
        for c, col in enumerate(columns):
            ax = axes[r, c]
            t, y, unit = _series(profiles_df, dof, col, kinds.get(dof))
            ax.plot(t, y, color="C0", lw=1.5)
            lim = torque_limit_of(torque_limits, dof, order.index(dof) if dof in order else None) if col == "tau" else None
            if lim is not None:
                _draw_limits(ax, lim, f"torque limit +-{lim:g} {unit}")
            ax.set_ylabel(f"{dof} {col} ({unit})" if unit else f"{dof} {col}")
            ax.grid(True, lw=0.3)
            if r == len(dofs) - 1:
                ax.set_xlabel("time (s)")
    if torque_limits is not None:
        legend_outside(fig, axes)
    return fig


def plot_profiles(profiles_df, path, title=None, columns=("q", "tau"), model=None, torque_limits=None):
    """profile_figure saved to `path` (torque limits dashed when given)."""
    return save_figure(profile_figure(profiles_df, title, columns, model, torque_limits), path)


def compare_figure(truth_df, predictions, columns=("q", "tau"), title=None, model=None, truth_label="experiment",
                   torque_limits=None):
    """Truth (thick black) against each prediction (dict label -> profile table), one row
    per DOF and one column per quantity; a quantity the truth lacks is drawn for the
    predictions only. Like the book's Figs 5.11-5.22. The legend is outside the axes;
    torque_limits as in profile_figure. Returns the Figure."""
    columns = tuple(columns)
    predictions = dict(predictions)
    frames = [truth_df, *predictions.values()] if truth_df is not None else list(predictions.values())
    if not frames:
        raise ValueError("plot_compare: nothing to plot")
    for label, df in predictions.items():
        _check(df, columns, f"plot_compare (prediction {label!r})")
    if truth_df is not None:
        _check(truth_df, (), "plot_compare (truth)")
    kinds = {}
    for f in frames:
        kinds.update(_dof_kinds(f, None))
    if model is not None:
        kinds.update(_dof_kinds(frames[0], model))
    dofs = _dof_order(frames, model)
    if not dofs:
        raise ValueError("plot_compare: the profile tables have no rows")
    order = list(model.dof_names) if model is not None else dofs
    fig, axes = _grid(len(dofs), len(columns), title)
    for r, dof in enumerate(dofs):
        for c, col in enumerate(columns):
            ax = axes[r, c]
            unit = _unit(col, kinds.get(dof))
            if truth_df is not None and col in truth_df.columns:
                t, y, unit = _series(truth_df, dof, col, kinds.get(dof))
                if len(t):
                    ax.plot(t, y, color="black", lw=2.2, label=truth_label)
            for k, (label, df) in enumerate(predictions.items()):
                t, y, unit = _series(df, dof, col, kinds.get(dof))
                if len(t):
                    ax.plot(t, y, color=f"C{k}", lw=1.3, ls=("-", "--", "-.", ":")[k % 4], label=label)
            lim = torque_limit_of(torque_limits, dof, order.index(dof)) if col == "tau" else None
            if lim is not None:
                _draw_limits(ax, lim, "torque limit")
            ax.set_ylabel(f"{dof} {col} ({unit})" if unit else f"{dof} {col}")
            ax.grid(True, lw=0.3)
            if r == len(dofs) - 1:
                ax.set_xlabel("time (s)")
    legend_outside(fig, axes)
    return fig


def plot_compare(truth_df, predictions, path, columns=("q", "tau"), title=None, model=None, truth_label="experiment",
                 torque_limits=None):
    """compare_figure saved to `path`."""
    return save_figure(compare_figure(truth_df, predictions, columns, title, model, truth_label, torque_limits), path)
