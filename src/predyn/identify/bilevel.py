"""The outer loop of bilevel inverse optimal control (Mombaur, Truong & Laumond 2010,
Auton Robot 28:369): minimise the loss of the predicted motion over the log-ratios of the
cost weights with a derivative-free method (scipy.optimize.minimize, Nelder-Mead or
Powell), each evaluation an inner solve (the prediction) warm started from the previous
one by the predictor.

Deterministic: the initial simplex is fixed (theta0 and theta0 + step e_i), and so are the
tolerances and the evaluation budget; the same inputs give the same evaluations.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.optimize import minimize

from predyn.identify.metrics import rms_loss
from predyn.identify.weights import to_theta, to_weights

DEFAULT_OPTIONS = {
    "method": "Nelder-Mead",
    "step": 1.0,  # initial simplex edge in log-ratio units (a factor e on a weight ratio)
    "xatol": 1e-3,  # log-ratio units: 0.1 % on a weight ratio
    "fatol": 1e-6,  # deg
    "maxfev": 80,
}
FAILED_LOSS = 1.0e3  # deg: the loss of an evaluation whose inner solve failed (no motion)


def options(cfg=None):
    """DEFAULT_OPTIONS updated by `cfg`; an unknown key or method is a ValueError."""
    out = dict(DEFAULT_OPTIONS)
    cfg = dict(cfg or {})
    unknown = sorted(set(cfg) - set(out))
    if unknown:
        raise ValueError(f"unknown optimizer options {unknown}; known: {sorted(out)}")
    out.update(cfg)
    if out["method"] not in ("Nelder-Mead", "Powell"):
        raise ValueError(f"optimizer method: Nelder-Mead or Powell, got {out['method']!r}")
    return out


class Evaluator:
    """loss(theta) with a record of every inner solve: predicts each training reference's
    condition, pools the RMS; a failed inner solve gives FAILED_LOSS. Repeated theta are
    not solved again."""

    def __init__(self, predictor, names, train, determinants, progress=None):
        self.predictor, self.names, self.train, self.determinants = predictor, list(names), list(train), list(determinants)
        self.progress = progress or (lambda m: None)
        self.history, self._seen = [], {}

    def predict_all(self, weights, refs):
        """({ref name: curves}, success, status, solve_s) at `weights` for `refs`."""
        curves, ok, status, solve_s = {}, True, [], 0.0
        for ref in refs:
            c, info = self.predictor.predict(weights, ref.params)
            curves[ref.name] = c
            ok = ok and bool(info["success"])
            status.append(str(info["status"]))
            solve_s += float(info["solve_s"])
        return curves, ok, "; ".join(sorted(set(status))), solve_s

    def __call__(self, theta):
        key = tuple(np.round(np.asarray(theta, float), 12))
        if key in self._seen:
            return self._seen[key]
        w = to_weights(theta, self.names)
        curves, ok, status, solve_s = self.predict_all(w, self.train)
        loss = rms_loss(curves, self.train, self.determinants) if ok else float("nan")
        value = loss if np.isfinite(loss) else FAILED_LOSS
        k = len(self.history)
        self.history.append({"evaluation": k, **{f"w_{n}": float(w[n]) for n in self.names}, "loss": loss,
                             "status": status, "solve_s": solve_s})
        self._seen[key] = value
        ws = ", ".join(f"{n} {w[n]:.4g}" for n in self.names)
        self.progress(f"evaluation {k}: {ws}: loss {loss:.4g} deg ({status}, {solve_s:.2f} s)")
        return value


def identify(predictor, names, train, determinants, start, optimizer=None, progress=None):
    """Weights {name: w} (sum 1) that minimise the RMS loss against `train` (References),
    from `start` weights. Returns {weights, loss, history (list of rows), n_evaluations,
    message, wall_s}. A single term has nothing to identify: its weight is 1."""
    opts = options(optimizer)
    names = list(names)
    progress = progress or (lambda m: None)
    t0 = time.perf_counter()
    ev = Evaluator(predictor, names, train, determinants, progress)
    theta0 = to_theta(start, names)
    if len(names) == 1:
        ev(theta0)
        return {"weights": {names[0]: 1.0}, "loss": ev.history[0]["loss"], "history": ev.history, "n_evaluations": 1,
                "message": "one term: weight 1", "wall_s": time.perf_counter() - t0}
    n = theta0.size
    progress(f"{opts['method']} over {n} log-ratio(s) of {names}, at most {opts['maxfev']} evaluations")
    if opts["method"] == "Nelder-Mead":
        simplex = np.vstack([theta0] + [theta0 + opts["step"] * np.eye(n)[i] for i in range(n)])
        res = minimize(ev, theta0, method="Nelder-Mead",
                       options={"initial_simplex": simplex, "xatol": opts["xatol"], "fatol": opts["fatol"],
                                "maxfev": opts["maxfev"], "adaptive": False})
    else:
        res = minimize(ev, theta0, method="Powell",
                       options={"direc": opts["step"] * np.eye(n), "xtol": opts["xatol"], "ftol": opts["fatol"],
                                "maxfev": opts["maxfev"]})
    # the best evaluation recorded (the optimizer's answer is one of them)
    best = min((h for h in ev.history if np.isfinite(h["loss"])), key=lambda h: h["loss"], default=None)
    if best is None:
        w, loss = to_weights(res.x, names), float("nan")
    else:
        w, loss = {nm: best[f"w_{nm}"] for nm in names}, best["loss"]
    s = sum(w.values())
    w = {k: v / s for k, v in w.items()}
    progress(f"done after {len(ev.history)} evaluations: {', '.join(f'{k} {v:.5g}' for k, v in w.items())}, "
             f"loss {loss:.4g} deg ({res.message})")
    return {"weights": w, "loss": loss, "history": ev.history, "n_evaluations": len(ev.history),
            "message": str(res.message), "wall_s": time.perf_counter() - t0}
