"""Inverse dynamics of measured motion (issue 8 sec. 4): joint moments from the IK joint
angles and the force plates, with the same model dynamics as the predictions
(predyn.dynamics.Dynamics, FORMULATION sec. 3).

Kinematics. The IK joint coordinates q(t) of every DOF are low-passed with predyn's
4th-order zero-lag Butterworth (predyn.mocap.filtering.lowpass: a 2nd-order design run
forward and backward, Winter-corrected so the combined response is -3 dB at `cutoff_hz`;
6 Hz by default, `cutoff_hz: null` = no filter), then differentiated analytically through a
quintic interpolating spline of the filtered samples (scipy make_interp_spline, k = 5):
qd = q', qdd = q''. Frames with NaN coordinates (unfilled marker gaps, invalid frames of
joints.parquet) split the trial into segments, each filtered and differentiated on its
own; segments shorter than `min_segment_frames` give NaN.

Forces. Each foot's ground reaction (the grf table of rule grf: force F on the subject,
its centre of pressure c and free moment T, global axes) is turned into its moment about
the global origin, M_O = c x F + T, which is continuous through heel strike and toe off
(zero off the plate, where c is undefined). F and M_O are low-passed with the same
filter at `force_cutoff_hz` (default: the kinematics' cutoff, so that the two sides of the
equations of motion see the same bandwidth) on the plates' clock, then interpolated
linearly to the IK frames. A foot's wrench is applied to the model's rear-foot frame (the
frame of the contact point `heel_<foot>`) as an ExternalLoad at the frame origin p with
the free moment h = M_O - p x F: exactly the wrench of F acting at c plus T. A plate both
feet stand on ('both') is split between the feet by distance, as FORMULATION sec. 4 splits
the ZMP reaction: share_r = d_l / (d_r + d_l), d = horizontal distance from the COP to
each ankle joint centre. A free moment absent from the force file counts as zero (stated
in the metadata).

Outputs (tables of `moments_table` / `residuals_table`): the joint moments of every
actuated DOF, sign = the model's joint convention (the generalized force that drives q
positive; the model's anatomical signs are +1 for every joint DOF, so this is also the
anatomical sign: flexion moment positive where flexion is positive), per kg of body
mass; and the residual generalized forces on the six virtual DOFs (pelvis_tx, ty, tz in N
along global X, Y, Z; pelvis_tilt, list, rotation in N m about the axes of those joints),
which a perfect model with perfect data would make zero.
"""

from __future__ import annotations

import numpy as np

from predyn.errors import InputError

__all__ = [
    "ID_DEFAULTS",
    "id_settings",
    "filter_description",
    "smooth_and_differentiate",
    "foot_wrenches",
    "MeasuredID",
    "measured_inverse_dynamics",
    "moments_table",
    "residuals_table",
    "residual_summary",
    "MOMENT_UNITS",
    "RESIDUAL_UNITS",
]

ID_DEFAULTS = {
    "cutoff_hz": 6.0,  # kinematics low-pass (None: unfiltered)
    "force_cutoff_hz": "same",  # forces low-pass: 'same' = cutoff_hz, None = unfiltered
    "min_segment_frames": 8,
    "n_virtual": 6,
}
FEET = ("r", "l")
MOMENT_UNITS = {
    "time": "s",
    "dof": "",
    "tau": "N m (N for prismatic DOFs)",
    "tau_per_kg": "N m/kg",
    "valid": "",
    "plate_load_bw": "body weights",
}
RESIDUAL_UNITS = {
    "time": "s",
    "dof": "",
    "residual": "N (pelvis_tx|ty|tz) or N m (pelvis rotations)",
    "unit": "",
    "residual_normalised": "body weights (forces) or body weight x height (moments)",
    "valid": "",
    "plate_load_bw": "body weights",
}


def id_settings(cfg=None):
    """ID_DEFAULTS updated by `cfg` (the merged mocap inverse_dynamics settings)."""
    out = dict(ID_DEFAULTS)
    out.update({k: v for k, v in (cfg or {}).items()})
    if out["force_cutoff_hz"] == "same":
        out["force_cutoff_hz"] = out["cutoff_hz"]
    return out


def filter_description(settings):
    """One sentence naming the filters and the differentiation (for table metadata)."""
    s = id_settings(settings)

    def f(fc):
        if fc is None:
            return "none"
        return (
            f"4th-order zero-lag Butterworth low-pass at {float(fc):g} Hz (2nd-order design, forward-backward, "
            "Winter-corrected to -3 dB at the cutoff; predyn.mocap.filtering.lowpass)"
        )

    return (
        f"joint coordinates: {f(s['cutoff_hz'])}; derivatives: analytic, quintic interpolating spline "
        f"of the filtered samples; forces and moments about the origin (M_O = COP x F + T): "
        f"{f(s['force_cutoff_hz'])}, then linear interpolation to the IK frames"
    )


