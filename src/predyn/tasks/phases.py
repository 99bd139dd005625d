"""Phases and contacts as data: a task file's phase table -> the engine's Phase objects.

A whole-body task lists its phases in `gait.phases` (in order, from u = 0 to u = 1 of the
normalised time of one step):

    phases:
      - {name: double_support, duration: 0.2, contacts: [heel_l, ball_r, toe_r]}
      - {name: rear_foot, duration: 0.4, contacts: [heel_l, ball_l]}
      - {name: fore_foot, duration: 0.4, contacts: [ball_l, toe_l]}
      # - {name: flight, duration: 0.3, contacts: []}   (running: no contact)

`duration` is a fraction of the step (the fractions sum to 1), or free within bounds:
`duration: {initial: 0.28, min: 0.15, max: 0.45}` (fractions of the step; the initials sum
to 1 and place the phase in the normalised time, the step's T stays L / V; the engine then
moves the clock, predyn.predict.time_warp). `contacts` names contact
groups (`contact_groups`: model contact points per part of a foot; a group's name ends in
_l or _r, the side). A phase with contacts keeps its zero-moment point inside the support
polygon where the task has a `zmp_support` term (`balance: zmp`); a phase without contacts
is a flight (`balance: flight`: no ground reaction, predyn.predict.gait_terms.Flight).

The step ends (u = 1) at the mirror of its first phase's contact (`end: mirrored`: the
other foot strikes as the first one did at u = 0), and a stride (`steps: 2`) is the step
followed by itself with the sides swapped, ending as it started (cyclic).

`reaction: free` with `touch_down: l` on a double support: each foot carries its own ground
wrench (the touch-down foot's are NLP variables, zero at the phase's start; the other foot's
the rest, zero at its end: the reactions continuous through heel strike and toe-off), in
place of the book's split of one wrench by distance (`reaction: split`, the default), which
gives both feet forces in the same direction (docs/realism.md, "double support").

`heights_m: {l: 0.18, r: 0.0}` on a phase gives the ground height under each foot (a
stair's treads; default 0; `rise` for gait.rise_m); with `gait.rise_m` the step ends one rise higher (the mirror
of the start, raised).
"""

from __future__ import annotations

import dataclasses

from predyn.errors import InputError
from predyn.predict.evaluation import Phase, Support, rigid_contact_rows

__all__ = ["mirror_name", "support", "mirror_support", "make_phase", "phase_table", "build_phases", "end_instant", "swing_start",
           "phase_names", "duration_bounds"]

BALANCE = ("zmp", "flight")


def mirror_name(name):
    """The other side's name of a point, DOF or group (suffix _l <-> _r)."""
    if name.endswith("_l"):
        return name[:-2] + "_r"
    if name.endswith("_r"):
        return name[:-2] + "_l"
    return name


def _chain(model, frame):
    out = []
    while frame >= 0:
        out.append(frame)
        frame = model.joints[frame].parent
    return out


def support(model, side, points):
    """One foot's Support: its contact points, loaded on the points' frame nearest the root."""
    for p in points:
        model.point(p)  # raises with the known names
    frames = [model.point(p).frame for p in points]
    return Support(side, tuple(points), min(frames, key=lambda f: len(_chain(model, f))))


def mirror_support(model, sup):
    return support(model, "l" if sup.side == "r" else "r", [mirror_name(p) for p in sup.points])


def make_phase(name, u0, u1, supports, jacobians, balance=None, heights=None, reaction="split", touch_down=None):
    """A Phase with the non-redundant contact rows of its supports' points
    (jacobians: {point: (3, n_active)} at a generic posture); heights: {side: ground
    height under that foot (m)}, only the nonzero ones kept; reaction, touch_down: a
    double support's split (see the module's docstring)."""
    pts = [p for sp_ in supports for p in sp_.points]
    rows = rigid_contact_rows(jacobians, pts)
    balance = balance or ("zmp" if supports else "flight")
    hs = tuple(sorted((k, float(v)) for k, v in (heights or {}).items() if float(v) != 0.0))
    return Phase(name, u0, u1, tuple(supports), tuple((p, *rows[p]) for p in pts), balance, hs, reaction, touch_down)


