"""Immutable skeleton: joints in a tree (DH parameters), link inertias, named points.

All quantities are SI after loading (rad, m, kg, kg m^2). The model is immutable;
per-evaluation data (states, loads) live in the dynamics functions' arguments.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from predyn.errors import InputError
from predyn.model.gravity import STANDARD_GRAVITY
from predyn.schemas import read_yaml, validate


@dataclass(frozen=True)
class Link:
    """Rigid body attached to a joint's frame.

    mass: kg; com: (3,) m in the joint frame; inertia_com: (3, 3) kg m^2 about the COM.
    """

    mass: float = 0.0
    com: tuple = (0.0, 0.0, 0.0)
    inertia_com: tuple = ((0.0,) * 3,) * 3
    segment: str | None = None

    @property
    def inertia_origin(self):
        """(3, 3) inertia tensor about the frame origin (parallel-axis theorem), kg m^2."""
        c = np.asarray(self.com, float)
        return np.asarray(self.inertia_com, float) + self.mass * (c @ c * np.eye(3) - np.outer(c, c))

    @property
    def pseudo_inertia(self):
        """(4, 4) pseudo-inertia J = integral of [r;1][r;1]^T dm about the frame origin."""
        i_o = self.inertia_origin
        j = np.zeros((4, 4))
        j[:3, :3] = 0.5 * np.trace(i_o) * np.eye(3) - i_o
        j[:3, 3] = j[3, :3] = self.mass * np.asarray(self.com, float)
        j[3, 3] = self.mass
        return j


@dataclass(frozen=True)
class Joint:
    """One DOF. Angles in rad, lengths in m. `parent` is an index into Skeleton.joints or -1."""

    name: str
    index: int
    parent: int
    type: str  # "revolute" | "prismatic"
    origin: tuple  # (4, 4) fixed transform before the DH transform
    theta: float
    d: float
    a: float
    alpha: float
    lower: float
    upper: float
    neutral: float
    link: Link
    anatomical: dict | None = None

    @property
    def revolute(self):
        return self.type == "revolute"

    @property
    def frozen(self):
        return self.lower == self.upper


@dataclass(frozen=True)
class Point:
    """Named point fixed to a joint frame: position (3,) m in that frame."""

    name: str
    frame: int
    position: tuple
    kind: str = "landmark"


@dataclass(frozen=True)
class Skeleton:
    name: str
    joints: tuple
    points: tuple = ()
    gravity: tuple = (0.0, -STANDARD_GRAVITY, 0.0)
    description: str = ""
    source: str = ""
    digest: str = field(default="", compare=False)
    dof_groups: dict = field(default_factory=dict, compare=False)

    def dof_group(self, name):
        """The DOF names of the model's group `name` (its file's dof_groups)."""
        try:
            return list(self.dof_groups[name])
        except KeyError:
            raise KeyError(
                f"model {self.name}: no DOF group {name!r} (groups: {', '.join(self.dof_groups) or 'none'})"
            ) from None

    @property
    def gravity_magnitude(self):
        """|gravity| in m/s^2 (body weight = total_mass * gravity_magnitude)."""
        return float(np.linalg.norm(self.gravity))

    @property
    def ndof(self):
        return len(self.joints)

    @property
    def dof_names(self):
        return [j.name for j in self.joints]

    def joint_index(self, name):
        for j in self.joints:
            if j.name == name:
                return j.index
        raise KeyError(f"model {self.name}: no joint named {name!r}")

    def point(self, name):
        for p in self.points:
            if p.name == name:
                return p
        raise KeyError(f"model {self.name}: no point named {name!r}")

    def children(self, i):
        return [j.index for j in self.joints if j.parent == i]

    @property
    def lower(self):
        return np.array([j.lower for j in self.joints])

    @property
    def upper(self):
        return np.array([j.upper for j in self.joints])

    @property
    def neutral(self):
        return np.array([j.neutral for j in self.joints])

    @property
    def total_mass(self):
        return sum(j.link.mass for j in self.joints)


def _rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def _inertia_matrix(values):
    v = list(values) + [0.0] * (6 - len(values))
    ixx, iyy, izz, ixy, ixz, iyz = v
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


def model_from_dict(data, file="<dict>"):
    """Build a Skeleton from a dict in the skeleton file format (validated against the schema).

    Joints may be listed in any order; they are stored parents-first.
    """
    validate(data, "skeleton", file)
    unit = data.get("angle_unit", "deg")
    ang = np.pi / 180.0 if unit == "deg" else 1.0
    raw = data["joints"]
    names = [j["name"] for j in raw]
    for k, n in enumerate(names):
        if names.index(n) != k:
            raise InputError(file, f"joints.{k}.name", "unique joint names", n)
    # parents-first order (stable): repeatedly take joints whose parent is placed
    order, placed = [], set()
    while len(order) < len(raw):
        progressed = False
        for k, j in enumerate(raw):
            par = j.get("parent")
            if k not in order and (par is None or par in placed):
                if par is not None and par not in names:
                    break
                order.append(k)
                placed.add(j["name"])
                progressed = True
        if not progressed:
            bad = [k for k in range(len(raw)) if k not in order][0]
            par = raw[bad].get("parent")
            what = "the name of another joint (no cycles)"
            raise InputError(file, f"joints.{bad}.parent", what, par)
    new_index = {raw[k]["name"]: i for i, k in enumerate(order)}
    joints = []
    for i, k in enumerate(order):
        j = raw[k]
        rev = j["type"] == "revolute"
        scale = ang if rev else 1.0
        lo, hi = (float(v) * scale for v in j["limits"])
        if lo > hi:
            raise InputError(file, f"joints.{k}.limits", "lower <= upper", j["limits"])
        neutral = float(j.get("neutral", 0.0)) * scale
        if not lo - 1e-12 <= neutral <= hi + 1e-12:
            raise InputError(file, f"joints.{k}.neutral", f"within limits {j['limits']}", j.get("neutral"))
        origin = np.eye(4)
        if "origin" in j:
            origin[:3, 3] = j["origin"].get("xyz", [0, 0, 0])
            origin[:3, :3] = _rpy_matrix(*(np.asarray(j["origin"].get("rpy", [0, 0, 0]), float) * ang))
        lk = j.get("link", {"mass": 0.0})
        inertia = _inertia_matrix(lk.get("inertia", [0, 0, 0]))
        if np.linalg.eigvalsh(inertia).min() < -1e-12:
            raise InputError(file, f"joints.{k}.link.inertia", "a positive semi-definite tensor", lk.get("inertia"))
        link = Link(
            mass=float(lk["mass"]),
            com=tuple(float(c) for c in lk.get("com", (0, 0, 0))),
            inertia_com=tuple(map(tuple, inertia)),
            segment=lk.get("segment"),
        )
        anat = j.get("anatomical")
        if anat is not None:
            anat = {"name": anat["name"], "sign": anat["sign"], "zero": float(anat.get("zero", 0.0)) * scale}
        dh = j["dh"]
        joints.append(
            Joint(
                name=j["name"],
                index=i,
                parent=-1 if j.get("parent") is None else new_index[j["parent"]],
                type=j["type"],
                origin=tuple(map(tuple, origin)),
                theta=float(dh.get("theta", 0.0)) * ang,
                d=float(dh.get("d", 0.0)),
                a=float(dh["a"]),
                alpha=float(dh["alpha"]) * ang,
                lower=lo,
                upper=hi,
                neutral=neutral,
                link=link,
                anatomical=anat,
            )
        )
    points = []
    for k, p in enumerate(data.get("points", [])):
        if p["frame"] not in new_index:
            raise InputError(file, f"points.{k}.frame", "the name of a joint frame", p["frame"])
        points.append(Point(p["name"], new_index[p["frame"]], tuple(map(float, p["position"])), p.get("kind", "landmark")))
    groups = {}
    for g, members in (data.get("dof_groups") or {}).items():
        bad = [d for d in members if d not in new_index]
        if bad:
            raise InputError(file, f"dof_groups.{g}", "names of the model's joints", bad[:3])
        groups[g] = tuple(members)
    digest = hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()[:16]
    return Skeleton(
        name=data["name"],
        joints=tuple(joints),
        points=tuple(points),
        gravity=tuple(float(g) for g in data.get("gravity", (0.0, -STANDARD_GRAVITY, 0.0))),
        description=data.get("description", ""),
        source=data.get("source", ""),
        digest=digest,
        dof_groups=groups,
    )


def load_model(path):
    """Read and validate a skeleton YAML file (see schemas/skeleton.schema.yaml)."""
    path = Path(path)
    data = read_yaml(path)
    if not isinstance(data, dict):
        raise InputError(path, "<top level>", "a mapping with name and joints", type(data).__name__)
    return model_from_dict(data, file=path)
