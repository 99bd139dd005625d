"""Terms of the box-lifting task (book 8.5.3, FORMULATION sec. 10), in the catalogue
(predyn.predict.catalogue): static start and end, hands on the handles with the hand axes along
the box, constant hand distance, the vision cone and box-body collision avoidance. The
carried box (predyn.predict.carried.CarriedBox) and its start and end placements come from
the task (TermContext.task: 'box', 'box_positions')."""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from predyn.predict.term_base import Term, _common, register


@register
@dataclass
class Rest(Term):
    """The body at rest (book eq. 8.24): joint velocities (rad/s, m/s) of every active
    DOF zero at the term's time; with `accelerations`, the accelerations too."""

    kind = "rest"
    modes = ("endpoint",)
    schema_props = {"accelerations": {"type": "boolean"}}
    accelerations: bool = False

    @classmethod
    def from_spec(cls, spec, ctx):
        return cls(**_common(spec), accelerations=bool(spec.get("accelerations", False)))

    def value(self, nodes):
        d = nodes[0]
        na = len(d.body.active)
        return d.y[na : 3 * na] if self.accelerations else d.y[na : 2 * na]

    def bounds(self, nodes):
        return 0.0, 0.0, 1.0


@register
@dataclass
class HandGrip(Term):
    """Both hands on the handles of the box at one of its placements (book eq. 8.21,
    8.23): hand points at the handles (m, 3 rows per hand), each palm normal along the
    box's width, pointing at the box (normal . x = normal . y = 0); with
    `fingers_along_handle`, the fingers horizontal too (tangent . y = 0, book Fig. 8.8:
    a rigid grasp, which the wrists' range allows at one end of a floor-to-chest lift
    only)."""

    kind = "hand_grip"
    modes = ("endpoint",)
    schema_props = {"box_at": {"enum": ["start", "end"]}, "tolerance_m": {"type": "number", "minimum": 0},
                    "fingers_along_handle": {"type": "boolean"}}
    box: object = None
    targets: dict = field(default_factory=dict)  # side -> (3,) global m
    tolerance: float = 0.0
    fingers: bool = False

    @classmethod
    def from_spec(cls, spec, ctx):
        box = ctx.task.require("box", cls.kind)
        where = spec.get("box_at", spec.get("at", "start"))
        return cls(**_common(spec), box=box, targets=box.handle_targets(ctx.task.require("box_positions", cls.kind)[where]),
                   tolerance=float(spec.get("tolerance_m", 0.0)), fingers=bool(spec.get("fingers_along_handle", False)))

    def value(self, nodes):
        d = nodes[0]
        rows = []
        for side, point in (("r", self.box.hand_r), ("l", self.box.hand_l)):
            rows.append(d.position(point) - ca.DM(self.targets[side]))
            n, t = self.box.hand_axes(d, side)
            rows += [n[0], n[1]] + ([t[1]] if self.fingers else [])
        return ca.vertcat(*rows)

    def bounds(self, nodes):
        tol = np.array(([self.tolerance] * 3 + [0.0] * (3 if self.fingers else 2)) * 2)
        return -tol, tol, 1.0


@register
@dataclass
class HandDistance(Term):
    """The grip while carrying: the distance between the hand points (m) equal to the
    box's width within a tolerance, and each palm normal within max_palm_angle_deg of the
    box's width axis, pointing at the box (rows: the cosines). With max_roll_deg, the
    hand line within that angle of the horizontal (row: its vertical component over its
    length, the sine of the box's roll): the box turns with the hand line, and without it
    box_9kg carried the box rolled by up to 33 deg, one hand 28 cm above the other."""

    kind = "hand_distance"
    schema_props = {"tolerance_m": {"type": "number", "minimum": 0}, "max_palm_angle_deg": {"type": "number", "minimum": 0, "maximum": 90},
                    "max_roll_deg": {"type": "number", "minimum": 0, "maximum": 90}}
    box: object = None
    tolerance: float = 0.0
    max_palm_angle: float = 30.0
    max_roll: float | None = None

    @classmethod
    def from_spec(cls, spec, ctx):
        roll = spec.get("max_roll_deg")
        return cls(**_common(spec), box=ctx.task.require("box", cls.kind), tolerance=float(spec.get("tolerance_m", 0.001)),
                   max_palm_angle=float(spec.get("max_palm_angle_deg", 30.0)), max_roll=None if roll is None else float(roll))

    def value(self, nodes):
        d = nodes[0]
        _, rot = self.box.pose(d)
        n_r, _ = self.box.hand_axes(d, "r")
        n_l, _ = self.box.hand_axes(d, "l")
        line = d.position(self.box.hand_r) - d.position(self.box.hand_l)
        dist = ca.norm_2(line)
        rows = [dist, -ca.dot(n_r, rot[:, 2]), ca.dot(n_l, rot[:, 2])]
        return ca.vertcat(*rows, *([line[1] / dist] if self.max_roll is not None else []))

    def bounds(self, nodes):
        w, c = self.box.width, np.cos(np.deg2rad(self.max_palm_angle))
        lo, hi = [w - self.tolerance, c, c], [w + self.tolerance, 1.0, 1.0]
        if self.max_roll is not None:
            sr = np.sin(np.deg2rad(self.max_roll))
            lo, hi = [*lo, -sr], [*hi, sr]
        return np.array(lo), np.array(hi), 1.0