def _other(side):
    return None if side is None else ("l" if side == "r" else "r")


def _mirrored_heights(phase, rise):
    """The heights of `phase` with the sides swapped, one step (rise, m) higher."""
    return {("l" if s == "r" else "r"): phase.height(s) + rise for s in ("l", "r")}


def phase_table(gait, groups, path, field="gait"):
    """The checked phase table of `gait`: [{name, start, end, contacts, balance}] with
    start/end the normalised times (rounded like the grid, so a node at a switch is found
    there). InputError (file, field, expectation) on a bad entry."""
    table = gait.get("phases")
    if not isinstance(table, list) or not table:
        raise InputError(path, f"{field}.phases", "a list of phases {name, duration, contacts}", table)
    out, u, names = [], 0.0, set()
    for k, ph in enumerate(table):
        where = f"{field}.phases.{k}"
        name = ph.get("name")
        if not isinstance(name, str) or not name or name in names:
            raise InputError(path, f"{where}.name", "a phase name not used by an earlier phase", name)
        names.add(name)
        dur, free = ph.get("duration"), None
        if isinstance(dur, dict):
            keys = {"initial", "min", "max"}
            if set(dur) != keys or not all(isinstance(dur[k], (int, float)) for k in keys) \
                    or not 0.0 < float(dur["min"]) <= float(dur["initial"]) <= float(dur["max"]) <= 1.0:
                raise InputError(path, f"{where}.duration", "a fraction of the step in (0, 1], or free: {initial, min, max} "
                                 "fractions with 0 < min <= initial <= max <= 1", dur)
            free, dur = (float(dur["min"]), float(dur["max"])), float(dur["initial"])
        if not isinstance(dur, (int, float)) or not 0.0 < float(dur) <= 1.0:
            raise InputError(path, f"{where}.duration", "a fraction of the step in (0, 1], or free: {initial, min, max}", dur)
        contacts = ph.get("contacts", [])
        for j, g in enumerate(contacts):
            if g not in groups:
                raise InputError(path, f"{where}.contacts.{j}", f"a contact group of contact_groups ({', '.join(groups)})", g)
            if not g.endswith(("_l", "_r")):
                raise InputError(path, f"{where}.contacts.{j}", "a contact group of one foot (name ending in _l or _r)", g)
        heights = dict(ph.get("heights_m", {}))
        for side, h in heights.items():
            if h == "rise":  # one riser up (gait.rise_m): a case changes the riser in one place
                heights[side] = h = float(gait.get("rise_m", 0.0))
            if side not in ("l", "r") or not isinstance(h, (int, float)):
                raise InputError(path, f"{where}.heights_m.{side}", "a height (m) of the ground under foot l or r, or 'rise'", h)
        balance = ph.get("balance", "zmp" if contacts else "flight")
        if balance not in BALANCE or (balance == "flight") != (not contacts):
            raise InputError(path, f"{where}.balance", "zmp for a phase with contacts, flight for one without", balance)
        reaction, touch_down = ph.get("reaction", "split"), ph.get("touch_down")
        sides = {g[-1] for g in contacts}
        if reaction not in ("split", "free"):
            raise InputError(path, f"{where}.reaction", "split (the book's two-step split) or free (each foot's own wrench)", reaction)
        if reaction == "free" and (sides != {"l", "r"} or touch_down not in ("l", "r")):
            raise InputError(path, f"{where}.touch_down", "with reaction: free, a double support (contacts of both feet) and "
                             "the foot that strikes at its start (l or r)", touch_down)
        if reaction == "free" and any(float(h) != 0.0 for h in heights.values()):
            # its rows (foot_cop, the free moments) are written for level ground
            raise InputError(path, f"{where}.heights_m", "level ground (no heights) with reaction: free", heights)
        end = round(u + float(dur), 12)
        out.append({"name": name, "start": u, "end": end, "contacts": list(contacts), "balance": balance,
                    "heights": {k: float(v) for k, v in heights.items()}, "reaction": reaction, "touch_down": touch_down,
                    "free": free})
        u = end
    if abs(u - 1.0) > 1e-9:
        raise InputError(path, f"{field}.phases", "durations that sum to 1 (fractions of the step)", round(u, 9))
    out[-1]["end"] = 1.0
    if not out[0]["contacts"]:
        raise InputError(path, f"{field}.phases.0.contacts", "the first phase in contact (the step starts at a foot strike)", [])
    return out


