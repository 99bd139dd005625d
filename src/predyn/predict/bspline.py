"""Clamped cubic B-splines on the normalised time u = t / T in [0, 1] (FORMULATION sec. 5).

A profile with M control points P_0..P_{M-1} has M - 3 knot intervals (uniform, or with
given inner breakpoints, e.g. at a task's phase switches); the end
knots have multiplicity 4, so q(0) = P_0 and q(T) = P_{M-1}. The basis matrices map control
points to values: q(u) = P @ N(u).T with N of shape (len(u), M); derivatives with respect
to t are those with respect to u divided by T (first) and T^2 (second).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.interpolate import BSpline

DEGREE = 3


@dataclass(frozen=True)
class ClampedBSpline:
    """Cubic clamped B-spline basis with `n_control` control points on u in [0, 1];
    `inner`: the n_control - 4 inner breakpoints in (0, 1), increasing (default uniform)."""

    n_control: int
    inner: tuple | None = None

    def __post_init__(self):
        if self.n_control < DEGREE + 1:
            raise ValueError(f"a cubic B-spline needs at least {DEGREE + 1} control points, got {self.n_control}")
        if self.inner is not None:
            b = np.asarray(self.inner, float)
            if b.size != self.n_control - DEGREE - 1 or np.any(np.diff(np.concatenate([[0.0], b, [1.0]])) <= 0):
                raise ValueError(f"{self.n_control} control points need {self.n_control - DEGREE - 1} increasing inner breakpoints in (0, 1), got {self.inner}")

    @property
    def n_intervals(self):
        return self.n_control - DEGREE

    @cached_property
    def breakpoints(self):
        """(n_intervals + 1,) distinct knots in [0, 1]."""
        if self.inner is not None:
            return np.concatenate([[0.0], np.asarray(self.inner, float), [1.0]])
        return np.linspace(0.0, 1.0, self.n_intervals + 1)

    @cached_property
    def knots(self):
        b = self.breakpoints
        return np.concatenate([[0.0] * DEGREE, b, [1.0] * DEGREE])

    def basis(self, u, derivative=0):
        """(len(u), n_control) dense basis matrix of the given u-derivative (0, 1 or 2)."""
        u = np.clip(np.atleast_1d(np.asarray(u, float)), 0.0, 1.0)
        out = np.empty((u.size, self.n_control))
        for k in range(self.n_control):
            c = np.zeros(self.n_control)
            c[k] = 1.0
            spl = BSpline(self.knots, c, DEGREE, extrapolate=False)
            out[:, k] = spl.derivative(derivative)(u) if derivative else spl(u)
        out[np.isnan(out)] = 0.0
        return out

    @cached_property
    def greville(self):
        """(n_control,) Greville abscissae: the mean of each basis function's inner knots."""
        k = self.knots
        return np.array([k[i + 1 : i + DEGREE + 1].mean() for i in range(self.n_control)])

    def constraint_grid(self, between):
        """u at every knot and `between` equally spaced points inside each interval."""
        b = self.breakpoints
        pts = [b[0]]
        for lo, hi in zip(b[:-1], b[1:]):
            pts.extend(lo + (hi - lo) * (np.arange(1, between + 1) / (between + 1)))
            pts.append(hi)
        return np.array(pts)

    def gauss_grid(self, n_gauss):
        """Gauss-Legendre nodes and weights per knot interval; weights sum to 1 (u-measure)."""
        x, w = np.polynomial.legendre.leggauss(n_gauss)
        b = self.breakpoints
        us, ws = [], []
        for lo, hi in zip(b[:-1], b[1:]):
            us.append(0.5 * (hi - lo) * x + 0.5 * (hi + lo))
            ws.append(0.5 * (hi - lo) * w)
        return np.concatenate(us), np.concatenate(ws)

    def fit(self, u, values):
        """Least-squares control points (n_dof, n_control) for samples values (n_dof, len(u))."""
        n = self.basis(u)
        sol, *_ = np.linalg.lstsq(n, np.asarray(values, float).T, rcond=None)
        return sol.T

    def interpolate_linear(self, start, end):
        """Control points (n_dof, n_control) of the straight line from start to end."""
        s = np.linspace(0.0, 1.0, self.n_control)
        return np.outer(np.asarray(start, float), 1 - s) + np.outer(np.asarray(end, float), s)


def breakpoints_at(switches, n_intervals):
    """Inner breakpoints (n_intervals - 1,) with a knot at every switch time in (0, 1) and
    the other intervals shared among the pieces between switches in proportion to their
    lengths (largest remainder, at least one each), each piece divided uniformly: a phase
    then starts on a knot, where a cubic's acceleration may change its slope (a flight's
    ballistic centre of mass, a contact's onset)."""
    edges = np.unique(np.round(np.concatenate([[0.0], np.asarray(switches, float), [1.0]]), 12))
    lengths = np.diff(edges)
    if n_intervals < lengths.size:
        raise ValueError(f"{n_intervals} knot intervals cannot put a knot at each of the {lengths.size - 1} switches")
    share = lengths / lengths.sum() * n_intervals
    count = np.maximum(np.floor(share).astype(int), 1)
    while count.sum() < n_intervals:
        count[np.argmax(share - count)] += 1
    while count.sum() > n_intervals:
        count[np.argmax(np.where(count > 1, count - share, -np.inf))] -= 1
    pts = np.concatenate([np.linspace(a, b, k + 1)[:-1] for a, b, k in zip(edges[:-1], edges[1:], count)] + [[1.0]])
    return tuple(float(v) for v in np.round(pts[1:-1], 12))