@register
@dataclass
class Vision(Term):
    """The box's centre inside the vision cone (book eq. 8.20): the angle between the
    eye vector (the head's forward axis at the eye point, from the neutral posture) and
    the vector from the eye to the box centre within [min_angle_deg, max_angle_deg];
    rows are the cosine of that angle."""

    kind = "vision"
    schema_props = {"min_angle_deg": {"type": "number", "minimum": 0}, "max_angle_deg": {"type": "number", "exclusiveMinimum": 0},
                    "eye": {"type": "string"}}
    box: object = None
    eye: str = "eye"
    forward_local: tuple = (1.0, 0.0, 0.0)
    angles: tuple = (0.0, 45.0)

    @classmethod
    def from_spec(cls, spec, ctx):
        model, dyn = ctx.model, ctx.body.dyn
        eye = spec.get("eye", "eye")
        frame = model.point(eye).frame
        rot = np.asarray(dyn.frames(model.neutral)[1])[:, frame].reshape(3, 3, order="F")
        lo, hi = float(spec.get("min_angle_deg", 0.0)), float(spec.get("max_angle_deg", 45.0))
        if hi <= lo:
            raise ValueError(f"vision cone: max_angle_deg {hi} must exceed min_angle_deg {lo}")
        return cls(**_common(spec), box=ctx.task.require("box", cls.kind), eye=eye, forward_local=tuple(rot.T @ np.array([1.0, 0.0, 0.0])), angles=(lo, hi))

    def value(self, nodes):
        d = nodes[0]
        frame = d.body.model.point(self.eye).frame
        e = ca.mtimes(d.rotation(frame), ca.DM(self.forward_local))
        centre, _ = self.box.pose(d)
        v = centre - d.position(self.eye)
        return ca.dot(e, v) / ca.norm_2(v)

    def bounds(self, nodes):
        lo, hi = np.deg2rad(self.angles)
        return np.cos(hi), np.cos(lo), 1.0


FACES = {"front": (0, 1.0), "rear": (0, -1.0), "top": (1, 1.0), "bottom": (1, -1.0), "right": (2, 1.0), "left": (2, -1.0)}


@register
@dataclass
class BoxClearance(Term):
    """Collision avoidance of the box with spheres on the body (book eq. 8.22): each
    sphere (centre: a model point, or the midpoint of two, e.g. the shank between knee
    and ankle; radius r, m) stays outside the box: with u the centre in the box frame and
    s_f the signed distances beyond the sphere's `faces` (rear: -u_x - d/2, top: u_y -
    h/2, bottom, front, right, left), a sphere is clear when max_f s_f >= r. The row is a
    smooth lower bound of that max, softmax_k(s) - ln(n_f)/k - r >= 0 (m; log-sum-exp of
    sharpness k, 1/m), so a satisfied row never lets a sphere in (it gives up at most
    ln(n_f)/k). The default face is the rear one alone (the body is behind the box: a
    half-space, smooth); a sphere the box may pass over (a knee at a low box) lists
    [rear, top] (a disjunction, harder for the solver)."""

    kind = "box_clearance"
    schema_props = {"spheres": {"type": "array", "items": {"type": "object", "required": ["points", "radius_m"],
                                                           "properties": {"name": {"type": "string"},
                                                                          "points": {"type": "array", "items": {"type": "string"}, "minItems": 1, "maxItems": 2},
                                                                          "radius_m": {"type": "number", "minimum": 0},
                                                                          "faces": {"type": "array", "minItems": 1, "items": {"enum": list(FACES)}}},
                                                           "additionalProperties": False}},
                    "sharpness_per_m": {"type": "number", "exclusiveMinimum": 0},
                    "min_clearance_m": {"type": "number", "minimum": 0,
                                        "description": "clearance held at the constraint points (m), so that between them it stays >= 0"}}
    box: object = None
    spheres: tuple = ()  # (name, points, radius, faces)
    sharpness: float = 200.0
    min_clearance: float = 0.0

    @classmethod
    def from_spec(cls, spec, ctx):
        spheres = []
        for s in spec["spheres"]:
            for p in s["points"]:
                ctx.model.point(p)  # raises with the known names
            spheres.append((s.get("name", "+".join(s["points"])), tuple(s["points"]), float(s["radius_m"]), tuple(s.get("faces", ["rear"]))))
        return cls(**_common(spec), box=ctx.task.require("box", cls.kind), spheres=tuple(spheres), sharpness=float(spec.get("sharpness_per_m", 200.0)),
                   min_clearance=float(spec.get("min_clearance_m", 0.0)))

    @staticmethod
    def centre(d, points):
        return sum((d.position(p) for p in points), ca.SX.zeros(3)) / len(points)

    def value(self, nodes):
        d = nodes[0]
        c, rot = self.box.pose(d)
        half = 0.5 * np.asarray(self.box.size)
        k = self.sharpness
        rows = []
        for _, points, r, faces in self.spheres:
            u = ca.mtimes(rot.T, self.centre(d, points) - c)
            s = [FACES[f][1] * u[FACES[f][0]] - half[FACES[f][0]] for f in faces]
            rows.append(s[0] - r if len(s) == 1 else ca.logsumexp(k * ca.vertcat(*s)) / k - np.log(len(s)) / k - r)
        return ca.vertcat(*rows)

    def bounds(self, nodes):
        return self.min_clearance, np.inf, 1.0
