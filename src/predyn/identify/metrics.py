"""The loss of the outer loop and the fit measures of fit.parquet.

Curves are {determinant: (n,) deg} on one normalised grid pct = 0..100 (n points; see the
package docstring for the normalisation). A reference is a trial's curves (its mean) with,
where the data have one, a band (lower, upper).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from predyn.validate.bands import KEY_FRAMES, r2_keyframes, share_inside

FIT_UNITS = {
    "trial": "",
    "role": "",
    "determinant": "",
    "rms": "deg",
    "r2_keyframes": "",
    "inside_band_share": "fraction of the grid points",
    "weights": "",
}
HISTORY_UNITS = {"evaluation": "", "loss": "deg (RMS)", "status": "", "solve_s": "s"}


@dataclass
class Reference:
    """A trial's curves on the grid pct: mean {det: (n,)}, optional band lower/upper, and the
    NLP parameters of its condition (`params`, e.g. a load; {} for the task's own)."""

    name: str
    pct: np.ndarray
    mean: dict
    lower: dict | None = None
    upper: dict | None = None
    params: dict = field(default_factory=dict)
    source: str = ""

    @property
    def condition(self):
        """A hashable key of the trial's NLP parameters (predictions are per condition)."""
        return tuple(sorted((k, tuple(np.atleast_1d(np.asarray(v, float)).tolist())) for k, v in self.params.items()))


def grid(n=101):
    return np.linspace(0.0, 100.0, int(n))


def resample(pct, values, n=101):
    """values (on pct, 0..100) linearly interpolated on grid(n); NaN outside."""
    p, v = np.asarray(pct, float), np.asarray(values, float)
    ok = np.isfinite(v)
    if ok.sum() < 2:
        return np.full(int(n), np.nan)
    return np.interp(grid(n), p[ok], v[ok], left=np.nan, right=np.nan)


def time_normalise(time, values, n=101):
    """values sampled at `time` (s) on grid(n) of 0..100 % of [time[0], time[-1]]."""
    t = np.asarray(time, float)
    return resample(100.0 * (t - t[0]) / (t[-1] - t[0]), values, n)


def squared_errors(curves, ref, determinants):
    """Concatenated (curve - reference mean)^2 over the determinants (deg^2), NaN dropped.
    A determinant missing from the curves or the reference is a KeyError naming it."""
    out = []
    for d in determinants:
        if d not in ref.mean:
            raise KeyError(f"reference {ref.name} has no determinant {d!r} (has {sorted(ref.mean)})")
        if d not in curves:
            raise KeyError(f"prediction has no determinant {d!r} (has {sorted(curves)})")
        e = np.asarray(curves[d], float) - np.asarray(ref.mean[d], float)
        out.append(e[np.isfinite(e)] ** 2)
    return np.concatenate(out) if out else np.zeros(0)


def rms_loss(curves_by_ref, refs, determinants):
    """RMS (deg) over the training references, their determinants and grid points:
    curves_by_ref {ref name: curves}."""
    e = np.concatenate([squared_errors(curves_by_ref[r.name], r, determinants) for r in refs])
    return float(np.sqrt(e.mean())) if e.size else float("nan")


def fit_rows(curves, ref, determinants, role, weights_label, keys=KEY_FRAMES):
    """fit.parquet rows of one prediction against one reference, one per determinant: rms
    (deg), R^2 at the key frames (about the identity), share of the grid inside the band
    (NaN when the reference has none)."""
    rows = []
    for d in determinants:
        p, m = np.asarray(curves[d], float), np.asarray(ref.mean[d], float)
        e = (p - m)[np.isfinite(p - m)]
        share = float("nan")
        if ref.lower is not None and d in ref.lower:
            share, _ = share_inside(ref.pct, p, ref.pct, ref.lower[d], ref.upper[d])
        rows.append({"trial": ref.name, "role": role, "determinant": d,
                     "rms": float(np.sqrt(np.mean(e**2))) if e.size else float("nan"),
                     "r2_keyframes": float(r2_keyframes(ref.pct, p, ref.pct, m, keys)["r2"]),
                     "inside_band_share": float(share), "weights": weights_label})
    return rows
