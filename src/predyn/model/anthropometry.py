"""The 55-DOF whole-body model (book 2.13, 7.4.1; FORMULATION sec. 2) from anthropometry.

`whole_body_model(stature_m, mass_kg, sex)` returns the skeleton file-format dict (see
schemas/skeleton.schema.yaml; `model_from_dict` turns it into a Skeleton). The numbers come
from two data files next to this module:

- data/deleva1996.yaml: de Leva (1996) Table 4 (segment lengths of the reference subject,
  mass fractions, centre-of-mass positions, radii of gyration), male and female;
- data/wholebody55.yaml: the geometry de Leva does not give (widths, foot, markers), the
  DOF conventions and joint limits, and the book's Table 7.1 for comparison.

Construction (all at the home posture: q = 0, upright, legs straight, arms hanging at the
sides with the forearms in neutral rotation; global X forward, Y up, Z right):

1. Joint centres and landmarks are laid out for de Leva's reference subject (mm, floor at
   y = 0): ankle joint centre at the malleolus height less de Leva's AJC offset, then shank
   (KJC-AJC), thigh (HJC-KJC), the three trunk sub-segments (MIDH-OMPH-XYPH-CERV) and the head
   (CERV-VERT) stacked vertically on one line per side / on the mid-line.
2. Stature closure: de Leva's straight-line lengths are means over subjects and run between
   landmarks that are not collinear (C7 is posterior, the vertex anterior), so their vertical
   stack overshoots the reference stature (by 1.7 % for the male table, 0.5 % too short for
   the female one). All reference lengths are multiplied by one factor k = stature_ref /
   stack height, so that the vertex is at the requested stature; the model is then scaled
   uniformly by stature / stature_ref (lengths) and body mass (masses; inertias by mass x
   length^2). `metadata.stature_closure` records k.
3. Segments: de Leva segment -> mass m = fraction x body mass, centre of mass on the line
   between its endpoints, principal inertias m (r L)^2 about the anatomical axes. The spine
   links and the toes take parts of a de Leva segment (`_split_segment`); the clavicle and
   neck links are massless (their mass is inside de Leva's upper trunk and head).
4. DH encoding: every anatomical joint (a stack of 1-3 revolute DOFs at one point, or the 6
   global DOFs at the pelvis) starts with a fixed `origin` (joint centre in the parent
   segment's frame, plus a quarter-turn rpy turning z onto the first axis); inside a stack the
   DH rows are zero-length (a = d = 0) and theta-offset/alpha (multiples of 90 deg) turn z onto
   the next axis; the last row of a stack turns its frame as close to the global axes as
   possible (exactly parallel to them unless the last axis is X, e.g. the ankle). The link
   mass sits on the last frame of its stack. COMs, inertias and points are transformed into
   the frame they are attached to.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np

from predyn.errors import InputError
from predyn.model.gravity import GRAVITY
from predyn.model.skeleton import model_from_dict
from predyn.schemas import read_yaml

DATA_DIR = Path(__file__).resolve().parent / "data"
SEGMENT_TABLE = DATA_DIR / "deleva1996.yaml"
MODEL_DATA = DATA_DIR / "wholebody55.yaml"
SIDES = ("r", "l")

# Anatomical joints: (stack, parent DOF, centre key, DOFs, link key). Sided entries are
# instantiated for the right then the left side; order = the book's z1..z55.
_GLOBAL = [
    (
        "pelvis",
        None,
        "MIDH",
        ["pelvis_tx", "pelvis_ty", "pelvis_tz", "pelvis_tilt", "pelvis_list", "pelvis_rotation"],
        "pelvis",
    )
]
_LEG = [
    ("hip", "pelvis_rotation", "HJC", ["hip_flexion", "hip_adduction", "hip_rotation"], "thigh"),
    ("knee", "hip_rotation", "KJC", ["knee_flexion"], "shank"),
    ("ankle", "knee_flexion", "AJC", ["ankle_dorsiflexion", "ankle_inversion"], "rearfoot"),
    ("toe", "ankle_inversion", "MTP", ["toe_flexion"], "toes"),
]
_SPINE = [
    (
        f"spine{k}",
        "pelvis_rotation" if k == 1 else f"spine{k - 1}_rotation",
        f"SPINE{k}",
        [f"spine{k}_flexion", f"spine{k}_bending", f"spine{k}_rotation"],
        f"spine{k}",
    )
    for k in (1, 2, 3, 4)
]
_ARM = [
    ("clavicle", "spine4_rotation", "SC", ["clavicle_elevation", "clavicle_protraction"], None),
    (
        "shoulder",
        "clavicle_protraction",
        "SJC",
        ["shoulder_flexion", "shoulder_abduction", "shoulder_rotation"],
        "upper_arm",
    ),
    ("elbow", "shoulder_rotation", "EJC", ["elbow_flexion", "forearm_pronation"], "forearm"),
    ("wrist", "forearm_pronation", "WJC", ["wrist_flexion", "wrist_deviation"], "hand"),
]
_HEAD = [
    (
        "neck_lower",
        "spine4_rotation",
        "NECK_LOWER",
        ["neck_lower_flexion", "neck_lower_bending", "neck_lower_rotation"],
        None,
    ),
    ("neck_upper", "neck_lower_rotation", "NECK_UPPER", ["neck_upper_flexion", "neck_upper_bending"], "head"),
]
_SIDED_DOFS = {d for stack in _LEG + _ARM for d in stack[3]}

# Radii of gyration -> global axes (X, Y, Z) at the home posture. Vertical segments: sagittal
# r about X (antero-posterior), longitudinal about Y, transverse about Z (medio-lateral).
# Forearm and hand hang in neutral rotation (thumb forward), a quarter turn from de Leva's
# anatomical position (palm forward): their sagittal and transverse axes swap. Foot: long axis X.
_AXES_VERTICAL = ("r_sag_pct", "r_long_pct", "r_trans_pct")
_AXES_NEUTRAL_FOREARM = ("r_trans_pct", "r_long_pct", "r_sag_pct")
_AXES_FOOT = ("r_long_pct", "r_trans_pct", "r_sag_pct")

_QUARTERS = (0, 90, 180, -90)
_RPY_CANDIDATES = sorted(
    itertools.product(_QUARTERS, repeat=3), key=lambda v: (sum(x != 0 for x in v), sum(abs(x) for x in v))
)
_DH_CANDIDATES = sorted(
    itertools.product(_QUARTERS, repeat=2), key=lambda v: (sum(x != 0 for x in v), sum(abs(x) for x in v))
)


# -- small rotation helpers (same conventions as predyn.model.skeleton) -----------------------
def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _rpy(r, p, y):
    """Fixed-axis roll-pitch-yaw in degrees: Rz(y) Ry(p) Rx(r) (the loader's convention)."""
    return _rz(math.radians(y)) @ _ry(math.radians(p)) @ _rx(math.radians(r))


def _dh_rot(theta_deg, alpha_deg):
    return _rz(math.radians(theta_deg)) @ _rx(math.radians(alpha_deg))


def _mirror_point(p):
    return np.array([p[0], p[1], -p[2]])


def _mirror_axis(a):
    """Axial vector reflected in the sagittal plane: (x, y, z) -> (-x, -y, z)."""
    return np.array([-a[0], -a[1], a[2]])


def _clean(x, nd):
    """Round for a readable data file; never emit -0.0."""
    return round(float(x), nd) + 0.0


def _vec(v, nd=6):
    return [_clean(x, nd) for x in v]


# -- data --------------------------------------------------------------------------------------
def load_segment_table(path=None, sex="male"):
    """de Leva (1996) Table 4 rows for one sex: {segment: {length_mm, mass_pct, com_pct, r_*}}
    plus the reference stature (mm) and body mass (kg) under key '_reference'."""
    path = Path(path or SEGMENT_TABLE)
    data = read_yaml(path)
    if sex not in ("male", "female"):
        raise InputError("<argument>", "sex", "'male' or 'female'", sex)
    try:
        cols = data["columns"]
        rows = {}
        for name, seg in data["segments"].items():
            vals = seg[sex]
            if len(vals) != len(cols):
                raise InputError(path, f"segments.{name}.{sex}", f"{len(cols)} numbers ({', '.join(cols)})", vals)
            rows[name] = dict(zip(cols, map(float, vals)), endpoints=list(seg["endpoints"]))
        ref = data["reference"][sex]
        rows["_reference"] = {"stature_mm": float(ref["stature_mm"]), "body_mass_kg": float(ref["body_mass_kg"])}
    except (KeyError, TypeError) as exc:
        raise InputError(path, str(exc), "the de Leva table layout (reference, columns, segments)") from exc
    return rows


def load_model_data(path=None):
    """The whole-body geometry / DOF / Table 7.1 data file as a dict."""
    path = Path(path or MODEL_DATA)
    data = read_yaml(path)
    for key in ("geometry", "dofs", "table71"):
        if not isinstance(data, dict) or key not in data:
            raise InputError(path, key, "a section of the whole-body model data file")
    return data


# -- segments ----------------------------------------------------------------------------------
class _Body:
    """A rigid body in global home coordinates: mass (kg), com (3,) m, inertia (3, 3) about com."""

    def __init__(self, mass, com, inertia, segment):
        self.mass = float(mass)
        self.com = np.asarray(com, float)
        self.inertia = np.asarray(inertia, float)
        self.segment = segment


def _segment_body(row, p0, p1, mass, length, axes, name):
    """de Leva segment between endpoints p0 (origin of the COM %) and p1 (global, m)."""
    com = p0 + row["com_pct"] / 100.0 * (p1 - p0)
    radii = [row[a] / 100.0 * length for a in axes]
    return _Body(mass, com, np.diag([mass * r * r for r in radii]), name)


def _split_segment(body, p0, p1, u_split, names):
    """Split a segment (mass, com, inertia about com) at fraction u_split of p0->p1.

    Mass density is taken piecewise constant along the segment (one value per part), the two
    values fixed by the segment's mass and centre of mass; each part's COM is its mid-point.
    The inertia left after the parts' parallel-axis terms is shared in proportion to mass, so
    the parts together have exactly the segment's mass, COM and inertia tensor.
    """
    length = np.linalg.norm(p1 - p0)
    c = float(np.dot(body.com - p0, p1 - p0) / length**2)  # COM fraction along the segment
    us = u_split
    # rho1 * us + rho2 * (1 - us) = 1 ; rho1 * us^2 / 2 + rho2 * (1 - us^2) / 2 = c
    a = np.array([[us, 1 - us], [us * us / 2, (1 - us * us) / 2]])
    rho = np.linalg.solve(a, [1.0, c])
    if rho.min() < 0:
        raise ValueError(f"cannot split {body.segment} at {us}: COM fraction {c:.3f} out of range")
    fr = [rho[0] * us, rho[1] * (1 - us)]
    coms = [p0 + us / 2 * (p1 - p0), p0 + (1 + us) / 2 * (p1 - p0)]
    masses = [f * body.mass for f in fr]
    residual = body.inertia.copy()
    for m, r in zip(masses, coms):
        d = r - body.com
        residual -= m * (d @ d * np.eye(3) - np.outer(d, d))
    if np.linalg.eigvalsh(residual).min() <= 0:
        raise ValueError(f"cannot split {body.segment}: residual inertia not positive definite")
    return [_Body(m, r, f * residual, n) for m, r, f, n in zip(masses, coms, fr, names)]


# -- layout of the reference subject -----------------------------------------------------------
def _reference_layout(tab, geo):
    """Joint centres and landmarks of the reference subject (mm, floor y = 0, right side z > 0).

    Returns (points, k) with points {key: (3,) array} and the stature closure factor k.
    """
    h_ref = tab["_reference"]["stature_mm"]
    L = {name: row["length_mm"] for name, row in tab.items() if not name.startswith("_")}
    G = geo
    y_lmal = G["ankle_height"] * h_ref
    y_ajc = y_lmal - (L["shank_ajc"] - L["shank"])
    y_kjc = y_ajc + L["shank_ajc"]
    y_hjc = y_kjc + L["thigh"]
    y_omph = y_hjc + L["lower_trunk"]
    y_xyph = y_omph + L["middle_trunk"]
    y_cerv = y_xyph + L["upper_trunk_cerv"]
    y_vert = y_cerv + L["head_cerv"]
    if abs((y_cerv - y_hjc) - L["trunk_cerv"]) > 1.0:
        raise ValueError("de Leva trunk sub-segments do not add up to CERV-MIDH")
    k = h_ref / y_vert

    # pelvis: Hara et al. (2016) HJC from the mid-ASIS point; leg length ASIS - malleolus (vertical)
    hx, hy, hz = (G["hara2016"][a] for a in "xyz")
    leg = (y_hjc - hy[0] - y_lmal) / (1.0 + hy[1])
    z_hjc = hz[0] + hz[1] * leg
    pw = z_hjc / (0.5 - G["bell1990_hjc_medial"])
    asis = np.array([-(hx[0] + hx[1] * leg), y_hjc - (hy[0] + hy[1] * leg), pw / 2])
    depth = G["pelvic_depth"] * h_ref
    psis = np.array(
        [asis[0] - depth, asis[1] + depth * math.sin(math.radians(G["pelvic_tilt_deg"])), G["psis_half_width"] * h_ref]
    )

    lf = L["foot"]
    x_heel = -G["foot_heel_to_ajc"] * lf
    x_mtp = x_heel + G["foot_heel_to_mtp"] * lf
    x_mtp5 = x_heel + G["foot_heel_to_mtp5"] * lf
    x_toe = x_heel + lf
    y_mtp = G["mtp_height"] * h_ref
    fb = G["foot_breadth"] * h_ref
    hb = G["foot_heel_breadth"] * fb
    x_pad = x_heel + G["foot_heel_pad"] * lf

    y_supr = y_hjc + L["trunk"]
    y_mids = y_hjc + L["trunk_mids"]
    z_sjc = G["sjc_half_width"] * h_ref
    y_ejc = y_mids - L["upper_arm"]
    y_wjc = y_ejc - L["forearm"]
    y_neck_upper = y_cerv + G["upper_neck_fraction"] * L["head_cerv"]
    hf, hbk = G["head_front"], G["head_back"]

    def p(x, y, z=0.0):
        return np.array([x, y, z], float)

    pts = {
        # centres (right side where sided)
        "MIDH": p(0, y_hjc),
        "HJC": p(0, y_hjc, z_hjc),
        "KJC": p(0, y_kjc, z_hjc),
        "AJC": p(0, y_ajc, z_hjc),
        "MTP": p(x_mtp, y_mtp, z_hjc),
        "HEEL_AXIS": p(x_heel, y_mtp, z_hjc),
        "TTIP_AXIS": p(x_toe, y_mtp, z_hjc),
        "SPINE1": p(0, y_omph),
        "SPINE2": p(0, (y_omph + y_xyph) / 2),
        "SPINE3": p(0, y_xyph),
        "SPINE4": p(0, (y_xyph + y_cerv) / 2),
        "OMPH": p(0, y_omph),
        "XYPH": p(0, y_xyph),
        "CERV": p(0, y_cerv),
        "VERT": p(0, y_vert),
        "NECK_LOWER": p(0, y_cerv),
        "NECK_UPPER": p(0, y_neck_upper),
        "SC": p(G["sc_forward"] * h_ref, y_supr, G["sc_half_width"] * h_ref),
        "SJC": p(0, y_mids, z_sjc),
        "EJC": p(0, y_ejc, z_sjc),
        "WJC": p(0, y_wjc, z_sjc),
        "MET3": p(0, y_wjc - L["hand"], z_sjc),
        "DAC3": p(0, y_wjc - L["hand_dac3"], z_sjc),
        # contacts (sole, y = 0)
        "heel": p(x_heel, 0, z_hjc),
        "heel_med": p(x_pad, 0, z_hjc - hb / 2),
        "heel_lat": p(x_pad, 0, z_hjc + hb / 2),
        "ball": p(x_mtp, 0, z_hjc),
        "ball_med": p(x_mtp, 0, z_hjc - fb / 2),
        "ball_lat": p(x_mtp5, 0, z_hjc + fb / 2),
        "toe": p(x_toe, 0, z_hjc),
        "palm": p(0, y_wjc - G["palm_fraction"] * L["hand"], z_sjc),
        "eye": p(G["eye_forward"] * h_ref, y_vert - G["eye_below_vertex"] * h_ref),
        # markers
        "asis": asis,
        "psis": psis,
        "trochanter": p(0, y_hjc, G["hip_breadth"] * h_ref / 2),
        "knee_lat": p(0, y_kjc, z_hjc + G["knee_epicondyle"] * h_ref),
        "malleolus_lat": p(-G["malleolus_posterior"] * h_ref, y_lmal, z_hjc + G["malleolus_lateral"] * h_ref),
        "heel_marker": p(x_heel, G["heel_marker_height"] * h_ref, z_hjc),
        "toe_marker": p(x_mtp, G["toe_marker_height"] * h_ref, z_hjc),
        "acromion": p(0, y_mids + G["acromion_above_sjc"] * h_ref, z_sjc + G["acromion_lateral"] * h_ref),
        "elbow_lat": p(0, y_ejc, z_sjc + G["elbow_epicondyle"] * h_ref),
        "wrist_radial": p(G["wrist_half_breadth"] * h_ref, y_wjc, z_sjc),
        "wrist_ulnar": p(-G["wrist_half_breadth"] * h_ref, y_wjc, z_sjc),
        "c7": p(-G["c7_behind"] * h_ref, y_cerv),
        "jugular_notch": p(G["jugular_forward"] * h_ref, y_supr),
        "sternum": p(G["xiphoid_forward"] * h_ref, y_xyph),
        "head_front": p(hf["forward"] * h_ref, y_vert - hf["below_vertex"] * h_ref, hf["lateral"] * h_ref),
        "head_back": p(-hbk["backward"] * h_ref, y_vert - hbk["below_vertex"] * h_ref, hbk["lateral"] * h_ref),
    }
    return pts, k


# Points of the model: (name, layout key, frame DOF, kind, sided)
_POINTS = [
    # contacts and task points
    ("heel", "heel", "ankle_inversion", "contact", True),
    ("heel_med", "heel_med", "ankle_inversion", "contact", True),
    ("heel_lat", "heel_lat", "ankle_inversion", "contact", True),
    ("ball", "ball", "ankle_inversion", "contact", True),
    ("ball_med", "ball_med", "ankle_inversion", "contact", True),
    ("ball_lat", "ball_lat", "ankle_inversion", "contact", True),
    ("toe", "toe", "toe_flexion", "contact", True),
    ("hand", "palm", "wrist_deviation", "hand", True),
    ("eye", "eye", "neck_upper_bending", "eye", False),
    # joint centres and other landmarks
    ("midhip", "MIDH", "pelvis_rotation", "landmark", False),
    ("hip", "HJC", "hip_rotation", "landmark", True),
    ("knee", "KJC", "knee_flexion", "landmark", True),
    ("ankle", "AJC", "ankle_inversion", "landmark", True),
    ("mtp", "MTP", "toe_flexion", "landmark", True),
    ("spine1", "SPINE1", "spine1_rotation", "landmark", False),
    ("spine2", "SPINE2", "spine2_rotation", "landmark", False),
    ("spine3", "SPINE3", "spine3_rotation", "landmark", False),
    ("spine4", "SPINE4", "spine4_rotation", "landmark", False),
    ("neck_lower", "NECK_LOWER", "neck_lower_rotation", "landmark", False),
    ("neck_upper", "NECK_UPPER", "neck_upper_bending", "landmark", False),
    ("head_top", "VERT", "neck_upper_bending", "landmark", False),
    ("sc", "SC", "clavicle_protraction", "landmark", True),
    ("shoulder", "SJC", "shoulder_rotation", "landmark", True),
    ("elbow", "EJC", "forearm_pronation", "landmark", True),
    ("wrist", "WJC", "wrist_deviation", "landmark", True),
    ("fingertip", "DAC3", "wrist_deviation", "landmark", True),
    # motion-capture markers (approximate positions, see data/wholebody55.yaml)
    ("asis", "asis", "pelvis_rotation", "marker", True),
    ("psis", "psis", "pelvis_rotation", "marker", True),
    ("trochanter", "trochanter", "hip_rotation", "marker", True),
    ("knee_lat", "knee_lat", "hip_rotation", "marker", True),
    ("malleolus_lat", "malleolus_lat", "knee_flexion", "marker", True),
    ("heel_marker", "heel_marker", "ankle_inversion", "marker", True),
    ("toe_marker", "toe_marker", "ankle_inversion", "marker", True),
    ("acromion", "acromion", "clavicle_protraction", "marker", True),
    ("elbow_lat", "elbow_lat", "shoulder_rotation", "marker", True),
    ("wrist_radial", "wrist_radial", "forearm_pronation", "marker", True),
    ("wrist_ulnar", "wrist_ulnar", "forearm_pronation", "marker", True),
    ("c7", "c7", "spine4_rotation", "marker", False),
    ("jugular_notch", "jugular_notch", "spine4_rotation", "marker", False),
    ("sternum", "sternum", "spine3_rotation", "marker", False),
    ("head_front", "head_front", "neck_upper_bending", "marker", True),
    ("head_back", "head_back", "neck_upper_bending", "marker", True),
]


# Per-segment length scaling (subject scaling from a static trial; predyn.mocap.scaling).
# Each segment scales uniformly about its proximal joint centre (`pivot`) every layout point
# it carries; a point moves with the points of the segments before it in this (parents
# first) order. Left and right share one factor. de Leva segments whose radii of gyration
# follow each factor: _SCALE_DELEVA.
SEGMENT_SCALE_GROUPS = {
    "pelvis": ("MIDH", ["HJC", "asis", "psis"]),
    "thigh": ("HJC", ["KJC", "trochanter", "knee_lat"]),
    "shank": ("KJC", ["AJC", "malleolus_lat"]),
    "foot": ("AJC", ["MTP", "HEEL_AXIS", "TTIP_AXIS", "heel", "heel_med", "heel_lat", "ball", "ball_med",
                     "ball_lat", "toe", "heel_marker", "toe_marker"]),
    "trunk": ("MIDH", ["SPINE1", "SPINE2", "SPINE3", "SPINE4", "OMPH", "XYPH", "CERV", "NECK_LOWER", "SC", "SJC",
                       "acromion", "c7", "jugular_notch", "sternum"]),
    "head": ("CERV", ["NECK_UPPER", "VERT", "eye", "head_front", "head_back"]),
    "upper_arm": ("SJC", ["EJC", "elbow_lat"]),
    "forearm": ("EJC", ["WJC", "wrist_radial", "wrist_ulnar"]),
    "hand": ("WJC", ["MET3", "DAC3", "palm"]),
}
_SCALE_DELEVA = {
    "lower_trunk": "trunk",
    "middle_trunk": "trunk",
    "upper_trunk_cerv": "trunk",
    "head_cerv": "head",
    "thigh": "thigh",
    "shank_ajc": "shank",
    "foot": "foot",
    "upper_arm": "upper_arm",
    "forearm": "forearm",
    "hand": "hand",
}


def _check_segment_scales(segment_scales):
    out = {}
    for name, v in dict(segment_scales).items():
        if name not in SEGMENT_SCALE_GROUPS:
            raise InputError("<argument>", f"segment_scales.{name}", f"one of {', '.join(SEGMENT_SCALE_GROUPS)}", name)
        if not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise InputError("<argument>", f"segment_scales.{name}", "a positive number", v)
        out[name] = float(v)
    return out


def _scale_layout(pts, scales):
    """Layout points with each segment scaled about its pivot (scales: {segment: factor})."""
    new = dict(pts)
    for seg, (pivot, keys) in SEGMENT_SCALE_GROUPS.items():
        s = scales.get(seg, 1.0)
        for key in keys:
            new[key] = new[pivot] + s * (pts[key] - pts[pivot])
    return new


def _bodies(tab, geo, pts, f, mass_kg, fractions, scales=None):
    """Link bodies in global home coordinates (pelvis origin at MIDH), right and left."""

    def g(key, side="r"):
        v = f * (pts[key] - pts["MIDH"]) / 1000.0
        return v if side == "r" else _mirror_point(v)

    def seg(name, p0, p1, axes):
        row = tab[name]
        length = f * row["length_mm"] / 1000.0
        if scales:
            length *= scales.get(_SCALE_DELEVA[name], 1.0)
        return _segment_body(row, p0, p1, fractions[name] * mass_kg, length, axes, name)

    out = {"pelvis": seg("lower_trunk", g("OMPH"), g("MIDH"), _AXES_VERTICAL)}
    mid = seg("middle_trunk", g("XYPH"), g("OMPH"), _AXES_VERTICAL)
    upper_half, lower_half = _split_segment(
        mid, g("XYPH"), g("OMPH"), 0.5, ("middle_trunk_upper", "middle_trunk_lower")
    )
    out["spine1"], out["spine2"] = lower_half, upper_half
    up = seg("upper_trunk_cerv", g("CERV"), g("XYPH"), _AXES_VERTICAL)
    upper_half, lower_half = _split_segment(up, g("CERV"), g("XYPH"), 0.5, ("upper_trunk_upper", "upper_trunk_lower"))
    out["spine3"], out["spine4"] = lower_half, upper_half
    out["head"] = seg("head_cerv", g("VERT"), g("CERV"), _AXES_VERTICAL)
    for s in SIDES:
        out[f"thigh_{s}"] = seg("thigh", g("HJC", s), g("KJC", s), _AXES_VERTICAL)
        out[f"shank_{s}"] = seg("shank_ajc", g("KJC", s), g("AJC", s), _AXES_VERTICAL)
        foot = seg("foot", g("HEEL_AXIS", s), g("TTIP_AXIS", s), _AXES_FOOT)
        split = geo["foot_heel_to_mtp"]
        out[f"rearfoot_{s}"], out[f"toes_{s}"] = _split_segment(
            foot, g("HEEL_AXIS", s), g("TTIP_AXIS", s), split, ("rear_foot", "toes")
        )
        out[f"upper_arm_{s}"] = seg("upper_arm", g("SJC", s), g("EJC", s), _AXES_VERTICAL)
        out[f"forearm_{s}"] = seg("forearm", g("EJC", s), g("WJC", s), _AXES_NEUTRAL_FOREARM)
        out[f"hand_{s}"] = seg("hand", g("WJC", s), g("MET3", s), _AXES_NEUTRAL_FOREARM)
    return out, g


# Model segments -> de Leva segments (with multiplicity) for the mass fractions.
_MASS_SEGMENTS = {
    "head_cerv": 1,
    "upper_trunk_cerv": 1,
    "middle_trunk": 1,
    "lower_trunk": 1,
    "upper_arm": 2,
    "forearm": 2,
    "hand": 2,
    "thigh": 2,
    "shank_ajc": 2,
    "foot": 2,
}


def segment_mass_fractions(tab):
    """Mass fraction of body mass per de Leva segment used by the model (one side for limbs),
    renormalized so the whole body sums to exactly 1 (the female table sums to 99.99 %)."""
    total = sum(tab[s]["mass_pct"] * n for s, n in _MASS_SEGMENTS.items())
    return {s: tab[s]["mass_pct"] / total for s in _MASS_SEGMENTS}


def _quarter_rpy(r_parent, axis):
    best = None
    for rpy in _RPY_CANDIDATES:
        r = r_parent @ _rpy(*rpy)
        if np.allclose(r[:, 2], axis, atol=1e-9):
            tr = np.trace(r)
            if best is None or tr > best[0] + 1e-9:
                best = (tr, rpy, r)
    if best is None:
        raise ValueError(f"axis {axis} is not a signed global axis")
    return best[1], best[2]


def _quarter_dh(pre, next_axis):
    best = None
    for th, al in _DH_CANDIDATES:
        r = pre @ _dh_rot(th, al)
        if next_axis is not None and not np.allclose(r[:, 2], next_axis, atol=1e-9):
            continue
        tr = np.trace(r)
        if best is None or tr > best[0] + 1e-9:
            best = (tr, (th, al), r)
    if best is None:
        raise ValueError(f"no quarter-turn DH row reaches axis {next_axis}")
    return best[1], best[2]


def _stacks():
    """(stack, parent DOF, centre key, DOF names, link key, side) in the book's order."""

    def sided(entries, s):
        return [
            (
                f"{n}_{s}",
                f"{p}_{s}" if p in _SIDED_DOFS else p,
                c,
                [f"{d}_{s}" for d in dofs],
                None if lk is None else f"{lk}_{s}",
                s,
            )
            for n, p, c, dofs, lk in entries
        ]

    out = [(*x, None) for x in _GLOBAL]
    out += sided(_LEG, "r") + sided(_LEG, "l")
    out += [(*x, None) for x in _SPINE]
    out += sided(_ARM, "r") + sided(_ARM, "l")
    out += [(*x, None) for x in _HEAD]
    return out


def _base(dof):
    return dof[:-2] if dof[-2:] in ("_r", "_l") else dof


def whole_body_model(stature_m=1.75, mass_kg=78.0, sex="male", *, segment_table=None, model_data=None,
                     segment_scales: dict | None = None):
    """The 55-DOF whole-body skeleton as a dict in the skeleton file format.

    stature_m: standing height (m); mass_kg: body mass (kg); sex: 'male' or 'female' (selects
    the de Leva table). segment_table / model_data: alternative data files (defaults: the
    files in predyn/model/data). Lengths scale with stature, masses with body mass.
    segment_scales: optional {segment: factor} length factors on top of the stature scaling
    (segments: SEGMENT_SCALE_GROUPS; both sides alike); None keeps the plain model.
    """
    for name, v in (("stature_m", stature_m), ("mass_kg", mass_kg)):
        if not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise InputError("<argument>", name, "a positive number", v)
    tab = load_segment_table(segment_table, sex)
    data = load_model_data(model_data)
    geo = data["geometry"]
    pts, k = _reference_layout(tab, geo)
    scales = None
    if segment_scales is not None:
        scales = _check_segment_scales(segment_scales)
        pts = _scale_layout(pts, scales)
    h_ref = tab["_reference"]["stature_mm"]
    f = k * stature_m * 1000.0 / h_ref  # model mm per reference mm
    fractions = segment_mass_fractions(tab)
    bodies, g = _bodies(tab, geo, pts, f, mass_kg, fractions, scales)

    joints, frames = [], {}  # frames: dof -> (R (3,3), origin (3,)) at the home posture
    for stack, parent, centre_key, dofs, link_key, side in _stacks():
        centre = np.zeros(3) if centre_key == "MIDH" else g(centre_key, side or "r")
        r_par, p_par = frames[parent] if parent else (np.eye(3), np.zeros(3))
        specs = []
        for d in dofs:
            spec = data["dofs"].get(_base(d))
            if spec is None:
                raise InputError(model_data or MODEL_DATA, f"dofs.{_base(d)}", "an entry for every DOF of the model")
            axis = np.asarray(spec["axis"], float)
            if side == "l":
                axis = _mirror_axis(axis)
            specs.append((d, spec, axis))
        rpy, pre = _quarter_rpy(r_par, specs[0][2])
        xyz = r_par.T @ (centre - p_par)
        for i, (d, spec, axis) in enumerate(specs):
            nxt = specs[i + 1][2] if i + 1 < len(specs) else None
            (theta, alpha), rot = _quarter_dh(pre, nxt)
            joint = {"name": d}
            if i == 0 and parent is not None:
                joint["parent"] = parent
            elif i > 0:
                joint["parent"] = specs[i - 1][0]
            joint["type"] = spec["type"]
            if i == 0 and (np.any(np.abs(xyz) > 1e-12) or any(rpy)):
                joint["origin"] = {"xyz": _vec(xyz)} | ({"rpy": [float(a) for a in rpy]} if any(rpy) else {})
            joint["dh"] = {"theta": float(theta), "d": 0.0, "a": 0.0, "alpha": float(alpha)}
            joint["limits"] = [float(v) for v in spec["limits"]]
            joint["neutral"] = float(spec.get("neutral", 0.0))
            if "anatomical" in spec:
                anat = spec["anatomical"]
                name = anat["name"] + (f"_{side}" if side else "")
                joint["anatomical"] = {"name": name, "sign": int(anat.get("sign", 1))}
            if i == len(specs) - 1:
                if link_key is not None:
                    b = bodies[link_key]
                    com = rot.T @ (b.com - centre)
                    inertia = rot.T @ b.inertia @ rot
                    joint["link"] = {
                        "segment": link_key,
                        "mass": _clean(b.mass, 6),
                        "com": _vec(com),
                        "inertia": [
                            _clean(inertia[0, 0], 9),
                            _clean(inertia[1, 1], 9),
                            _clean(inertia[2, 2], 9),
                            _clean(inertia[0, 1], 9),
                            _clean(inertia[0, 2], 9),
                            _clean(inertia[1, 2], 9),
                        ],
                    }
                else:
                    joint["link"] = {"segment": f"{stack} (massless)", "mass": 0.0}
            joints.append(joint)
            frames[d] = (rot, centre)
            pre = rot

    # total mass exactly mass_kg: the pelvis takes the rounding residual
    pelvis = next(j for j in joints if j["name"] == "pelvis_rotation")
    others = sum(j.get("link", {}).get("mass", 0.0) for j in joints if j is not pelvis)
    pelvis["link"]["mass"] = round(mass_kg - others, 9) + 0.0

    points = []
    for name, key, frame, kind, sided in _POINTS:
        for s in (SIDES if sided else (None,)):
            fr = f"{frame}_{s}" if frame in _SIDED_DOFS else frame
            rot, centre = frames[fr]
            local = rot.T @ (g(key, s or "r") - centre)
            points.append({"name": f"{name}_{s}" if s else name, "frame": fr, "position": _vec(local), "kind": kind})

    model = {
        "name": "wholebody",
        "description": (
            "55-DOF whole-body model (book 2.13/7.4.1): virtual branch of 6 global DOFs (pelvis_tx/ty/tz translations, "
            "pelvis_tilt/list/rotation about global Z, X, Y) ending at the pelvis (origin = mid-point of the hip joint "
            "centres); right leg, left leg and spine from the pelvis; right arm, left arm and head from the spine end "
            "(spine4). Home posture q = 0: upright, legs straight, arms at the sides, forearms in neutral rotation "
            "(thumbs forward), pelvis origin at the global origin. Neutral posture: knee 7 deg (the book's lower knee "
            "limit), hip flexion and ankle dorsiflexion 3.5 deg (feet flat), pelvis_ty = standing pelvis height with "
            "the soles on y = 0. q > 0 is the anatomical positive direction of each body joint (anatomical sign +1). "
            "Generated by predyn.model.anthropometry.whole_body_model"
            f"(stature_m={stature_m}, mass_kg={mass_kg}, sex={sex!r})."
        ),
        "source": (
            "Segment parameters: de Leva P. (1996) Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters, "
            "J Biomech 29:1223-1230, Table 4; structure and joint limits: Human Motion Simulation: "
            "Predictive Dynamics (Elsevier 2013), sec. 2.13, 7.4, Tables 5.1/7.3; other geometry and limits: see "
            "predyn/model/data/wholebody55.yaml"
        ),
        "angle_unit": "deg",
        "gravity": list(GRAVITY),
        "joints": joints,
        "points": points,
        "dof_groups": _dof_groups(data, [j["name"] for j in joints], model_data or MODEL_DATA),
        "metadata": {
            "generator": "predyn.model.anthropometry.whole_body_model",
            "stature_m": float(stature_m),
            "mass_kg": float(mass_kg),
            "sex": sex,
            "reference_stature_m": h_ref / 1000.0,
            "stature_closure": _clean(k, 9),
            "length_scale": _clean(f, 9),
            "segment_table": SEGMENT_TABLE.name if segment_table is None else str(segment_table),
            "model_data": MODEL_DATA.name if model_data is None else str(model_data),
        },
    }
    if scales is not None:
        model["metadata"]["segment_scales"] = {k: scales[k] for k in sorted(scales)}
        model["description"] += f" Segment length factors: {model['metadata']['segment_scales']}."
    _set_standing_height(model)
    return model


def _dof_groups(data, names, path):
    """The data file's dof_groups ({group: [DOF names]}), checked against the model's DOFs."""
    groups = data.get("dof_groups") or {}
    known = set(names)
    for g, members in groups.items():
        bad = [d for d in members if d not in known]
        if bad:
            raise InputError(path, f"dof_groups.{g}", "DOF names of the model", bad[:3])
    return {g: list(members) for g, members in groups.items()}


def mirror_map(skel):
    """(index, sign) with q_mirror = sign * q[index]: the posture mirrored in the sagittal plane.

    Sided DOFs swap sides with the same value (their axes are mirrored, so equal q is the
    mirror motion); on the mid-line, lateral bending, axial rotation, pelvis list/rotation and
    the lateral translation pelvis_tz change sign; flexions, pelvis tilt, tx and ty are kept.
    The book's symmetric-gait condition relates q(T) to q(0) through this map (plus the step
    length in pelvis_tx).
    """
    names = skel.dof_names
    index = np.arange(len(names))
    sign = np.ones(len(names))
    for i, n in enumerate(names):
        if n[-2:] in ("_r", "_l"):
            index[i] = names.index(n[:-1] + ("l" if n.endswith("_r") else "r"))
        elif n in ("pelvis_tz", "pelvis_list", "pelvis_rotation") or n.endswith(("_bending", "_rotation")):
            sign[i] = -1.0
    return index, sign


# -- numeric forward kinematics (numpy; used for the neutral height and the Table 7.1 check) ----
def forward_kinematics(skel, q):
    """(n, 4, 4) global frames of a Skeleton at q (rad / m), numpy."""
    out = np.zeros((skel.ndof, 4, 4))
    for j in skel.joints:
        qj = q[j.index]
        th, d = (qj + j.theta, j.d) if j.revolute else (j.theta, qj + j.d)
        ct, st, ca, sa = math.cos(th), math.sin(th), math.cos(j.alpha), math.sin(j.alpha)
        dh = np.array(
            [[ct, -ca * st, sa * st, j.a * ct], [st, ca * ct, -sa * ct, j.a * st], [0, sa, ca, d], [0, 0, 0, 1]]
        )
        t = np.asarray(j.origin) @ dh
        out[j.index] = t if j.parent < 0 else out[j.parent] @ t
    return out


def point_positions(skel, q):
    """{point name: (3,) global position} at q, numpy."""
    a = forward_kinematics(skel, q)
    return {p.name: (a[p.frame] @ np.array([*p.position, 1.0]))[:3] for p in skel.points}


def _set_standing_height(model):
    """pelvis_ty neutral: the soles (contact points) on y = 0 at the neutral posture."""
    ty = next(j for j in model["joints"] if j["name"] == "pelvis_ty")
    ty["neutral"] = 0.0
    skel = model_from_dict(model)
    pos = point_positions(skel, skel.neutral)
    low = min(pos[p.name][1] for p in skel.points if p.kind == "contact")
    ty["neutral"] = _clean(-low, 9)


# -- comparison with the book's Table 7.1 -----------------------------------------------------
def _model_quantities(skel):
    q0 = np.zeros(skel.ndof)
    P = point_positions(skel, q0)
    mass = {j.name: j.link.mass for j in skel.joints}

    def dist(a, b):
        return float(np.linalg.norm(P[a] - P[b]))

    leg = sum(mass[f"{d}_r"] for d in ("hip_rotation", "knee_flexion", "ankle_inversion", "toe_flexion"))
    arm = sum(mass[f"{d}_r"] for d in ("shoulder_rotation", "forearm_pronation", "wrist_deviation"))
    head = mass["neck_lower_rotation"] + mass["neck_upper_bending"]
    total = skel.total_mass
    return {
        "hip_offset": abs(P["hip_r"][2] - P["midhip"][2]),
        "thigh_length": dist("hip_r", "knee_r"),
        "thigh_mass": mass["hip_rotation_r"],
        "shank_length": dist("knee_r", "ankle_r"),
        "shank_mass": mass["knee_flexion_r"],
        "ankle_height": float(P["ankle_r"][1] - P["heel_r"][1]),
        "rearfoot_length": float(P["mtp_r"][0] - P["ankle_r"][0]),
        "rearfoot_mass": mass["ankle_inversion_r"],
        "forefoot_length": float(P["toe_r"][0] - P["mtp_r"][0]),
        "toes_mass": mass["toe_flexion_r"],
        "spine_link1": dist("midhip", "spine1"),
        "spine_link2": dist("spine1", "spine2"),
        "spine_link3": dist("spine2", "spine3"),
        "spine_link4": dist("spine3", "spine4"),
        "spine1_mass": mass["spine1_rotation"],
        "spine2_mass": mass["spine2_rotation"],
        "spine3_mass": mass["spine3_rotation"],
        "spine4_mass": mass["spine4_rotation"],
        "spine_end_to_neck": dist("spine4", "neck_lower"),
        "neck_to_vertex": dist("neck_lower", "head_top"),
        "head_mass": head,
        "clavicle_length": dist("sc_r", "shoulder_r"),
        "clavicle_mass": mass["clavicle_protraction_r"],
        "upper_arm_length": dist("shoulder_r", "elbow_r"),
        "upper_arm_mass": mass["shoulder_rotation_r"],
        "forearm_length": dist("elbow_r", "wrist_r"),
        "forearm_mass": mass["forearm_pronation_r"],
        "hand_length": dist("wrist_r", "fingertip_r"),
        "hand_mass": mass["wrist_deviation_r"],
        "total_mass": total,
        "leg_mass": leg,
        "arm_mass": arm,
        "foot_mass": mass["ankle_inversion_r"] + mass["toe_flexion_r"],
        "trunk_mass": total - head - 2 * leg - 2 * arm,
    }


def table71_rows(model, model_data=None):
    """Rows comparing a model (dict or Skeleton) with the book's Table 7.1.

    Each row: {link, meaning, quantity, book, model, ratio, unit, tested, tolerance}; lengths in
    cm, masses in kg; `tested` rows are the ones the test checks against `tolerance`.
    """
    skel = model_from_dict(model) if isinstance(model, dict) else model
    data = load_model_data(model_data)
    tol = data["table71_tolerance"]
    Q = _model_quantities(skel)
    rows = []
    for link, r in data["table71"].items():
        tested = set(r.get("tested", []))
        for what, unit, book_key, scale in (("length", "cm", "length_cm", 100.0), ("mass", "kg", "mass_kg", 1.0)):
            key = r.get(what)
            val = None if key is None else Q[key] * scale
            book = float(r[book_key])
            rows.append(
                {
                    "link": link,
                    "meaning": r["meaning"],
                    "quantity": what,
                    "book": book,
                    "model": val,
                    "ratio": None if val is None else val / book,
                    "unit": unit,
                    "tested": what in tested,
                    "tolerance": tol[what] if what in tested else None,
                }
            )
    for name, grp in data["table71_groups"].items():
        per_side = grp.get("per_side", False)
        book = sum(
            data["table71"][lk]["mass_kg"] * (1 if per_side else data["table71"][lk]["count"]) for lk in grp["links"]
        )
        val = Q[grp["mass"]]
        rows.append(
            {
                "link": f"group:{name}",
                "meaning": "+".join(grp["links"]) + (" (one side)" if per_side else ""),
                "quantity": "mass",
                "book": book,
                "model": val,
                "ratio": val / book,
                "unit": "kg",
                "tested": True,
                "tolerance": tol[grp.get("tolerance", "group")],
            }
        )
    return rows


def format_table71(rows):
    """Plain-text table of `table71_rows`."""
    lines = [f"{'link':<12} {'qty':<9} {'book':>8} {'model':>8} {'diff %':>7}  {'test':<5} meaning", "-" * 96]
    for r in rows:
        model = "-" if r["model"] is None else f"{r['model']:.2f}"
        diff = "-" if r["ratio"] is None else f"{100 * (r['ratio'] - 1):+.1f}"
        test = f"<{100 * r['tolerance']:.0f}%" if r["tested"] else ""
        qty = f"{r['quantity']} {r['unit']}"
        lines.append(f"{r['link']:<12} {qty:<9} {r['book']:>8.2f} {model:>8} {diff:>7}  {test:<5} {r['meaning']}")
    return "\n".join(lines)
