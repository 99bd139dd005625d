"""Passive joint moments: what ligaments, joint capsules and stretched passive tissue carry
without muscle activation, so that the torques a task's effort pays for are the active
ones (tau_active = tau - tau_passive).

Form (per DOF, in the coefficients' own reference coordinate theta = sign * q, rad):

    M_ref(theta, theta_dot) = k1 exp(k2 (theta - theta_upper)) + k3 exp(k4 (theta - theta_lower))
                              - damping * theta_dot                                 [N m]

the double-exponential joint-limit moments of Anderson's (1999) thesis as used by Falisse
et al. (2019, J R Soc Interface 16:20190402; their PassiveMomentsData), with a linear damping
(0.1 N m s/rad there). The moment acting on the model's DOF is M = sign * M_ref (a
generalized force in the direction of +q). Coefficients are data
(config/passive/*.yaml, schema `passive_moments`); this module is the formula.
"""

from __future__ import annotations

import fnmatch
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from predyn.errors import InputError

__all__ = ["PassiveEntry", "RienerEdrichLeg", "PassiveJointMoments", "load_passive_moments"]


@dataclass(frozen=True)
class PassiveEntry:
    """One DOF's passive moment. k: (k1 N m, k2 1/rad, k3 N m, k4 1/rad); lower/upper: the
    reference coordinate's theta_lower, theta_upper (rad); sign: q_ref = sign * q_model;
    damping: N m s/rad; source: the coefficient set's name."""

    dof: int
    k: tuple
    lower: float
    upper: float
    sign: float
    damping: float
    source: str = ""
    chain: tuple = ()  # further DOFs whose angles add to this one's (a serial chain that
    # shares one passive structure, e.g. the four spine joints for the lumbar set): the
    # moment is of the summed angle and acts on each of them

    def moment(self, q, qd, exp=np.exp):
        th, thd = self.sign * q, self.sign * qd
        k1, k2, k3, k4 = self.k
        m_ref = k1 * exp(k2 * (th - self.upper)) + k3 * exp(k4 * (th - self.lower)) - self.damping * thd
        return self.sign * m_ref


@dataclass(frozen=True)
class RienerEdrichLeg:
    """One leg's passive hip flexion, knee flexion and ankle dorsiflexion moments (N m) of
    Riener & Edrich (1999, J Biomech 32:539), which couple the joints through the
    biarticular muscles' passive tissue (angles h, k, a in deg: hip flexion, knee flexion,
    ankle dorsiflexion, each + in the model's sense):

        M_hip   = exp(1.4655 - 0.0034 k - 0.0750 h) - exp(1.3403 - 0.0226 k + 0.0305 h) + 8.072
        M_knee  = exp(1.800 + 0.0460 a - 0.0352 k + 0.0217 h)
                  - exp(-3.971 + 0.0004 a + 0.0495 k - 0.0128 h) - 4.820 + exp(2.220 - c_hyper k)
        M_ankle = exp(-7.9763 - 0.1949 a + 0.0008 k) - exp(2.1016 + 0.0843 a - 0.0176 k) + 1.792

    (+ = a moment toward flexion / dorsiflexion), minus the damping times each rate.
    `coefficients` holds the numbers as the table file gives them."""

    hip: int
    knee: int
    ankle: int
    coefficients: dict
    damping: float = 0.0

    def moments(self, q, qd, exp=np.exp):
        """(hip, knee, ankle) moments (N m) from q, qd (rad, rad/s) of the whole model."""
        d = 180.0 / np.pi
        h, k, a = q[self.hip] * d, q[self.knee] * d, q[self.ankle] * d
        c = self.coefficients
        hip = exp(c["hip"][0] + c["hip"][1] * k + c["hip"][2] * h) - exp(c["hip"][3] + c["hip"][4] * k + c["hip"][5] * h) + c["hip"][6]
        kn = c["knee"]
        knee = (exp(kn[0] + kn[1] * a + kn[2] * k + kn[3] * h) - exp(kn[4] + kn[5] * a + kn[6] * k + kn[7] * h) + kn[8]
                + exp(kn[9] + kn[10] * k))
        an = c["ankle"]
        ankle = exp(an[0] + an[1] * a + an[2] * k) - exp(an[3] + an[4] * a + an[5] * k) + an[6]
        return (hip - self.damping * qd[self.hip], knee - self.damping * qd[self.knee], ankle - self.damping * qd[self.ankle])