def _check_uniform(t, where):
    t = np.asarray(t, float)
    if t.ndim != 1 or len(t) < 2 or not np.all(np.diff(t) > 0):
        raise InputError(where, "time", "strictly increasing sample times", "not increasing")
    dt = np.diff(t)
    if np.max(np.abs(dt - dt.mean())) > 1e-6 * max(1.0, dt.mean()) + 1e-9:
        raise InputError(where, "time", "a uniform sample rate", f"steps {dt.min():.6g}..{dt.max():.6g} s")
    return 1.0 / dt.mean()


def _segments(ok):
    """[(start, stop)] of the runs of True in ok."""
    idx = np.flatnonzero(np.diff(np.concatenate([[0], ok.astype(int), [0]])))
    return list(zip(idx[::2], idx[1::2]))


def smooth_and_differentiate(t, q, cutoff_hz=ID_DEFAULTS["cutoff_hz"], min_segment_frames=8, where="<joints>"):
    """(q, qd, qdd), each (N, n), of samples q (N, n) at uniform times t (N,).

    Butterworth (see the module docstring) at cutoff_hz (None: none), then the derivatives
    of a quintic interpolating spline. A frame is used only if every coordinate is finite;
    each run of usable frames is processed alone; runs shorter than min_segment_frames
    (at least 6, the spline's need) and unusable frames give NaN rows."""
    from scipy.interpolate import make_interp_spline

    from predyn.mocap.filtering import lowpass

    t = np.asarray(t, float)
    q = np.asarray(q, float)
    fs = _check_uniform(t, where)
    ok = np.isfinite(q).all(axis=1)
    out = [np.full_like(q, np.nan) for _ in range(3)]
    for a, b in _segments(ok):
        if b - a < max(6, int(min_segment_frames)):
            continue
        qs = q[a:b]
        if cutoff_hz is not None:
            qs = lowpass(qs, fs, cutoff_hz, axis=0)
        sp = make_interp_spline(t[a:b], qs, k=5)
        out[0][a:b] = qs
        out[1][a:b] = sp(t[a:b], 1)
        out[2][a:b] = sp(t[a:b], 2)
    return tuple(out)


def foot_wrenches(grf, t, force_cutoff_hz=None, where="<grf>"):
    """{foot: (F (N, 3), M_O (N, 3))} on the times t from a grf table (time, foot, fx, fy,
    fz, cop_x, cop_y, cop_z[, tx, ty, tz]); feet 'r', 'l' and 'both' if present. Outside
    the plates' time span the rows are NaN. Also returns whether a free moment was absent."""
    from predyn.mocap.filtering import lowpass

    need = ["time", "foot", "fx", "fy", "fz", "cop_x", "cop_y", "cop_z"]
    missing = [c for c in need if c not in grf.columns]
    if missing:
        raise InputError(where, "columns", ", ".join(need), f"missing {missing}")
    t = np.asarray(t, float)
    out = {}
    no_free_moment = False
    for foot, g in grf.groupby("foot", sort=True):
        g = g.sort_values("time")
        tp = g["time"].to_numpy(float)
        f = g[["fx", "fy", "fz"]].to_numpy(float)
        cop = g[["cop_x", "cop_y", "cop_z"]].to_numpy(float)
        if all(c in g.columns for c in ("tx", "ty", "tz")):
            tq = g[["tx", "ty", "tz"]].to_numpy(float)
        else:
            tq = np.full_like(f, np.nan)
        on = np.isfinite(f).all(axis=1) & (np.abs(f).sum(axis=1) > 0) & np.isfinite(cop).all(axis=1)
        if on.any() and np.isnan(tq[on]).all():
            no_free_moment = True
        f = np.where(on[:, None], np.nan_to_num(f), 0.0)
        m = np.where(on[:, None], np.cross(np.nan_to_num(cop), f) + np.nan_to_num(tq), 0.0)
        if force_cutoff_hz is not None:
            fs = _check_uniform(tp, where)
            f = lowpass(f, fs, force_cutoff_hz, axis=0)
            m = lowpass(m, fs, force_cutoff_hz, axis=0)
        fi = np.column_stack([np.interp(t, tp, f[:, k], left=np.nan, right=np.nan) for k in range(3)])
        mi = np.column_stack([np.interp(t, tp, m[:, k], left=np.nan, right=np.nan) for k in range(3)])
        out[str(foot)] = (fi, mi)
    return out, no_free_moment


