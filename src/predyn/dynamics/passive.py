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

__all__ = ["PassiveEntry", "PassiveJointMoments", "load_passive_moments"]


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

    def moment(self, q, qd, exp=np.exp):
        th, thd = self.sign * q, self.sign * qd
        k1, k2, k3, k4 = self.k
        m_ref = k1 * exp(k2 * (th - self.upper)) + k3 * exp(k4 * (th - self.lower)) - self.damping * thd
        return self.sign * m_ref


@dataclass(frozen=True)
class PassiveJointMoments:
    """Immutable per-model set of passive moments (model/data split: no state).
    `torque(q, qd)` -> (n,) generalized forces (N m) on every DOF (zero where none is
    defined); q, qd: (n,) numpy arrays or CasADi SX/MX."""

    ndof: int
    entries: tuple

    @property
    def dofs(self):
        return tuple(e.dof for e in self.entries)

    def torque(self, q, qd):
        if isinstance(q, (ca.SX, ca.MX, ca.DM)):
            out = [ca.SX(0.0) if isinstance(q, ca.SX) else 0.0] * self.ndof
            for e in self.entries:
                out[e.dof] = e.moment(q[e.dof], qd[e.dof], exp=ca.exp)
            return ca.vertcat(*out)
        q, qd = np.asarray(q, float), np.asarray(qd, float)
        out = np.zeros(q.shape)
        for e in self.entries:
            out[e.dof] = e.moment(q[e.dof], qd[e.dof])
        return out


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
    for k, row in enumerate(table["dofs"]):
        for pat in row["dofs"]:
            hits = [i for i, n in enumerate(names) if fnmatch.fnmatch(n, pat)]
            if not hits:
                raise InputError(table_path, f"dofs.{k}.dofs", f"a pattern matching a DOF of model {model.name}", pat)
            for i in hits:
                if i in seen:
                    raise InputError(table_path, f"dofs.{k}.dofs", f"each DOF once (also in dofs.{seen[i]})", names[i])
                seen[i] = k
                lo, hi = (np.deg2rad(float(v)) for v in row["theta_deg"])
                entries.append(PassiveEntry(i, tuple(float(v) for v in row["k"]), lo, hi, float(row.get("sign", 1.0)),
                                            damping, str(table.get("source", ""))))
    return PassiveJointMoments(model.ndof, tuple(sorted(entries, key=lambda e: e.dof)))
