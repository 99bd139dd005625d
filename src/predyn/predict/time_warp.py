"""Free phase durations: physical time as a smooth, monotone function of the normalised time.

The engine's splines live on u in [0, 1] and a task's phases on fixed u-intervals
[u_i, u_{i+1}]. With free phase durations the physical time is

    t(u) = int_0^u s(v) dv,   s(u) = sum_i r_i w_i(u) > 0,

with one rate r_i (s per unit u) per phase, w_i a partition of unity that is 1 inside phase
i and changes smoothly (a cubic smoothstep, C1) over an interval at each switch u_k
(centred on it, or on its contact side next to a flight). The phase durations D = M r are linear in the rates. Because s is C1, the physical
derivatives of a C2 spline q(u),

    qd = q_u / s,   qdd = q_uu / s^2 - q_u s_u / s^3,

are continuous (no velocity jump at a switch, as for fixed durations). Equal rates r_i = T
give s = T: the fixed-duration transcription exactly. This is the time-scaling idea of
multiple-phase direct methods (each phase its own time variable; e.g. bioptim's phase_time,
Moco's per-phase bounds), on one spline: the spline's knots and the phases stay where they
are in u, only the clock moves.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

__all__ = ["TimeWarp"]


def _step(z):
    """Cubic smoothstep S on z in [0, 1] (0 below, 1 above), its derivative and its
    integral from 0 (z - 1/2 above 1: the step's area is that of a unit jump at 1/2)."""
    z = np.asarray(z, float)
    c = np.clip(z, 0.0, 1.0)
    h = c * c * (3.0 - 2.0 * c)
    dh = np.where((z > 0.0) & (z < 1.0), 6.0 * c * (1.0 - c), 0.0)
    g = np.where(z >= 1.0, z - 0.5, c**3 - c**4 / 2.0)
    return h, dh, g


@dataclass(frozen=True)
class TimeWarp:
    """Phase clocks over u. bounds: (P + 1,) the phases' ends in u, 0 .. 1 increasing;
    blends: per inner switch k = 1..P-1 the interval (a, c) of u over which the rate changes
    from phase k-1's to phase k's (a < c, inside the two phases, not overlapping)."""

    bounds: tuple
    blends: tuple

    def __post_init__(self):
        b = np.asarray(self.bounds, float)
        if b.size < 2 or b[0] != 0.0 or b[-1] != 1.0 or np.any(np.diff(b) <= 0):
            raise ValueError(f"phase bounds must increase from 0 to 1, got {self.bounds}")
        if len(self.blends) != b.size - 2:
            raise ValueError(f"{b.size - 2} inner switches need as many blends, got {len(self.blends)}")
        ends = [0.0] + [v for ac in self.blends for v in ac] + [1.0]
        inside = all(b[k] - 1e-12 <= a < c <= b[k + 2] + 1e-12 for k, (a, c) in enumerate(self.blends))
        if not inside or np.any(np.diff(ends) < -1e-12):
            raise ValueError(f"blends {self.blends} must lie inside the two phases of their switch and not overlap")

    @classmethod
    def for_phases(cls, bounds, blend_fraction=0.25, flights=()):
        """The warp of phases ending at `bounds` (u): at each switch the rate changes over
        2 blend_fraction of the shortest phase, centred on the switch, or wholly on the
        contact side of a switch into or out of a flight (indices in `flights`): a flight's
        centre of mass falls at exactly g, which a varying clock asks the spline to follow
        (measured with the change centred: running's flight held shorter cost 50 times the
        effort, with 4 % of body weight left between the nodes; docs/realism.md)."""
        b = np.asarray(bounds, float)
        w = 2.0 * blend_fraction * np.diff(b).min()
        blends = []
        for k in range(1, b.size - 1):
            if k in flights:  # phase k is a flight: change before it
                blends.append((float(b[k] - w), float(b[k])))
            elif k - 1 in flights:  # leaving a flight: change after it
                blends.append((float(b[k]), float(b[k] + w)))
            else:
                blends.append((float(b[k] - w / 2), float(b[k] + w / 2)))
        return cls(tuple(float(v) for v in b), tuple(blends))

    @property
    def n(self):
        """Number of rates (phases)."""
        return len(self.bounds) - 1

    def basis(self, u, derivative=0):
        """(len(u), P) weights: derivative 0: w_i(u) (s = w @ r); 1: dw_i/du; -1: the
        integrals W_i(u) = int_0^u w_i (t = W @ r)."""
        u = np.atleast_1d(np.asarray(u, float))
        P = self.n
        # H_k: the step at switch k = 1..P-1; w_i = H_i - H_{i+1} with H_0 = 1, H_P = 0
        H = np.zeros((u.size, P + 1))
        H[:, 0] = {0: 1.0, 1: 0.0, -1: 1.0}[derivative] * (u if derivative == -1 else 1.0)
        for k, (a, c) in enumerate(self.blends, start=1):
            h, dh, g = _step((u - a) / (c - a))
            H[:, k] = {0: h, 1: dh / (c - a), -1: (c - a) * g}[derivative]
        return H[:, :P] - H[:, 1:]

    @cached_property
    def durations_matrix(self):
        """(P, P) M with the phase durations D = M r (s)."""
        W = self.basis(np.asarray(self.bounds, float), -1)
        return W[1:] - W[:-1]

    def rates(self, durations):
        """Rates (s per unit u) that give the phase durations (s)."""
        return np.linalg.solve(self.durations_matrix, np.asarray(durations, float))

    def time(self, u, r):
        """Physical time (s) at u for rates r."""
        return self.basis(u, -1) @ np.asarray(r, float)

    def rate(self, u, r):
        return self.basis(u, 0) @ np.asarray(r, float)

    def inverse(self, t, r, iterations=30):
        """u with time(u, r) = t (s; Newton from the linear guess, t(u) is monotone)."""
        r = np.asarray(r, float)
        T = float(self.time(1.0, r)[0])
        t = np.atleast_1d(np.asarray(t, float))
        u = np.clip(t / T, 0.0, 1.0)
        for _ in range(iterations):
            du = (self.time(u, r) - t) / self.rate(u, r)
            u = np.clip(u - du, 0.0, 1.0)
            if np.max(np.abs(du)) < 1e-15:
                break
        return u