def duration_bounds(gait, groups, path):
    """Bounds (lo, hi) of each engine phase's duration as fractions of the case's T (a
    stride's: of the step's, halved), fixed phases lo = hi; None when every phase is fixed."""
    table = phase_table(gait, groups, path)
    if not any(ph["free"] for ph in table):
        return None
    steps = int(gait.get("steps", 1))
    out = [ph["free"] or (ph["end"] - ph["start"],) * 2 for ph in table]
    return [(lo / steps, hi / steps) for lo, hi in out * steps]


def phase_names(gait, steps=None):
    """Names of a gait's phases (a stride's second step: the same with suffix _2)."""
    names = [ph["name"] for ph in gait["phases"]]
    steps = int(gait.get("steps", 1)) if steps is None else steps
    return names + ([f"{n}_2" for n in names] if steps == 2 else [])


def build_phases(model, groups, gait, path, jacobians):
    """The engine's Phases of one step (or stride, `steps: 2`) from the task's table."""
    out = []
    for ph in phase_table(gait, groups, path):
        sups = []
        for side in ("l", "r"):
            pts = [p for g in ph["contacts"] if g.endswith("_" + side) for p in groups[g]]
            if pts:
                sups.append(support(model, side, pts))
        out.append(make_phase(ph["name"], ph["start"], ph["end"], sups, jacobians, ph["balance"], ph["heights"], ph["reaction"],
                              ph["touch_down"]))
    rise = float(gait.get("rise_m", 0.0))
    if int(gait.get("steps", 1)) == 2:
        # a stride: the step on [0, 1/2], then the same step with the sides swapped
        first = [dataclasses.replace(ph, start=round(ph.start / 2, 12), end=round(ph.end / 2, 12)) for ph in out]
        second = [make_phase(f"{ph.name}_2", round(0.5 + ph.start / 2, 12), round(0.5 + ph.end / 2, 12),
                             [mirror_support(model, sp_) for sp_ in ph.supports], jacobians, ph.balance,
                             _mirrored_heights(ph, rise), ph.reaction, _other(ph.touch_down)) for ph in out]
        out = first + second
    return out


def end_instant(model, phases, jacobians, rise=0.0):
    """The instant u = 1: the other foot strikes as the first phase's did (the mirror of
    the start; book Table 7.2, last column, for walking). The NLP has no rows there (the
    state at T is the mirror of the state at 0); the tables use it at u = 1. A stride
    ends as it starts (shifted by two steps)."""
    first = phases[0]
    if phases[-1].name.endswith("_2"):  # (a stride of stairs would end 2 rises up)
        return dataclasses.replace(first, name="heel_strike", start=1.0, end=1.0,
                                   heights=tuple((k, v + 2 * rise) for k, v in first.heights))
    return make_phase("heel_strike", 1.0, 1.0, [mirror_support(model, sp_) for sp_ in first.supports], jacobians, first.balance,
                      _mirrored_heights(first, rise), first.reaction, _other(first.touch_down))


def swing_start(phases, side):
    """Normalised time at which the foot `side` ('l'/'r') leaves the ground for the last
    time in the step: the end of the last phase with a contact of that side (0 when it is
    off the ground from the start, as in running's flight)."""
    last = [ph.end for ph in phases if any(s.side == side for s in ph.supports)]
    return max(last) if last else 0.0
