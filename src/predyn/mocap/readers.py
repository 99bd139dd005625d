"""Motion-capture readers: C3D (ezc3d), OpenSim TRC and MOT/STO, headerless force CSVs.

Everything a reader returns is SI (m, s, N, N m) and expressed in predyn's global frame
(X forward, Y up, Z right; FORMULATION sec. 1) through an axis mapping given by config:

    axes: [x, z, -y]   # predyn X = lab x, predyn Y = lab z, predyn Z = -lab y

(`axes_matrix`); the identity [x, y, z] is OpenSim's own convention. The mapping must be a
proper rotation (determinant +1), or the reader stops with an InputError.

Gaps are NaN: C3D points with a negative residual (ezc3d already returns them as NaN) or
with all three coordinates exactly zero (what some software writes for a missing marker);
TRC and MOT empty fields. A marker with no valid sample at all, a truncated or corrupt
file, and units that contradict the size of a human body (a file declaring mm whose
numbers are metres, or the reverse) are InputErrors naming the file and the marker or
field. Readers never write anything.

Force plates
------------
`Plate` holds one force platform (or one force set of an OpenSim GRF file) sampled at its
own rate: the force the ground/plate exerts on the subject (vertical component positive
upward), the centre of pressure on the plate surface and the free moment about the COP
(the residual torque of the wrench reduced at the COP; for a level plate only its vertical
component is nonzero), all in the predyn frame. The C3D reader computes type-2 (six
channels Fx Fy Fz Mx My Mz) and type-4 (the same through FORCE_PLATFORM:CAL_MATRIX)
plates itself from the analog channels, after subtracting the baseline of the analog
frames named by FORCE_PLATFORM:ZERO (first, last 3-D frame, 1-based; [0, 0] = none),
with the plate frame from CORNERS (x = c1 - c2, y = c1 - c4, z = x cross y, as ezc3d) and
the moment transferred to the plate's top centre by M_c = M + F x ORIGIN (ORIGIN with
non-positive z, flipped if given positive, as ezc3d). Types 1 and 3 are taken from
ezc3d's own computation (no baseline correction).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from predyn.errors import InputError

__all__ = [
    "Plate",
    "Trial",
    "MotTable",
    "axes_matrix",
    "read_c3d",
    "read_trc",
    "read_mot",
    "read_grf_mot",
    "read_ik_mot",
    "read_force_csv",
    "read_markers",
    "read_forces",
    "read_external_loads_xml",
    "read_qik_csv",
    "marker_span",
    "plate_frame",
    "LENGTH_UNITS",
    "PLAUSIBLE_SPAN_M",
]

LENGTH_UNITS = {"mm": 1e-3, "millimeter": 1e-3, "millimeters": 1e-3, "cm": 1e-2, "m": 1.0, "meter": 1.0, "meters": 1.0}
FORCE_UNITS = {"n": 1.0, "nt": 1.0, "newton": 1.0, "newtons": 1.0}
MOMENT_UNITS = {"nmm": 1e-3, "ntmm": 1e-3, "n.mm": 1e-3, "n*mm": 1e-3, "nm": 1.0, "ntm": 1.0, "n.m": 1.0, "n*m": 1.0}
# Plausible extent of a marker cloud on a human (median over frames of the diagonal of the
# bounding box of the valid markers), m. A file whose declared unit gives a size outside
# this range has the wrong unit (mm read as m gives ~1000 m, m read as mm ~0.002 m).
PLAUSIBLE_SPAN_M = (0.1, 4.0)


# -- data classes -------------------------------------------------------------------------


@dataclass(frozen=True)
class Plate:
    """One force platform / force set. Arrays are (M,) or (M, 3), predyn frame, SI.

    force: N, on the subject (vertical = Y component, positive up); cop: m (NaN where the
    vertical force is zero); moment: free moment about the COP, N m (NaN if the file has
    none); corners: (4, 3) m or None; source: what the numbers were computed from.
    """

    name: str
    time: np.ndarray
    rate_hz: float
    force: np.ndarray
    cop: np.ndarray
    moment: np.ndarray
    corners: np.ndarray | None = None
    source: str = ""

    @property
    def n_samples(self):
        return len(self.time)

    def shifted(self, dt):
        """The same plate with time + dt (aligning a force file's clock with the markers')."""
        return replace(self, time=self.time + float(dt))


@dataclass(frozen=True)
class Trial:
    """Markers of one trial in the predyn frame (m), with force plates if the file has them.

    time: (N,) s; markers: {name: (N, 3) m} in file order; rate_hz: marker frame rate;
    units_source: the unit the file declared (before conversion to m); axes: the mapping
    applied (predyn axis i = axes[i] of the lab); plates: list of Plate; path: the file;
    metadata: what else the file says (events, subject mass/height, first frame, ...).
    """

    path: str
    time: np.ndarray
    markers: dict
    rate_hz: float
    units_source: str
    axes: tuple = ("x", "y", "z")
    plates: list = field(default_factory=list)
    metadata: dict = field(default_factory=dict)
    name: str = ""

    @property
    def n_frames(self):
        return len(self.time)

    @property
    def marker_names(self):
        return list(self.markers)

    def marker_array(self, names=None):
        """(N, k, 3) array of the markers `names` (default: all, file order)."""
        names = self.marker_names if names is None else list(names)
        missing = [n for n in names if n not in self.markers]
        if missing:
            raise InputError(self.path, f"marker '{missing[0]}'", "a marker present in the file", f"absent (missing: {missing})")
        return np.stack([self.markers[n] for n in names], axis=1)

    def with_markers(self, markers):
        return replace(self, markers=dict(markers))

    def with_plates(self, plates):
        return replace(self, plates=list(plates))

    def window(self, t0, t1):
        """Frames with t0 <= time <= t1 (plates cut to the same interval)."""
        sel = (self.time >= t0 - 1e-9) & (self.time <= t1 + 1e-9)
        plates = []
        for p in self.plates:
            ps = (p.time >= t0 - 1e-9) & (p.time <= t1 + 1e-9)
            plates.append(replace(p, time=p.time[ps], force=p.force[ps], cop=p.cop[ps], moment=p.moment[ps]))
        return replace(self, time=self.time[sel], markers={k: v[sel] for k, v in self.markers.items()}, plates=plates)


@dataclass(frozen=True)
class MotTable:
    """An OpenSim .mot/.sto file: header key=values, the inDegrees flag, a DataFrame."""

    path: str
    name: str
    header: dict
    in_degrees: bool
    data: object  # pandas DataFrame (time first)

    @property
    def columns(self):
        return list(self.data.columns)


# -- axes -----------------------------------------------------------------------------------

_AXIS_RE = re.compile(r"^\s*([+-]?)\s*([xyzXYZ])\s*$")


def axes_matrix(axes, file="<config>", field_name="axes"):
    """Rotation R (3x3) with p_predyn = R @ p_lab for a mapping like ['x', 'z', '-y'].

    Entry i names the lab axis (with sign) that becomes predyn axis i (X forward, Y up,
    Z right). InputError unless three entries of the form [+-]x|y|z forming a proper
    rotation (each lab axis once, determinant +1).
    """
    if axes is None:
        return np.eye(3)
    if isinstance(axes, str):
        axes = [a for a in re.split(r"[\s,]+", axes.strip("[] ")) if a]
    axes = list(axes)
    if len(axes) != 3:
        raise InputError(file, field_name, "three lab axes such as [x, z, -y] (predyn X, Y, Z)", axes)
    rot = np.zeros((3, 3))
    for i, a in enumerate(axes):
        m = _AXIS_RE.match(str(a))
        if not m:
            raise InputError(file, f"{field_name}.{i}", "one of x, y, z with an optional sign (e.g. -y)", a)
        rot[i, "xyz".index(m.group(2).lower())] = -1.0 if m.group(1) == "-" else 1.0
    det = np.linalg.det(rot)
    if abs(abs(det) - 1.0) > 1e-9:
        raise InputError(file, field_name, "each lab axis used exactly once (a rotation)", axes)
    if det < 0:
        raise InputError(
            file, field_name, "a proper rotation (determinant +1; flip the sign of one axis for a right-handed frame)", axes
        )
    return rot


def _axes_tuple(axes):
    if axes is None:
        return ("x", "y", "z")
    if isinstance(axes, str):
        axes = [a for a in re.split(r"[\s,]+", axes.strip("[] ")) if a]
    return tuple(str(a).strip() for a in axes)


def _rotate(arr, rot):
    """(..., 3) lab -> predyn."""
    return np.asarray(arr, float) @ rot.T


# -- common checks --------------------------------------------------------------------------


def _length_factor(unit, file, field_name):
    key = str(unit).strip().lower()
    if key not in LENGTH_UNITS:
        raise InputError(file, field_name, f"a length unit ({', '.join(sorted(set(LENGTH_UNITS)))})", unit)
    return LENGTH_UNITS[key]


def marker_span(markers):
    """(span_m, (marker_a, marker_b)): median over frames of the bounding-box diagonal of the
    valid markers, and the two markers farthest apart in the frame closest to that median."""
    names = list(markers)
    if len(names) < 2:
        return float("nan"), ()
    arr = np.stack([markers[n] for n in names], axis=1)  # (N, k, 3)
    valid = ~np.isnan(arr).any(axis=2)
    good = valid.sum(axis=1) >= 2
    if not good.any():
        return float("nan"), ()
    with np.errstate(invalid="ignore"):
        lo = np.nanmin(np.where(valid[..., None], arr, np.nan)[good], axis=1)
        hi = np.nanmax(np.where(valid[..., None], arr, np.nan)[good], axis=1)
    diag = np.linalg.norm(hi - lo, axis=1)
    span = float(np.median(diag))
    frame = np.flatnonzero(good)[int(np.argmin(np.abs(diag - span)))]
    pts = arr[frame]
    idx = np.flatnonzero(valid[frame])
    d = np.linalg.norm(pts[idx, None, :] - pts[None, idx, :], axis=2)
    a, b = np.unravel_index(int(np.argmax(d)), d.shape)
    return span, (names[idx[a]], names[idx[b]])


def _check_markers(markers, file, declared_unit, unit_field, allow_empty=False, span_range=PLAUSIBLE_SPAN_M):
    """NaN-only markers and the unit plausibility check; InputError naming file and marker."""
    if not allow_empty:
        for name, xyz in markers.items():
            if np.isnan(xyz).all():
                raise InputError(file, f"marker '{name}'", "at least one valid (non-NaN) sample", "NaN in every frame")
    usable = {k: v for k, v in markers.items() if not np.isnan(v).all()}
    span, pair = marker_span(usable)
    if np.isfinite(span) and span_range is not None:
        lo, hi = span_range
        if not lo <= span <= hi:
            guess = " (the numbers look like metres)" if span < lo else " (the numbers look like millimetres)"
            raise InputError(
                file,
                f"{unit_field} (markers '{pair[0]}'-'{pair[1]}')",
                f"a unit giving a body-sized marker cloud ({lo}-{hi} m across) with the declared unit "
                f"'{declared_unit}'{guess}; override with units: in the trial config if the file is wrong",
                f"{span:.4g} m across",
            )


def _need_file(path):
    p = Path(path)
    if not p.is_file():
        raise InputError(path, "<file>", "an existing file", "missing")
    return p


def _regular_time(time, rate, path, field_name):
    """(time, rate, rounded): a uniform clock t0 + k / rate when the file's time column
    agrees with it to within a quarter sample (files print times rounded, e.g. 0.017 for
    1/60 s); rate None = estimate it from the span. InputError if the clock is not uniform."""
    time = np.asarray(time, float)
    n = len(time)
    if n < 2:
        return time, float(rate) if rate else float("nan"), False
    if rate is None:
        rate = float(f"{(n - 1) / (time[-1] - time[0]):.9g}")
    uniform = time[0] + np.arange(n) / rate
    dev = float(np.max(np.abs(time - uniform)))
    if dev > 0.25 / rate:
        raise InputError(path, field_name, f"a uniform clock at {rate:.6g} Hz matching the time column",
                         f"times off by up to {dev:.4g} s")
    return uniform, float(rate), dev > 1e-9


def _gaps_as_nan(xyz):
    """Exactly-zero triplets -> NaN (C3D/TRC writers' missing-marker convention)."""
    xyz = np.array(xyz, float)
    zero = np.all(xyz == 0.0, axis=-1)
    xyz[zero] = np.nan
    return xyz


# -- C3D ------------------------------------------------------------------------------------


def _param(c3d, group, name, default=None):
    try:
        return c3d["parameters"][group][name]["value"]
    except KeyError:
        return default


def _c3d_strings(values):
    return [str(v).strip() for v in (values or [])]


def _c3d_raw_header(path):
    """Frame range, point/analog counts, scale and data start from the file's own 512-byte
    header (ezc3d rewrites its header and POINT:FRAMES to what it managed to read)."""
    import struct

    with open(path, "rb") as fh:
        head = fh.read(512)
        if len(head) < 512:
            return None
        pblock = head[0]
        fh.seek(max(pblock - 1, 0) * 512)
        phead = fh.read(4)
    proc = phead[3] - 83 if len(phead) == 4 else 1
    end = ">" if proc == 3 else "<"  # 1 Intel, 2 DEC (little-endian words), 3 MIPS
    n_points, n_analog, first, last = struct.unpack(end + "4H", head[2:10])
    if proc == 2:  # VAX F-float: the sign is the top bit of the first 16-bit word
        scale = -1.0 if head[13] & 0x80 else 1.0
    else:
        scale = struct.unpack(end + "f", head[12:16])[0]
    data_start = struct.unpack(end + "H", head[16:18])[0]
    return {"n_points": n_points, "n_analog": n_analog, "first": first, "last": last, "scale": scale,
            "data_start": data_start}


def _c3d_check_size(c3d, path):
    """The file holds every frame its header announces (ezc3d reads truncated files
    silently, returning fewer frames)."""
    raw = _c3d_raw_header(path)
    got = int(c3d["data"]["points"].shape[2]) if int(c3d["header"]["points"]["size"]) else None
    if raw is None:
        raise InputError(path, "<header>", "a 512-byte C3D header", "a truncated file")
    if raw["last"] == 65535 or raw["last"] < raw["first"]:  # long files keep the count elsewhere
        return got if got is not None else int(c3d["header"]["points"]["last_frame"]) + 1
    n_frames = raw["last"] - raw["first"] + 1
    word = 4 if raw["scale"] < 0 else 2
    need = (raw["data_start"] - 1) * 512 + n_frames * (4 * raw["n_points"] + raw["n_analog"]) * word
    have = os.path.getsize(path)
    if have < need:
        raise InputError(
            path, "<data>", f"{n_frames} frames of {raw['n_points']} points and {raw['n_analog']} analog samples per frame"
            f" ({need} bytes)", f"a truncated file of {have} bytes",
        )
    if got is not None and got != n_frames:
        raise InputError(path, "POINT:FRAMES", f"{n_frames} frames in the data section", f"{got} (truncated or corrupt)")
    return n_frames


def read_c3d(path, axes=None, units=None, baseline=True, allow_empty_markers=False, span_range=PLAUSIBLE_SPAN_M,
             markers=None):
    """Read a C3D file into a Trial (markers in m, predyn frame; plates if present).

    axes: lab -> predyn mapping (`axes_matrix`); units: override POINT:UNITS (for files
    that declare the wrong unit); baseline: subtract the FORCE_PLATFORM:ZERO baseline;
    markers: only these labels (default: all POINT:USED labels).
    """
    import ezc3d

    path = str(path)
    _need_file(path)
    rot = axes_matrix(axes, file=path)
    try:
        c3d = ezc3d.c3d(path)
    except Exception as exc:  # ezc3d raises OSError/RuntimeError/IndexError for bad files
        raise InputError(path, "<file>", "a readable C3D file", f"{type(exc).__name__}: {exc}") from exc
    n_frames = _c3d_check_size(c3d, path)
    rate = float(np.ravel(_param(c3d, "POINT", "RATE", [c3d["header"]["points"]["frame_rate"]]))[0])
    if not rate > 0:
        raise InputError(path, "POINT:RATE", "a positive frame rate", rate)
    n_used = int(c3d["header"]["points"]["size"])
    labels = _c3d_strings(_param(c3d, "POINT", "LABELS", []))
    for extra in ("LABELS2", "LABELS3", "LABELS4"):
        labels += _c3d_strings(_param(c3d, "POINT", extra, []))
    labels = labels[:n_used]
    if len(labels) < n_used:
        raise InputError(path, "POINT:LABELS", f"{n_used} labels (POINT:USED)", len(labels))
    for k, lab in enumerate(labels):
        if not lab:
            raise InputError(path, f"POINT:LABELS[{k}]", "a non-empty marker label", lab)
        if labels.index(lab) != k:
            raise InputError(path, f"POINT:LABELS[{k}]", "unique marker labels", lab)
    declared = (_c3d_strings(_param(c3d, "POINT", "UNITS", [])) or [""])[0]
    unit = units if units is not None else declared
    if not unit:
        raise InputError(path, "POINT:UNITS", "a length unit (mm or m); give units: in the trial config", "missing")
    factor = _length_factor(unit, path, "POINT:UNITS" if units is None else "units (override)")
    pts = np.asarray(c3d["data"]["points"], float)  # (4, n, N)
    resid = np.asarray(c3d["data"]["meta_points"]["residuals"], float)[0]  # (n, N)
    wanted = labels if markers is None else list(markers)
    out = {}
    for name in wanted:
        if name not in labels:
            raise InputError(path, f"marker '{name}'", "a marker label in POINT:LABELS", "absent")
        k = labels.index(name)
        xyz = pts[:3, k, :].T.copy()
        xyz[resid[k] < 0] = np.nan
        xyz = _gaps_as_nan(xyz) * factor
        out[name] = _rotate(xyz, rot)
    _check_markers(out, path, unit, "POINT:UNITS" if units is None else "units (override)", allow_empty_markers, span_range)
    time = np.arange(n_frames) / rate
    meta = {
        "format": "c3d",
        "first_frame": int(c3d["header"]["points"]["first_frame"]),
        "events": _c3d_events(c3d),
        "analog_rate_hz": float(c3d["header"]["analogs"]["frame_rate"]),
    }
    meta.update(_c3d_subject(c3d))
    plates = _c3d_plates(c3d, path, rot, factor, rate, baseline)
    return Trial(path=path, time=time, markers=out, rate_hz=rate, units_source=str(unit), axes=_axes_tuple(axes),
                 plates=plates, metadata=meta)


def _c3d_events(c3d):
    ev = c3d["header"].get("events", {})
    out = []
    for t, lab in zip(ev.get("events_time", ()), ev.get("events_label", ())):
        if str(lab).strip():
            out.append({"label": str(lab).strip(), "time": float(t), "source": "header"})
    times = _param(c3d, "EVENT", "TIMES")
    labels = _c3d_strings(_param(c3d, "EVENT", "LABELS", []))
    contexts = _c3d_strings(_param(c3d, "EVENT", "CONTEXTS", []))
    if times is not None and len(labels):
        t = np.asarray(times, float).reshape(2, -1) if np.size(times) else np.zeros((2, 0))
        for k, lab in enumerate(labels):
            if k < t.shape[1]:
                out.append({"label": lab, "context": contexts[k] if k < len(contexts) else "",
                            "time": float(t[0, k] * 60.0 + t[1, k]), "source": "EVENT"})
    return out


def _c3d_subject(c3d):
    """Subject mass/height as the file states them (values and declared units, unconverted)."""
    out = {}
    grp = c3d["parameters"].get("SUBJECT") or c3d["parameters"].get("SUBJECTS")
    if not grp:
        return out
    for key in ("WEIGHT", "MASS", "HEIGHT"):
        if key in grp:
            v = grp[key]["value"]
            if np.size(v):
                out[f"subject_{key.lower()}"] = float(np.ravel(v)[0])
                out[f"subject_{key.lower()}_description"] = str(grp[key].get("description", "")).strip()
    return out


def _analog_unit(units, ch, table, path, kind):
    u = units[ch] if ch < len(units) else ""
    key = re.sub(r"[\s]", "", str(u)).lower()
    if key not in table:
        raise InputError(path, f"ANALOG:UNITS[{ch}]", f"a {kind} unit ({', '.join(sorted(table))})", u)
    return table[key]


def _platform_unit(unit, table, path, k, kind):
    """Scale factor of a type-1/3 plate's force/moment unit (as ezc3d reports it)."""
    key = re.sub(r"[\s]", "", str(unit)).lower()
    if key not in table:
        raise InputError(path, f"FORCE_PLATFORM[{k}] {kind} unit (ANALOG:UNITS)",
                         f"a {kind} unit ({', '.join(sorted(table))})", unit)
    return table[key]


def _c3d_plates(c3d, path, rot, length_factor, rate, baseline):
    n_pf = _param(c3d, "FORCE_PLATFORM", "USED", [0])
    n_pf = int(np.ravel(n_pf)[0]) if np.size(n_pf) else 0
    if n_pf == 0:
        return []
    types = np.ravel(_param(c3d, "FORCE_PLATFORM", "TYPE", [])).astype(int)
    corners = np.asarray(_param(c3d, "FORCE_PLATFORM", "CORNERS", np.zeros((3, 4, 0))), float)
    origins = np.asarray(_param(c3d, "FORCE_PLATFORM", "ORIGIN", np.zeros((3, 0))), float)
    channels = np.asarray(_param(c3d, "FORCE_PLATFORM", "CHANNEL", np.zeros((6, 0))), int)
    zero = np.ravel(_param(c3d, "FORCE_PLATFORM", "ZERO", [0, 0])).astype(int)
    cal = np.asarray(_param(c3d, "FORCE_PLATFORM", "CAL_MATRIX", np.zeros(0)), float)
    for what, arr, need in (("TYPE", types, n_pf), ("CORNERS", corners, n_pf), ("ORIGIN", origins, n_pf),
                            ("CHANNEL", channels, n_pf)):
        have = arr.shape[-1] if arr.ndim else 0
        if have < need:
            raise InputError(path, f"FORCE_PLATFORM:{what}", f"entries for {need} plates (FORCE_PLATFORM:USED)", have)
    analogs = np.asarray(c3d["data"]["analogs"], float)[0]  # (n_ch, N*ratio)
    an_rate = float(c3d["header"]["analogs"]["frame_rate"])
    an_units = _c3d_strings(_param(c3d, "ANALOG", "UNITS", []))
    ratio = int(round(an_rate / rate)) if an_rate else 0
    n_an = analogs.shape[1]
    t_an = np.arange(n_an) / an_rate if an_rate else np.zeros(0)
    ezc3d_plates = None
    plates = []
    for k in range(n_pf):
        typ = int(types[k])
        c = corners[:, :, k].T * length_factor  # (4, 3) lab, m
        name = f"plate{k + 1}"
        if typ in (2, 4):
            ch = channels[:6, k] - 1
            if ch.min() < 0 or ch.max() >= analogs.shape[0]:
                raise InputError(path, f"FORCE_PLATFORM:CHANNEL[:, {k}]", f"analog channels 1..{analogs.shape[0]}",
                                 channels[:6, k].tolist())
            raw = analogs[ch].T.copy()  # (M, 6)
            if baseline and zero.size >= 2 and zero[0] > 0:
                a = max(0, (zero[0] - 1) * ratio)
                b = min(n_an, zero[1] * ratio)
                if b > a:
                    raw -= raw[a:b].mean(axis=0)
            if typ == 4:
                if cal.ndim != 3 or cal.shape[2] <= k:
                    raise InputError(path, "FORCE_PLATFORM:CAL_MATRIX", f"a 6x6 matrix for plate {k + 1} (type 4)",
                                     cal.shape)
                raw = raw @ cal[:6, :6, k].T
            f_fac = np.array([_analog_unit(an_units, int(i), FORCE_UNITS, path, "force") for i in ch[:3]])
            m_fac = np.array([_analog_unit(an_units, int(i), MOMENT_UNITS, path, "moment") for i in ch[3:]])
            f_p = raw[:, :3] * f_fac
            m_p = raw[:, 3:] * m_fac
            origin = origins[:3, k] * length_factor
            if origin[2] > 0:
                origin = -origin
            force, cop, free = _plate_wrench(c, f_p, m_p, origin)
            source = f"C3D type-{typ} channels {', '.join(str(int(i) + 1) for i in ch)}" + (
                f", baseline frames {zero[0]}-{zero[1]}" if baseline and zero.size >= 2 and zero[0] > 0 else "")
        elif typ in (1, 3):
            if ezc3d_plates is None:
                import ezc3d

                try:
                    ezc3d_plates = ezc3d.c3d(path, extract_forceplat_data=True)["data"]["platform"]
                except Exception as exc:
                    raise InputError(path, "FORCE_PLATFORM", "plates ezc3d can compute", str(exc)) from exc
            pf = ezc3d_plates[k]
            f_fac = _platform_unit(pf["unit_force"], FORCE_UNITS, path, k, "force")
            m_fac = _platform_unit(pf["unit_moment"], MOMENT_UNITS, path, k, "moment")
            force = pf["force"].T * f_fac
            free = pf["Tz"].T * m_fac
            cop = pf["center_of_pressure"].T * _length_factor(pf["unit_position"] or "mm", path, "POINT:UNITS")
            source = f"C3D type-{typ} (ezc3d, no baseline correction)"
        else:
            raise InputError(path, f"FORCE_PLATFORM:TYPE[{k}]", "a supported plate type (1, 2, 3, 4)", typ)
        plates.append(Plate(name=name, time=t_an.copy(), rate_hz=an_rate, force=_rotate(force, rot),
                            cop=_rotate(cop, rot), moment=_rotate(free, rot), corners=_rotate(c, rot), source=source))
    return plates


def plate_frame(corners):
    """(R, centre): plate axes as columns in the lab (x = c1 - c2, y = c1 - c4, z = x cross y)
    and the mean of the corners."""
    c = np.asarray(corners, float)
    x = c[0] - c[1]
    y = c[0] - c[3]
    z = np.cross(x, y)
    y = np.cross(z, x)
    r = np.column_stack([x / np.linalg.norm(x), y / np.linalg.norm(y), z / np.linalg.norm(z)])
    return r, c.mean(axis=0)


def _plate_wrench(corners, f_p, m_p, origin):
    """Plate-frame force/moment at the transducer -> lab force, COP, free moment."""
    r, centre = plate_frame(corners)
    m_c = m_p + np.cross(f_p, origin)  # moment about the top-surface centre
    fz = f_p[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        cop_p = np.column_stack([-m_c[:, 1] / fz, m_c[:, 0] / fz, np.zeros_like(fz)])
    cop_p[fz == 0] = np.nan
    free_p = m_c - np.cross(cop_p, f_p)
    return f_p @ r.T, cop_p @ r.T + centre, free_p @ r.T


# -- TRC ------------------------------------------------------------------------------------


def read_trc(path, axes=None, units=None, allow_empty_markers=False, span_range=PLAUSIBLE_SPAN_M, markers=None):
    """Read an OpenSim TRC marker file into a Trial (m, predyn frame).

    Header: line 2 keys and line 3 values (DataRate, NumFrames, NumMarkers, Units, ...),
    line 4 `Frame# Time name ...`, line 5 `X1 Y1 Z1 ...`; then (after an optional blank
    line) one tab-separated row per frame, empty fields = gaps.
    """
    path = str(path)
    _need_file(path)
    rot = axes_matrix(axes, file=path)
    try:
        with open(path, encoding="utf-8", errors="replace") as fh:
            whole = fh.read()
    except OSError as exc:
        raise InputError(path, "<file>", f"a readable file ({exc.strerror})") from exc
    lines = whole.splitlines()
    # the line a file cut short ends in (no line break after it): never padded as a gap
    cut_line = len(lines) if lines and not whole.endswith(("\n", "\r")) else None
    if len(lines) < 5 or not lines[0].startswith("PathFileType"):
        raise InputError(path, "line 1", "a TRC header starting with 'PathFileType'", lines[0][:40] if lines else "empty")
    keys = lines[1].split()
    vals = lines[2].split()
    if len(vals) < len(keys):
        raise InputError(path, "line 3", f"{len(keys)} header values for {keys}", vals)
    hdr = dict(zip(keys, vals))
    for k in ("DataRate", "NumFrames", "NumMarkers", "Units"):
        if k not in hdr:
            raise InputError(path, k, "a TRC header field", "missing")
    try:
        rate = float(hdr["DataRate"])
        n_frames = int(float(hdr["NumFrames"]))
        n_markers = int(float(hdr["NumMarkers"]))
    except ValueError as exc:
        raise InputError(path, "line 3", "numeric DataRate, NumFrames, NumMarkers", vals) from exc
    if not rate > 0:
        raise InputError(path, "DataRate", "a positive rate", hdr["DataRate"])
    names_line = lines[3].split("\t")
    if len(names_line) < 2 or names_line[0].strip() != "Frame#":
        raise InputError(path, "line 4", "'Frame#<tab>Time<tab>marker names'", lines[3][:40])
    names = [n.strip() for n in names_line[2:] if n.strip()]
    if len(names) != n_markers:
        raise InputError(path, "NumMarkers", f"{n_markers} marker names on line 4", len(names))
    for k, n in enumerate(names):
        if names.index(n) != k:
            raise InputError(path, f"marker '{n}'", "unique marker names", "duplicated")
    declared = hdr["Units"]
    unit = units if units is not None else declared
    factor = _length_factor(unit, path, "Units" if units is None else "units (override)")
    ncol = 2 + 3 * n_markers
    rows = []
    for ln, text in enumerate(lines[5:], start=6):
        if not text.strip():
            continue
        fields = text.rstrip("\r\n").split("\t")
        while len(fields) > ncol and not fields[-1].strip():
            fields.pop()
        if len(fields) < ncol:
            # writers may drop the empty fields of trailing gaps: pad (Frame# and Time must be
            # there, and whole markers); a last line without its line break is a file cut
            # short in the middle of a frame, not a gap
            if len(fields) < 2:
                raise InputError(path, f"line {ln}", f"{ncol} tab-separated fields", len(fields))
            if ln == cut_line:
                raise InputError(path, f"line {ln}", f"a complete last frame of {ncol} fields (Frame#, Time, X Y Z of "
                                 f"{n_markers} markers); the file ends in the middle of this line", f"{len(fields)} fields")
            if (len(fields) - 2) % 3:
                raise InputError(path, f"line {ln}", f"{ncol} tab-separated fields, or whole X Y Z triplets before trailing gaps",
                                 f"{len(fields)} fields (a marker cut after {(len(fields) - 2) % 3} of its coordinates)")
            fields = fields + [""] * (ncol - len(fields))
        if len(fields) > ncol:
            raise InputError(path, f"line {ln}", f"{ncol} tab-separated fields (NumMarkers={n_markers})", len(fields))
        try:
            rows.append([float(f) if f.strip() else np.nan for f in fields])
        except ValueError as exc:
            raise InputError(path, f"line {ln}", "numbers (empty field = gap)", text[:60]) from exc
    if len(rows) != n_frames:
        raise InputError(path, "NumFrames", f"{n_frames} data rows", f"{len(rows)} (truncated or padded file)")
    data = np.asarray(rows, float).reshape(n_frames, ncol)
    time = data[:, 1]
    if np.isnan(time).any() or (n_frames > 1 and np.any(np.diff(time) <= 0)):
        raise InputError(path, "Time", "increasing times in every row", "missing or non-increasing")
    time, _, rounded = _regular_time(time, rate, path, "DataRate")
    out = {}
    wanted = names if markers is None else list(markers)
    for name in wanted:
        if name not in names:
            raise InputError(path, f"marker '{name}'", "a marker named on line 4", "absent")
        k = names.index(name)
        xyz = _gaps_as_nan(data[:, 2 + 3 * k: 5 + 3 * k]) * factor
        out[name] = _rotate(xyz, rot)
    _check_markers(out, path, unit, "Units" if units is None else "units (override)", allow_empty_markers, span_range)
    meta = {"format": "trc", "header": hdr, "first_frame": int(data[0, 0]) if np.isfinite(data[0, 0]) else 1,
            "time_column_rounded": rounded}
    return Trial(path=path, time=time.copy(), markers=out, rate_hz=rate, units_source=str(unit), axes=_axes_tuple(axes),
                 metadata=meta)


# -- MOT / STO ------------------------------------------------------------------------------


def read_mot(path):
    """Read an OpenSim .mot/.sto table: (name, header key=values, inDegrees, DataFrame).

    The header ends at a line `endheader`; the next line names the columns; then
    whitespace-separated numbers. nRows/nColumns, when given, must match the table.
    """
    import pandas as pd

    path = str(path)
    _need_file(path)
    try:
        with open(path, encoding="utf-8", errors="replace") as fh:
            lines = fh.read().splitlines()
    except OSError as exc:
        raise InputError(path, "<file>", f"a readable file ({exc.strerror})") from exc
    end = next((i for i, s in enumerate(lines) if s.strip().lower() == "endheader"), None)
    if end is None:
        raise InputError(path, "endheader", "an OpenSim header ending with a line 'endheader'", "missing")
    header = {}
    name = lines[0].strip() if end > 0 else ""
    for s in lines[:end]:
        if "=" in s:
            k, v = s.split("=", 1)
            header[k.strip()] = v.strip()
    if end + 1 >= len(lines):
        raise InputError(path, "columns", "a column-name line after 'endheader'", "end of file")
    cols = lines[end + 1].split()
    if len(set(cols)) != len(cols):
        dup = sorted({c for c in cols if cols.count(c) > 1})
        raise InputError(path, f"column '{dup[0]}'", "unique column names", "duplicated")
    rows = []
    for ln, text in enumerate(lines[end + 2:], start=end + 3):
        if not text.strip():
            continue
        parts = text.split()
        if len(parts) != len(cols):
            raise InputError(path, f"line {ln}", f"{len(cols)} values", len(parts))
        try:
            rows.append([float(p) for p in parts])
        except ValueError as exc:
            raise InputError(path, f"line {ln}", "numbers", text[:60]) from exc
    if "nRows" in header:
        try:
            n_rows = int(header["nRows"])
        except ValueError:
            n_rows = None
        if n_rows is not None and n_rows != len(rows):
            raise InputError(path, "nRows", f"{n_rows} data rows", f"{len(rows)} (truncated file?)")
    if "nColumns" in header:
        try:
            n_cols = int(header["nColumns"])
        except ValueError:
            n_cols = None
        if n_cols is not None and n_cols != len(cols):
            raise InputError(path, "nColumns", f"{n_cols} columns", len(cols))
    in_deg = header.get("inDegrees", "no").strip().lower() in ("yes", "true", "1")
    df = pd.DataFrame(np.asarray(rows, float).reshape(len(rows), len(cols)), columns=cols)
    if "time" in df.columns and len(df) > 1 and np.any(np.diff(df["time"].to_numpy()) <= 0):
        raise InputError(path, "time", "increasing times", "non-increasing")
    return MotTable(path=path, name=name, header=header, in_degrees=in_deg, data=df)


_GRF_FORCE = re.compile(r"^(?P<pre>.*?)ground_force_(?P<mid>.*?)v(?P<ax>[xyz])$")


def read_grf_mot(path, axes=None, mot=None):
    """Force sets of an OpenSim GRF .mot as Plates (predyn frame).

    A set is the columns `<pre>ground_force_<mid>v{x,y,z}` with the COP
    `<pre>ground_force_<mid>p{x,y,z}` and the torque `<pre>ground_torque_<mid>{x,y,z}`
    (torque optional: NaN if absent). The plate name is the force identifier OpenSim's
    ExternalLoads use (e.g. 'ground_force_v', '1_ground_force_v', 'ground_force_r_v').
    Units are OpenSim's N, m, N m; the file's inDegrees flag does not apply to forces.
    """
    path = str(path)
    rot = axes_matrix(axes, file=path)
    mot = mot if mot is not None else read_mot(path)
    df = mot.data
    if "time" not in df.columns:
        raise InputError(path, "time", "a 'time' column", "missing")
    sets = []
    for col in df.columns:
        m = _GRF_FORCE.match(col)
        if m and m.group("ax") == "x":
            sets.append((m.group("pre"), m.group("mid")))
    if not sets:
        raise InputError(path, "columns", "ground_force_v{x,y,z} columns (an OpenSim GRF file)", list(df.columns)[:6])
    time, rate, _ = _regular_time(df["time"].to_numpy(float), None, path, "time")
    plates = []
    for pre, mid in sets:
        ident = f"{pre}ground_force_{mid}v"
        cols_f = [f"{ident}{a}" for a in "xyz"]
        cols_p = [f"{pre}ground_force_{mid}p{a}" for a in "xyz"]
        cols_t = [f"{pre}ground_torque_{mid}{a}" for a in "xyz"]
        for c in cols_f + cols_p:
            if c not in df.columns:
                raise InputError(path, f"column '{c}'", f"the full force set of '{ident}'", "missing")
        force = df[cols_f].to_numpy(float)
        cop = df[cols_p].to_numpy(float)
        tq = df[cols_t].to_numpy(float) if all(c in df.columns for c in cols_t) else np.full_like(force, np.nan)
        plates.append(Plate(name=ident, time=time.copy(), rate_hz=rate, force=_rotate(force, rot), cop=_rotate(cop, rot),
                            moment=_rotate(tq, rot), source=f"OpenSim GRF columns {ident}*"))
    return plates


def read_ik_mot(path):
    """An OpenSim IK/coordinates .mot in SI: (DataFrame, {column: unit}).

    Columns ending in _tx/_ty/_tz are translations (m); every other coordinate is an angle,
    converted to rad when the header says inDegrees=yes.
    """
    mot = read_mot(path)
    df = mot.data.copy()
    units = {"time": "s"}
    for c in df.columns:
        if c == "time":
            continue
        if re.search(r"_t[xyz]$", c):
            units[c] = "m"
        else:
            units[c] = "rad"
            if mot.in_degrees:
                df[c] = np.deg2rad(df[c].to_numpy(float))
    return df, units


def read_external_loads_xml(path):
    """OpenSim ExternalLoads XML -> {force identifier: applied_to_body} (e.g.
    {'ground_force_v': 'calcn_r', '1_ground_force_v': 'calcn_l'})."""
    import xml.etree.ElementTree as ET

    path = str(path)
    _need_file(path)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise InputError(path, "<xml>", "a well-formed OpenSim ExternalLoads file", str(exc)) from exc
    out = {}
    for ef in root.iter("ExternalForce"):
        ident = (ef.findtext("force_identifier") or "").strip()
        body = (ef.findtext("applied_to_body") or "").strip()
        disabled = (ef.findtext("isDisabled") or "false").strip().lower() == "true"
        if ident and not disabled:
            out[ident] = body
    if not out:
        raise InputError(path, "ExternalForce", "at least one enabled ExternalForce with a force_identifier", "none")
    return out


def read_qik_csv(path, columns_path):
    """A headerless reference-IK CSV (Millard 2017 qIK*.csv) named by a column-index file
    (`column_index,name`, e.g. qIK_3D_column_names.csv): (DataFrame, {column: unit}).

    Names ending in _m are m, _rad rad, _s s; the first column is renamed `time`."""
    import pandas as pd

    path = str(path)
    _need_file(path)
    _need_file(columns_path)
    try:
        names = pd.read_csv(columns_path)
    except (OSError, ValueError) as exc:
        raise InputError(columns_path, "<file>", "a CSV column_index,name", str(exc)) from exc
    if list(names.columns[:2]) != ["column_index", "name"]:
        raise InputError(columns_path, "<header>", "columns column_index,name", list(names.columns))
    try:
        data = np.loadtxt(path, delimiter=",", ndmin=2)
    except ValueError as exc:
        raise InputError(path, "<csv>", "a headerless numeric CSV", str(exc)) from exc
    if data.shape[1] != len(names):
        raise InputError(path, "<columns>", f"{len(names)} columns named in {columns_path}", data.shape[1])
    cols = [str(n) for n in names.sort_values("column_index")["name"]]
    df = pd.DataFrame(data, columns=cols)
    units = {}
    for c in cols:
        units[c] = "m" if c.endswith("_m") else "rad" if c.endswith("_rad") else "s" if c.endswith("_s") else ""
    first = cols[0]
    df = df.rename(columns={first: "time"})
    units["time"] = units.pop(first) or "s"
    return df, units


# -- headerless force CSV -------------------------------------------------------------------


def read_force_csv(path, axes=None, n_plates=None, time_offset=0.0, names=None):
    """A headerless CSV `time, then per plate Fx Fy Fz [N], COPx COPy COPz [m]` (the layout
    of the Millard 2017 lifting data) as Plates; no free moment (NaN)."""
    path = str(path)
    _need_file(path)
    rot = axes_matrix(axes, file=path)
    try:
        data = np.loadtxt(path, delimiter=",", ndmin=2)
    except ValueError as exc:
        raise InputError(path, "<csv>", "a headerless numeric CSV (time, F xyz, COP xyz per plate)", str(exc)) from exc
    ncol = data.shape[1]
    if (ncol - 1) % 6 or ncol < 7:
        raise InputError(path, "<columns>", "1 + 6 per plate columns (time, Fx Fy Fz, COPx COPy COPz, ...)", ncol)
    k = (ncol - 1) // 6
    if n_plates is not None and int(n_plates) != k:
        raise InputError(path, "<columns>", f"{1 + 6 * int(n_plates)} columns for {n_plates} plates", ncol)
    time = data[:, 0] + float(time_offset)
    if len(time) > 1 and np.any(np.diff(time) <= 0):
        raise InputError(path, "column 1 (time)", "increasing times", "non-increasing")
    time, rate, _ = _regular_time(time, None, path, "column 1 (time)")
    plates = []
    for i in range(k):
        f = data[:, 1 + 6 * i: 4 + 6 * i]
        c = data[:, 4 + 6 * i: 7 + 6 * i]
        nm = names[i] if names else f"plate{i + 1}"
        plates.append(Plate(name=nm, time=time.copy(), rate_hz=rate, force=_rotate(f, rot), cop=_rotate(c, rot),
                            moment=np.full_like(f, np.nan), source=f"CSV columns {2 + 6 * i}-{7 + 6 * i}"))
    return plates


# -- dispatch -------------------------------------------------------------------------------


def read_markers(path, axes=None, units=None, **kw):
    """read_c3d or read_trc by the file suffix."""
    suffix = Path(path).suffix.lower()
    if suffix == ".c3d":
        return read_c3d(path, axes=axes, units=units, **kw)
    if suffix == ".trc":
        kw.pop("baseline", None)
        return read_trc(path, axes=axes, units=units, **kw)
    raise InputError(path, "<file>", "a marker file ending in .c3d or .trc", suffix)


def read_forces(path, axes=None, time_offset=0.0, fmt=None, **kw):
    """Plates from a force file: .mot/.sto (OpenSim GRF), .csv (headerless plates), .c3d."""
    fmt = (fmt or Path(path).suffix.lower().lstrip(".")).lower()
    if fmt in ("mot", "sto"):
        plates = read_grf_mot(path, axes=axes)
    elif fmt == "csv":
        plates = read_force_csv(path, axes=axes, **kw)
    elif fmt == "c3d":
        plates = read_c3d(path, axes=axes, allow_empty_markers=True, span_range=None).plates
    else:
        raise InputError(path, "<file>", "a force file (.mot, .sto, .csv or .c3d)", fmt)
    if time_offset:
        plates = [p.shifted(time_offset) for p in plates]
    return plates