class MeasuredID:
    """Result of measured_inverse_dynamics: arrays on the IK frames."""

    def __init__(self, **kw):
        self.__dict__.update(kw)


def _foot_frames(model):
    out = {}
    for foot in FEET:
        try:
            out[foot] = model.point(f"heel_{foot}").frame
        except KeyError as e:
            raise InputError(model.source or model.name, f"points.heel_{foot}", "the model's heel contact points", None) from e
    return out


def measured_inverse_dynamics(model, t, q, grf, settings=None, dynamics=None, where="<trial>"):
    """Joint moments and virtual-DOF residuals of a measured motion.

    model: the (subject-scaled) skeleton; t (N,), q (N, n) its joint coordinates (rad, m;
    NaN rows = invalid frames); grf: DataFrame of rule grf (or None: no external forces).
    Returns a MeasuredID with t, q, qd, qdd, tau (N, n) (virtual DOFs included: their
    values are the residuals), forces {foot: F (N, 3)}, cop-free moments {foot: M_O},
    valid (N,) bool (kinematics and forces defined), settings, notes."""
    from predyn.dynamics import Dynamics, ExternalLoad

    s = id_settings(settings)
    t = np.asarray(t, float)
    q = np.asarray(q, float)
    n = model.ndof
    if q.shape != (len(t), n):
        raise InputError(where, "q", f"({len(t)}, {n}) coordinates", q.shape)
    qf, qd, qdd = smooth_and_differentiate(t, q, s["cutoff_hz"], s["min_segment_frames"], where)
    frames = _foot_frames(model)
    dyn = dynamics or Dynamics(model, [ExternalLoad(f"grf_{f}", frames[f]) for f in FEET])
    notes = {}
    N = len(t)
    F = {f: np.zeros((N, 3)) for f in FEET}
    M = {f: np.zeros((N, 3)) for f in FEET}
    force_ok = np.ones(N, bool)
    good = np.isfinite(qf).all(axis=1)
    origins = np.full((N, 3, n), np.nan)
    if good.any():
        fr = dyn.frames.map(int(good.sum()))
        o = np.asarray(fr(qf[good].T)[0]).reshape(3, n, -1, order="F")
        origins[good] = np.moveaxis(o, 2, 0)
    if grf is not None and len(grf):
        w, no_free = foot_wrenches(grf, t, s["force_cutoff_hz"], where)
        if no_free:
            notes["free_moment"] = "absent from the force file: taken as zero"
        unknown = [k for k in w if k not in (*FEET, "both")]
        if unknown:
            raise InputError(where, "grf.foot", "r, l or both", unknown)
        for foot, (fi, mi) in w.items():
            force_ok &= np.isfinite(fi).all(axis=1) & np.isfinite(mi).all(axis=1)
            fi, mi = np.nan_to_num(fi), np.nan_to_num(mi)
            if foot in FEET:
                F[foot] += fi
                M[foot] += mi
                continue
            # both feet on one plate: split by distance from the COP to each ankle (FORMULATION sec. 4)
            pts = {p.name: p for p in model.points}
            ank = {}
            for k in FEET:
                p = pts.get(f"ankle_{k}")
                if p is None:
                    raise InputError(model.source or model.name, f"points.ankle_{k}", "ankle joint centres", None)
                ank[k] = _point_positions(dyn, p, qf)
            with np.errstate(invalid="ignore", divide="ignore"):
                cop_x = np.where(np.abs(fi[:, 1]) > 0, mi[:, 2] / fi[:, 1], np.nan)  # cop on the plate, y ~ 0
                cop_z = np.where(np.abs(fi[:, 1]) > 0, -mi[:, 0] / fi[:, 1], np.nan)
                d = {k: np.hypot(ank[k][:, 0] - cop_x, ank[k][:, 2] - cop_z) for k in FEET}
                share_r = np.where(np.isfinite(d["r"] + d["l"]), d["l"] / (d["r"] + d["l"]), 0.5)
            share = {"r": np.nan_to_num(share_r, nan=0.5), "l": 1.0 - np.nan_to_num(share_r, nan=0.5)}
            for k in FEET:
                F[k] += share[k][:, None] * fi
                M[k] += share[k][:, None] * mi
            notes["both"] = "a plate under both feet split by COP distance to the ankles (FORMULATION sec. 4)"
    else:
        notes["forces"] = "none: no ground reaction applied"
    valid = good & force_ok
    tau = np.full((N, n), np.nan)
    if valid.any():
        k = int(valid.sum())
        fmat = np.zeros((3, 2 * k))
        hmat = np.zeros((3, 2 * k))
        for j, foot in enumerate(FEET):
            p = origins[valid, :, frames[foot]]
            fmat[:, j::2] = F[foot][valid].T
            hmat[:, j::2] = (M[foot][valid] - np.cross(p, F[foot][valid])).T
        fun = dyn.inverse_dynamics.map(k)
        tau[valid] = np.asarray(fun(qf[valid].T, qd[valid].T, qdd[valid].T, fmat, hmat)).T
    return MeasuredID(
        t=t, q=qf, qd=qd, qdd=qdd, tau=tau, forces=F, moments_origin=M, valid=valid, settings=s, notes=notes,
        n_virtual=int(s["n_virtual"]), model=model,
    )