@dataclass(frozen=True)
class PassiveJointMoments:
    """Immutable per-model set of passive moments (model/data split: no state).
    `torque(q, qd)` -> (n,) generalized forces (N m) on every DOF (zero where none is
    defined); q, qd: (n,) numpy arrays or CasADi SX/MX."""

    ndof: int
    entries: tuple
    legs: tuple = ()  # RienerEdrichLeg: coupled hip/knee/ankle moments

    @property
    def dofs(self):
        return (tuple(i for e in self.entries for i in (e.dof, *e.chain))
                + tuple(i for g in self.legs for i in (g.hip, g.knee, g.ankle)))

    def torque(self, q, qd):
        symbolic = isinstance(q, (ca.SX, ca.MX, ca.DM))
        if symbolic:
            out = [ca.SX(0.0) if isinstance(q, ca.SX) else 0.0] * self.ndof
        else:
            q, qd = np.asarray(q, float), np.asarray(qd, float)
            out = np.zeros(q.shape)
        exp = ca.exp if symbolic else np.exp
        for e in self.entries:
            idx = (e.dof, *e.chain)
            m = e.moment(sum(q[i] for i in idx), sum(qd[i] for i in idx), exp=exp)
            for i in idx:
                out[i] = m
        for g in self.legs:
            for i, m in zip((g.hip, g.knee, g.ankle), g.moments(q, qd, exp=exp)):
                out[i] = m
        return ca.vertcat(*out) if symbolic else out


def load_passive_moments(spec, model, path, field="passive_moments", root="."):
    """PassiveJointMoments of a task's `passive_moments` entry: {table: file (relative to
    root), damping_Nms_per_rad: number (optional: overrides the table's)}. The table
    (YAML: source, citation, dofs: [{dofs: [patterns], k: [4], theta_deg: [lower, upper],
    sign: +-1}]) names each set of model DOFs by shell patterns; a pattern that matches no
    DOF of the model is an error (file, field, pattern)."""
    from predyn.schemas import read_yaml, validate

    table_path = Path(root) / spec["table"]
    if not table_path.is_file():
        raise InputError(path, f"{field}.table", "an existing passive-moment table (YAML)", str(table_path))
    table = read_yaml(table_path)
    validate(table, "passive_moments", table_path)
    damping = float(spec.get("damping_Nms_per_rad", table.get("damping_Nms_per_rad", 0.0)))
    names = model.dof_names
    entries, seen = [], {}
    legs = []
    for k, leg in enumerate(table.get("riener_edrich_legs", [])):
        idx = {}
        for role in ("hip", "knee", "ankle"):
            if leg[role] not in names:
                raise InputError(table_path, f"riener_edrich_legs.{k}.{role}", f"a DOF of model {model.name}", leg[role])
            idx[role] = names.index(leg[role])
            if idx[role] in seen:
                raise InputError(table_path, f"riener_edrich_legs.{k}.{role}", "each DOF once", leg[role])
            seen[idx[role]] = f"riener_edrich_legs.{k}"
        legs.append(RienerEdrichLeg(idx["hip"], idx["knee"], idx["ankle"], dict(table["riener_edrich"]), damping))
    for k, row in enumerate(table.get("dofs", [])):
        matched = []
        for pat in row["dofs"]:
            hits = [i for i, n in enumerate(names) if fnmatch.fnmatch(n, pat)]
            if not hits:
                raise InputError(table_path, f"dofs.{k}.dofs", f"a pattern matching a DOF of model {model.name}", pat)
            for i in hits:
                if i in seen:
                    raise InputError(table_path, f"dofs.{k}.dofs", f"each DOF once (also in {seen[i]})", names[i])
                seen[i] = f"dofs.{k}"
                matched.append(i)
        lo, hi = (np.deg2rad(float(v)) for v in row["theta_deg"])
        make = lambda i, chain=(): PassiveEntry(i, tuple(float(v) for v in row["k"]), lo, hi,  # noqa: E731
                                                float(row.get("sign", 1.0)), damping, str(table.get("source", "")), chain)
        if row.get("summed", False):
            entries.append(make(matched[0], tuple(matched[1:])))
        else:
            entries += [make(i) for i in matched]
    return PassiveJointMoments(model.ndof, tuple(sorted(entries, key=lambda e: e.dof)), tuple(legs))
