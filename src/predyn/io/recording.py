"""Rerun recordings of a predicted (or measured) motion: the animated linkage, named
points, external forces, and q / tau time series per DOF.

Entity layout (global frame of the model, Y up; lengths m, forces N, torques N m):

    world                         ViewCoordinates RIGHT_HAND_Y_UP (static)
    world/model/links             LineStrips3D, one strip per joint (parent frame origin ->
                                  joint axis -> frame origin), coloured by branch, labelled
    world/model/joints            Points3D at each joint's axis, labelled with the DOF name
    world/model/points            Points3D at the model's named points (markers, hands, ...)
    world/model/com               Points3D, whole-body centre of mass
    world/loads/<name>            Arrows3D at the load's point, force * force_scale (m/N)
    plots/q/<dof>                 Scalars, rad (revolute) or m (prismatic)
    plots/tau/<dof>               Scalars, N m (revolute) or N (prismatic)
    plots/loads/<name>/fx|fy|fz   Scalars, N (unscaled force components)
    plots/<key>                   Scalars, each of extra_scalars

All temporal data go in with send_columns on the "time" timeline (durations, s).
Recordings are not byte-reproducible (Rerun stamps chunk ids); compare content.
"""

from __future__ import annotations

import uuid
from pathlib import Path

import numpy as np

from predyn.io._atomic import atomic_output
from predyn.io.tables import _canonical_json

__all__ = ["write_recording", "read_recording_scalars", "recording_id_for"]

APPLICATION_ID = "predyn"
TIMELINE = "time"
_NAMESPACE = uuid.uuid5(uuid.NAMESPACE_URL, "https://predyn/recording")

# Tableau-like palette, RGB; branches cycle through it.
_PALETTE = np.array(
    [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [127, 127, 127],
    ],
    dtype=np.uint8,
)


def recording_id_for(path, model=None, properties=None):
    """Deterministic recording id (UUID5) from the output path, the model and properties.

    The path is used as given (relative paths stay relative), so the same workflow run in
    another checkout gets the same id.
    """
    key = {
        "path": Path(path).as_posix(),
        "model": None if model is None else [model.name, model.digest],
        "properties": properties or {},
    }
    return str(uuid.uuid5(_NAMESPACE, _canonical_json(key)))


def _branches(model):
    """Branch index per joint: a new branch starts at a root or below a fork."""
    out, count = [], 0
    for j in model.joints:
        if j.parent < 0 or len(model.children(j.parent)) > 1:
            out.append(count)
            count += 1
        else:
            out.append(out[j.parent])
    return out


def _as_2d(name, a, n_rows, n_cols):
    a = np.asarray(a, dtype=float)
    if a.ndim == 1 and n_cols == 1:
        a = a[:, None]
    if a.shape != (n_rows, n_cols):
        raise ValueError(f"write_recording: {name} must have shape ({n_rows}, {n_cols}), got {a.shape}")
    return a


def _check_finite(name, a):
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a))[0]
        raise ValueError(f"write_recording: {name} has a non-finite value at index {tuple(int(i) for i in bad)}")


def _kinematics(dyn, model, q):
    """Per time: joint-axis points, link strips, frame origins, named points, COM."""
    N, n = q.shape
    origins, rots = dyn.frames.map(N)(q.T)
    o = np.asarray(origins).reshape(3, N, n).transpose(1, 2, 0)  # (N, n, 3)
    # rotations: column-major 3x3 per frame -> (N, n, 3, 3) row-major
    r = np.asarray(rots).reshape(9, N, n).transpose(1, 2, 0).reshape(N, n, 3, 3).swapaxes(-1, -2)
    axis_pts = np.empty((N, n, 3))
    strips = [[None] * n for _ in range(N)]
    for j in model.joints:
        org = np.asarray(j.origin, float)
        if j.parent < 0:
            p0 = np.zeros((N, 3))
            rp = np.broadcast_to(np.eye(3), (N, 3, 3))
        else:
            p0 = o[:, j.parent]
            rp = r[:, j.parent]
        jp = p0 + rp @ org[:3, 3]
        z = rp @ org[:3, 2]
        d = j.d + (0.0 if j.revolute else q[:, j.index])
        dp = jp + np.asarray(d)[..., None] * z if np.ndim(d) else jp + d * z
        axis_pts[:, j.index] = jp
        keep_j = bool(np.any(org[:3, 3] != 0))
        keep_d = (not j.revolute or j.d != 0) and j.a != 0
        for k in range(N):
            pts = [p0[k]]
            if keep_j:
                pts.append(jp[k])
            if keep_d:
                pts.append(dp[k])
            pts.append(o[k, j.index])
            strips[k][j.index] = np.array(pts)
    out = {"axis": axis_pts, "strips": strips, "origins": o}
    if model.points:
        zeros = np.zeros((n, N))
        pos = np.asarray(dyn.points.map(N)(q.T, zeros, zeros)[0])  # (3, P*N)
        out["points"] = pos.reshape(3, N, len(model.points)).transpose(1, 2, 0)
    if model.total_mass > 0:
        zeros = np.zeros((n, N))
        out["com"] = np.asarray(dyn.com.map(N)(q.T, zeros, zeros)[0]).T  # (N, 3)
    return out