def _point_positions(dyn, point, q):
    """(N, 3) global positions of a model point over q (N, n) (NaN rows stay NaN)."""
    out = np.full((len(q), 3), np.nan)
    ok = np.isfinite(q).all(axis=1)
    if ok.any():
        fr = dyn.frames.map(int(ok.sum()))
        o, r = fr(q[ok].T)
        o = np.asarray(o).reshape(3, dyn.model.ndof, -1, order="F")[:, point.frame, :]
        r = np.asarray(r).reshape(9, dyn.model.ndof, -1, order="F")[:, point.frame, :]
        rot = r.T.reshape(-1, 3, 3).transpose(0, 2, 1)  # column-major 3x3 per frame
        out[ok] = o.T + rot @ np.asarray(point.position, float)
    return out


def plate_load(res, body_mass_kg):
    """(N,) vertical force the plates apply to both feet, in body weights: well below 1 in
    single-support frames means a foot stands off the plates (its reaction is missing, the
    residuals and that leg's moments are not meaningful there)."""
    g = res.model.gravity_magnitude
    fy = sum(res.forces[f][:, 1] for f in FEET)
    return fy / (float(body_mass_kg) * g)


def moments_table(res, body_mass_kg):
    """Long DataFrame (time, dof, tau, tau_per_kg, valid) of the actuated DOFs."""
    import pandas as pd

    names = res.model.dof_names
    nv = res.n_virtual
    frames = []
    for i in range(nv, len(names)):
        frames.append(
            pd.DataFrame(
                {
                    "time": res.t,
                    "dof": names[i],
                    "tau": res.tau[:, i],
                    "tau_per_kg": res.tau[:, i] / float(body_mass_kg),
                    "valid": res.valid,
                    "plate_load_bw": plate_load(res, body_mass_kg),
                }
            )
        )
    return pd.concat(frames, ignore_index=True)


def residuals_table(res, body_mass_kg, height_m, g=None):
    """Long DataFrame (time, dof, residual, unit, residual_normalised, valid) of the virtual DOFs;
    forces normalised by body weight, moments by body weight x height."""
    import pandas as pd

    model = res.model
    g = model.gravity_magnitude if g is None else float(g)
    bw = float(body_mass_kg) * g
    frames = []
    for i in range(res.n_virtual):
        j = model.joints[i]
        scale = bw if not j.revolute else bw * float(height_m)
        frames.append(
            pd.DataFrame(
                {
                    "time": res.t,
                    "dof": j.name,
                    "residual": res.tau[:, i],
                    "unit": "N m" if j.revolute else "N",
                    "residual_normalised": res.tau[:, i] / scale,
                    "valid": res.valid,
                    "plate_load_bw": plate_load(res, body_mass_kg),
                }
            )
        )
    return pd.concat(frames, ignore_index=True)


def residual_summary(res, body_mass_kg, height_m):
    """{dof: {rms, max_abs, rms_normalised}} over the valid frames (for logs/metadata)."""
    tab = residuals_table(res, body_mass_kg, height_m)
    tab = tab[tab["valid"]]
    out = {}
    for d, g in tab.groupby("dof", sort=False):
        r = g["residual"].to_numpy(float)
        rn = g["residual_normalised"].to_numpy(float)
        out[d] = {
            "rms": float(np.sqrt(np.mean(r**2))) if len(r) else float("nan"),
            "max_abs": float(np.max(np.abs(r))) if len(r) else float("nan"),
            "rms_normalised": float(np.sqrt(np.mean(rn**2))) if len(rn) else float("nan"),
            "unit": str(g["unit"].iloc[0]) if len(g) else "",
        }
    return out


