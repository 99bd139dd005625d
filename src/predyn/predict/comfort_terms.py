"""Comfort terms of the whole-body catalogue: the book's musculoskeletal discomfort
(Xiang, Arora & Abdel-Malek 2019, sec. 3.7.4, eqs. 3.12-3.15; Marler et al. 2005;
FORMULATION sec. 8) as a term of a motion task.

    f_discomfort(q) = (1/G) sum_i [ gamma_i dq_i^2 + G QU_i + G QL_i ],
    dq_i = (q_i - qN_i) / (qU_i - qL_i)                                   (eq. 3.12)
    QU_i = (0.5 sin(5 (qU_i - q_i) / (qU_i - qL_i) + 1.571) + 0.5)^100     (eq. 3.14)
    QL_i = (0.5 sin(5 (q_i - qL_i) / (qU_i - qL_i) + 1.571) + 0.5)^100     (eq. 3.15)

with qN the model's neutral posture, qL, qU its joint limits, G = 1e6. The book prints
"+ 1" inside the penalty's bracket; that contradicts its Fig. 3.6 and its own text (the
penalty is zero until a joint is within 10 % of its range from a limit and reaches 1 at the
limit, so G QU lies in [0, G]); "+ 0.5" is the form with those properties, as in
predyn.posture.problem. The squared deviation is eq. 3.13 as the text describes it ("each
term (dq_norm)^2 acts as an individual objective"; the print lost the square).

As a cost (mode `cost`: weight x integral over T of the sum of the value's squares) the
value is the residual vector whose squares sum to f_discomfort at the node:
[sqrt(gamma_i / G) dq_i; sqrt(QU_i); sqrt(QL_i)], so the cost is the integral of the
book's posture measure over the motion and a Gauss-Newton Hessian of it is exact in the
deviations. Only this module's base (predyn.predict.term_base) is imported.
"""

from __future__ import annotations

import fnmatch
from dataclasses import dataclass

import casadi as ca
import numpy as np

from predyn.predict.term_base import Term, _common, register

__all__ = ["Discomfort", "discomfort_value"]


def discomfort_value(q, neutral, lower, upper, gamma, G=1.0e6, limit_penalty=True):
    """The book's discomfort (eq. 3.13) of joint values q (numpy, rad): the closed form the
    term's squared residuals sum to."""
    q, qn, lo, hi, g = (np.asarray(a, float) for a in (q, neutral, lower, upper, gamma))
    rng = hi - lo
    f = np.sum(g * ((q - qn) / rng) ** 2) / G
    if limit_penalty:
        f += np.sum((0.5 * np.sin(5.0 * (hi - q) / rng + 1.571) + 0.5) ** 100)
        f += np.sum((0.5 * np.sin(5.0 * (q - lo) / rng + 1.571) + 0.5) ** 100)
    return float(f)


@register
@dataclass
class Discomfort(Term):
    """Musculoskeletal discomfort of the selected active DOFs (book sec. 3.7.4, eq. 3.13):
    squared deviations from the neutral posture normalised by the joint range, weighted by
    gamma_i / G, plus the joint-limit penalties (~0 until a joint is within 10 % of its
    range from a limit, 1 at the limit). cost only."""

    kind = "discomfort"
    modes = ("cost",)
    schema_props = {
        "dofs": {"type": "array", "items": {"type": "string"}, "minItems": 1,
                 "description": "active DOFs (name patterns; each must match one); default all active revolute DOFs"},
        "weights": {"oneOf": [{"type": "number", "minimum": 0},
                              {"type": "object", "additionalProperties": {"type": "number", "minimum": 0}}],
                    "description": "gamma_i (book Table 3.3): one number, or DOF pattern -> number (first match; others 1)"},
        "G": {"type": "number", "exclusiveMinimum": 0, "description": "the book's G (default 1e6)"},
        "limit_penalty": {"type": "boolean", "description": "the joint-limit penalty terms QU, QL (default true)"},
    }
    index: tuple = ()  # model DOF indices
    dof_names: tuple = ()
    neutral: np.ndarray | None = None
    lower: np.ndarray | None = None
    upper: np.ndarray | None = None
    gamma: np.ndarray | None = None
    G: float = 1.0e6
    limit_penalty: bool = True

    @classmethod
    def from_spec(cls, spec, ctx):
        model = ctx.model
        active = [i for i in ctx.body.active if model.joints[i].revolute and not model.joints[i].frozen]
        names = [model.joints[i].name for i in active]
        if "dofs" in spec:
            sel = []
            for pat in spec["dofs"]:
                hits = [i for i, n in zip(active, names) if fnmatch.fnmatch(n, pat)]
                if not hits:
                    raise ValueError(f"discomfort: dofs pattern {pat!r} matches no active revolute DOF")
                sel += [i for i in hits if i not in sel]
            active = sorted(sel)
        if not active:
            raise ValueError("discomfort: no active revolute DOF selected")
        joints = [model.joints[i] for i in active]
        lower = np.array([j.lower for j in joints], float)
        upper = np.array([j.upper for j in joints], float)
        if np.any(upper <= lower):
            raise ValueError("discomfort: a selected DOF has no range")
        w = spec.get("weights", 1.0)
        if isinstance(w, dict):
            gamma = np.array([next((float(v) for p, v in w.items() if fnmatch.fnmatch(j.name, p)), 1.0) for j in joints])
        else:
            gamma = np.full(len(joints), float(w))
        return cls(**_common(spec), index=tuple(active), dof_names=tuple(j.name for j in joints),
                   neutral=np.array([j.neutral for j in joints], float), lower=lower, upper=upper, gamma=gamma,
                   G=float(spec.get("G", 1.0e6)), limit_penalty=bool(spec.get("limit_penalty", True)))

    def value(self, nodes):
        d = nodes[0]
        q = ca.vertcat(*[d.q[i] for i in self.index])
        rng = ca.DM(self.upper - self.lower)
        dq = (q - ca.DM(self.neutral)) / rng
        parts = [ca.DM(np.sqrt(self.gamma / self.G)) * dq]
        if self.limit_penalty:
            # sqrt of (0.5 sin(.) + 0.5)^100; the bracket is in [0, 1]
            parts.append((0.5 * ca.sin(5.0 * (ca.DM(self.upper) - q) / rng + 1.571) + 0.5) ** 50)
            parts.append((0.5 * ca.sin(5.0 * (q - ca.DM(self.lower)) / rng + 1.571) + 0.5) ** 50)
        return ca.vertcat(*parts)

    def labels(self, n):
        names = [f"{k}:{n_}" for k in (("dev", "upper", "lower") if self.limit_penalty else ("dev",)) for n_ in self.dof_names]
        return names if len(names) == n else super().labels(n)