def write_recording(
    path,
    model,
    times,
    q,
    tau=None,
    loads=None,
    recording_id=None,
    extra_scalars=None,
    *,
    properties=None,
    force_scale=None,
    dynamics=None,
    markers=None,
    polygons=None,
):
    """Write a Rerun .rrd recording of a motion of `model`.

    times: (N,) s. q: (N, n) joint values (rad / m). tau: (N, n) joint torques/forces.
    loads: list of {"name", "point": (N, 3) global m, "force": (N, 3) global N}, drawn as
        arrows of length force * force_scale (default: 1 m per body weight) and plotted raw.
    recording_id: default recording_id_for(path, model, properties) (deterministic).
    extra_scalars: {key: (N,) values} plotted under plots/<key>.
    properties: {key: str} provenance (task, case, config_hash, ...) stored as the
        recording property "predyn".
    dynamics: a predyn.dynamics.Dynamics of `model` to reuse (built if None).
    markers: {name: (N, k, 3) global m} points drawn under world/<name> (e.g. the ZMP).
    polygons: {name: list of N arrays (k_t, 3)} closed polygons under world/<name>
        (e.g. the support polygon; k_t may change over time).

    Atomic: written to a temporary file beside `path`, then moved. Returns the Path.
    """
    import rerun as rr
    import rerun.blueprint as rrb

    from predyn.dynamics import Dynamics

    path = Path(path)
    times = np.asarray(times, dtype=float).ravel()
    N, n = len(times), model.ndof
    if N == 0:
        raise ValueError("write_recording: no time points")
    _check_finite("times", times)
    q = _as_2d("q", q, N, n)
    _check_finite("q", q)
    if tau is not None:
        tau = _as_2d("tau", tau, N, n)
    checked = []
    for k, ld in enumerate(loads or []):
        if not {"name", "point", "force"} <= set(ld):
            raise ValueError(f"write_recording: loads[{k}] needs keys name, point, force; got {sorted(ld)}")
        point = _as_2d(f"loads[{k}].point", ld["point"], N, 3)
        force = _as_2d(f"loads[{k}].force", ld["force"], N, 3)
        checked.append({"name": str(ld["name"]), "point": point, "force": force})
    loads = checked
    extra = {str(k): _as_2d(f"extra_scalars[{k!r}]", v, N, 1)[:, 0] for k, v in (extra_scalars or {}).items()}
    props = {str(k): str(v) for k, v in (properties or {}).items()}
    if force_scale is None:
        weight = model.total_mass * model.gravity_magnitude
        force_scale = 1.0 / weight if weight > 0 else 1e-3
    if recording_id is None:
        recording_id = recording_id_for(path, model, props)

    dyn = dynamics if dynamics is not None else Dynamics(model)
    kin = _kinematics(dyn, model, q)
    esc = rr.escape_entity_path_part
    branch = _branches(model)
    colors = _PALETTE[np.asarray(branch) % len(_PALETTE)]
    index = [rr.TimeColumn(TIMELINE, duration=times)]

    blueprint = rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="world", name="motion"),
            rrb.Vertical(rrb.TimeSeriesView(origin="plots/q", name="q"), rrb.TimeSeriesView(origin="plots/tau", name="tau")),
        ),
        collapse_panels=True,
    )

    with atomic_output(path) as tmp:
        rec = rr.RecordingStream(application_id=APPLICATION_ID, recording_id=recording_id)
        rec.save(tmp, default_blueprint=blueprint)
        try:
            rec.send_recording_name(props.get("name", model.name))
            if props:
                rec.send_property("predyn", rr.AnyValues(**{k: [v] for k, v in props.items()}))
            rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Y_UP, static=True)

            # linkage
            rec.log(
                "world/model/links",
                rr.LineStrips3D.from_fields(colors=colors, labels=model.dof_names, show_labels=False, radii=[0.008]),
                static=True,
            )
            flat = [s for per_t in kin["strips"] for s in per_t]
            rec.send_columns("world/model/links", indexes=index, columns=rr.LineStrips3D.columns(strips=flat).partition([n] * N))
            rec.log(
                "world/model/joints", rr.Points3D.from_fields(colors=colors, labels=model.dof_names, radii=[0.015]), static=True
            )
            rec.send_columns(
                "world/model/joints",
                indexes=index,
                columns=rr.Points3D.columns(positions=kin["axis"].reshape(-1, 3)).partition([n] * N),
            )
            if "points" in kin:
                npts = len(model.points)
                rec.log(
                    "world/model/points",
                    rr.Points3D.from_fields(labels=[p.name for p in model.points], radii=[0.01]),
                    static=True,
                )
                rec.send_columns(
                    "world/model/points",
                    indexes=index,
                    columns=rr.Points3D.columns(positions=kin["points"].reshape(-1, 3)).partition([npts] * N),
                )
            if "com" in kin:
                rec.log("world/model/com", rr.Points3D.from_fields(labels=["COM"], radii=[0.02], colors=[[0, 0, 0]]), static=True)
                rec.send_columns("world/model/com", indexes=index, columns=rr.Points3D.columns(positions=kin["com"]))

            # external loads
            for ld in loads:
                name = esc(str(ld["name"]))
                rec.log(
                    f"world/loads/{name}", rr.Arrows3D.from_fields(labels=[str(ld["name"])], colors=[[200, 0, 0]]), static=True
                )
                rec.send_columns(
                    f"world/loads/{name}",
                    indexes=index,
                    columns=rr.Arrows3D.columns(origins=ld["point"], vectors=ld["force"] * force_scale),
                )
                for c, axis in enumerate("xyz"):
                    rec.send_columns(
                        f"plots/loads/{name}/f{axis}", indexes=index, columns=rr.Scalars.columns(scalars=ld["force"][:, c])
                    )

            for name, pts in (markers or {}).items():
                pts = np.asarray(pts, float).reshape(N, -1, 3)
                rec.log(f"world/{esc(name)}", rr.Points3D.from_fields(radii=[0.015], colors=[[0, 120, 255]]), static=True)
                rec.send_columns(f"world/{esc(name)}", indexes=index,
                                 columns=rr.Points3D.columns(positions=pts.reshape(-1, 3)).partition([pts.shape[1]] * N))
            for name, polys in (polygons or {}).items():
                if len(polys) != N:
                    raise ValueError(f"write_recording: polygons[{name!r}] needs {N} entries, got {len(polys)}")
                rec.log(f"world/{esc(name)}", rr.LineStrips3D.from_fields(colors=[[0, 160, 0]], radii=[0.004]), static=True)
                strips = [np.vstack([np.asarray(v, float), np.asarray(v, float)[:1]]) if len(v) else np.zeros((0, 3)) for v in polys]
                rec.send_columns(f"world/{esc(name)}", indexes=index, columns=rr.LineStrips3D.columns(strips=strips).partition([1] * N))

            # time series
            for j in model.joints:
                dof = esc(j.name)
                unit_q, unit_tau = ("rad", "N m") if j.revolute else ("m", "N")
                rec.log(f"plots/q/{dof}", rr.SeriesLines(names=f"{j.name} ({unit_q})"), static=True)
                rec.send_columns(f"plots/q/{dof}", indexes=index, columns=rr.Scalars.columns(scalars=q[:, j.index]))
                if tau is not None:
                    rec.log(f"plots/tau/{dof}", rr.SeriesLines(names=f"{j.name} ({unit_tau})"), static=True)
                    rec.send_columns(f"plots/tau/{dof}", indexes=index, columns=rr.Scalars.columns(scalars=tau[:, j.index]))
            for key, v in extra.items():
                ent = "/".join(esc(p) for p in key.split("/") if p)
                rec.send_columns(f"plots/{ent}", indexes=index, columns=rr.Scalars.columns(scalars=v))
        finally:
            rec.flush()
            rec.disconnect()
    return path


def read_recording_scalars(path, contents="/plots/**"):
    """Scalar time series of a recording as a wide DataFrame.

    Columns: "time" (s, float) and one per entity path with Scalars ("/plots/tau/q1", ...),
    rows sorted by time; a series without a value at a time is NaN there.
    """
    import pandas as pd
    from rerun.chunk import RrdReader

    path = Path(path)
    if not path.is_file():
        from predyn.errors import InputError

        raise InputError(path, "<file>", "an existing .rrd recording")
    store = RrdReader(path).stream().collect()
    raw = store.reader(index=TIMELINE, contents=contents).to_pandas()
    suffix = ":Scalars:scalars"
    out = {"time": raw[TIMELINE].to_numpy().astype("timedelta64[ns]").astype(np.int64) / 1e9}
    for col in raw.columns:
        if col.endswith(suffix):
            out[col[: -len(suffix)]] = [float(v[0]) if v is not None and len(v) else np.nan for v in raw[col]]
    df = pd.DataFrame(out).sort_values("time", kind="stable").reset_index(drop=True)
    return df