# -- the rule's entry point --------------------------------------------------------------------
def _q_matrix(joints, dof_names, where):
    """(t, q (N, n)) from a long joints table; rows whose `valid` is False become NaN."""
    j = joints
    if "valid" in j.columns:
        j = j.assign(q=j["q"].where(j["valid"].astype(bool)))
    wide = j.pivot(index="time", columns="dof", values="q")
    missing = [d for d in dof_names if d not in wide.columns]
    if missing:
        raise InputError(where, "dof", f"every DOF of the model ({len(dof_names)})", missing[:3])
    return wide.index.to_numpy(float), wide[dof_names].to_numpy(float)


def run(spec, joints, grf, model, settings=None, where="<joints.parquet>", log=None):
    """Inverse dynamics of one trial for rule inverse_dynamics.

    spec: the trial's config entry (subject mass/height); joints: joints.parquet of rule ik;
    grf: grf.parquet of rule grf (None: none); model: the subject model of rule ik.
    Returns {result, moments, residuals, summary, metadata, body_mass_kg, height_m}."""
    import sys

    log = sys.stderr if log is None else log
    subj = spec.get("subject") or {}
    mass = float(subj.get("mass_kg", model.total_mass))
    height = float(subj.get("height_m", 1.75))
    t, q = _q_matrix(joints, model.dof_names, where)
    res = measured_inverse_dynamics(model, t, q, grf, settings, where=where)
    summary = residual_summary(res, mass, height)
    name = spec.get("name", "?")
    load = plate_load(res, mass)
    light = res.valid & (load < 0.8)
    if light.any():
        print(
            f"[inverse_dynamics {name}] {int(light.sum())} valid frames with the plates carrying < 0.8 body weight "
            "(a foot off the plates: residuals and that leg's moments not meaningful there; column plate_load_bw)",
            file=log,
        )
    print(
        f"[inverse_dynamics {name}] {int(res.valid.sum())}/{len(t)} frames with kinematics and forces; "
        f"filter: {filter_description(res.settings)}",
        file=log,
    )
    for d, v in summary.items():
        print(
            f"[inverse_dynamics {name}] residual {d}: RMS {v['rms']:.2f} {v['unit']} "
            f"({v['rms_normalised']:.4f} normalised), max |.| {v['max_abs']:.2f} {v['unit']}",
            file=log,
        )
    meta = {
        "trial": name,
        "model": model.name,
        "model_digest": model.digest,
        "filter": filter_description(res.settings),
        "inverse_dynamics_settings": res.settings,
        "body_mass_kg": mass,
        "height_m": height,
        "model_mass_kg": float(model.total_mass),
        "sign_convention": "generalized force of each DOF of the model: positive drives q positive "
        "(anatomical positive direction of the model's DOFs, e.g. flexion/dorsiflexion moment positive)",
        "load_application": "each foot's plate wrench on the model's rear-foot frame (frame of point heel_<foot>), "
        "F at the measured COP plus the free moment",
        "notes": res.notes,
        "residual_summary": summary,
    }
    return {
        "result": res,
        "moments": moments_table(res, mass),
        "residuals": residuals_table(res, mass, height),
        "summary": summary,
        "metadata": meta,
        "body_mass_kg": mass,
        "height_m": height,
    }


def moments_figure(res, body_mass_kg, title=""):
    """Hip, knee, ankle flexion moments (N m/kg) of both legs and the normalised residuals."""
    from matplotlib.figure import Figure

    names = res.model.dof_names
    dofs = [("hip_flexion", "hip flexion"), ("knee_flexion", "knee flexion"), ("ankle_dorsiflexion", "ankle dorsiflexion")]
    fig = Figure(figsize=(11, 6.5), layout="constrained")
    axes = fig.subplots(2, 2).ravel()
    for ax, (d, label) in zip(axes[:3], dofs):
        for side, ls in (("r", "-"), ("l", "--")):
            n = f"{d}_{side}"
            if n in names:
                ax.plot(res.t, res.tau[:, names.index(n)] / body_mass_kg, ls, lw=1, label=side)
        ax.set_title(f"{label} moment", fontsize=9)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("N m/kg")
        ax.legend(fontsize=7, loc="upper right")
    ax = axes[3]
    g = res.model.gravity_magnitude
    for i in range(res.n_virtual):
        j = res.model.joints[i]
        ax.plot(res.t, res.tau[:, i] / (body_mass_kg * g), lw=1, label=f"{j.name} ({'N m/N' if j.revolute else 'N/N'})")
    ax.set_title("virtual-DOF residuals / body weight", fontsize=9)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("body weights (m for moments)")
    ax.legend(fontsize=6, loc="upper right")
    fig.suptitle(title or "inverse dynamics")
    return fig
