"""One identification end to end (rule identify): build the predictor, the training and
test references, run the outer loop (predyn.identify.bilevel), evaluate the fit at the
default and the identified weights, and return the three tables of
results/identify/<task>/<name>/ with their units and metadata.

- weights.parquet: term, weight (sum 1);
- history.parquet: evaluation, w_<term> (one column per weight), loss (deg), status,
  solve_s (s; a timing column);
- fit.parquet: trial, role (train | test), determinant, rms (deg), r2_keyframes,
  inside_band_share (NaN without a band), weights (default | identified).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pandas as pd

from predyn.identify import bilevel, references
from predyn.identify.metrics import FIT_UNITS, HISTORY_UNITS, fit_rows, rms_loss
from predyn.identify.weights import WEIGHTS_UNITS, normalise, weights_table

METHOD = ("bilevel inverse optimal control, derivative-free outer loop over the log-ratios of the weights "
          "(Mombaur, Truong & Laumond 2010, Autonomous Robots 28:369-383)")
LOSS = "RMS (deg) of the joint-angle curves against the training trials on 0..100 % (time, or lift height for a lift)"


def make_predictor(entry, root=".", data_dir=None, progress=None):
    from predyn.identify.wholebody import WholeBodyPredictor, task_kind

    engine = task_kind(Path(root) / entry["task"])
    n = int(entry.get("n_points", 101))
    if engine == "small":
        from predyn.identify.small import SmallEnginePredictor

        return SmallEnginePredictor(Path(root) / entry["task"], entry["case"], entry["terms"], root=root, n_points=n,
                                    progress=progress)
    return WholeBodyPredictor(Path(root) / entry["task"], entry["case"], entry["terms"], entry.get("add_terms", ()), root=root,
                              drop_terms=entry.get("drop_terms", ()), data_dir=data_dir, n_points=n, progress=progress, side=entry.get("side", "mean"),
                              inner_start=entry.get("inner_start", "previous"))


def _weights(entry, field, names, fallback):
    w = entry.get(field)
    if not w:
        return normalise(fallback)
    missing = [n for n in names if n not in w]
    if missing:
        raise ValueError(f"identify {entry['name']}: {field} has no weight for {missing}")
    return normalise({n: w[n] for n in names})


def fit_tables(pred, dets, weights, train, test, progress=None):
    """fit.parquet rows and the RMS errors {(label, role): deg} of each weight set
    {label: weights} against the training and test references. A prediction is made once
    per weight set and reference conditions (`params`) and shared by every reference with
    those conditions: a trial that tests the training trial's own task must see the same
    solve, not a second one from another warm start (which may end elsewhere, or fail)."""
    progress = progress or (lambda m: None)
    fit, errors, made = [], {}, {}
    for label, w in weights.items():
        for role, refs in (("train", train), ("test", test)):
            curves = {}
            for r in refs:
                key = (label, repr(sorted((r.params or {}).items())))
                if key not in made:
                    made[key] = pred.predict(w, r.params)
                c, info = made[key]
                if not info["success"]:
                    progress(f"fit at the {label} weights, {r.name}: the prediction failed ({info['status']})")
                    c = {d: np.full(len(r.pct), np.nan) for d in dets}
                curves[r.name] = c
                fit += fit_rows(c, r, [d for d in dets if d in r.mean], role, label)
            common = [d for d in dets if all(d in r.mean for r in refs)]
            errors[(label, role)] = rms_loss(curves, refs, common) if refs and common else float("nan")
    return fit, errors


def run(entry, files=None, data_dir=None, mocap_trials=None, root=".", progress=None):
    """Returns {weights, history, fit: (DataFrame, units)}, metadata, and a summary row
    (task, name, n_weights, n_inner_solves, wall_s, build_s, loss_default, loss_identified,
    test_error_default, test_error_identified, weights)."""
    progress = progress or (lambda m: None)
    t0 = time.perf_counter()
    files = dict(files or {})
    pred = make_predictor(entry, root, data_dir, progress)
    names = list(pred.names)
    given = entry.get("determinants")
    default = _weights(entry, "default", names, pred.default_weights())
    start = _weights(entry, "start", names, default)
    settings = {k: entry[k] for k in ("n_points", "side") if k in entry}
    build = lambda r: references.build(r, pred.engine, pred, files, settings, mocap_trials, progress)  # noqa: E731
    train = [build(r) for r in entry["train"]]
    test = [build(r) for r in entry.get("test") or []]
    pred.reset()  # an oracle's solution is no warm start for the identification
    # the loss's determinants: those given (each must be in every training trial), else the
    # engine's that every training trial has
    if given:
        dets = list(given)
        for r in train:
            miss = [d for d in dets if d not in r.mean]
            if miss:
                raise ValueError(f"identify {entry['name']}: training trial {r.name} has no {miss} (has {sorted(r.mean)})")
    else:
        dets = [d for d in pred.determinants if all(d in r.mean for r in train)]
        left = [d for d in pred.determinants if d not in dets]
        if left:
            progress(f"determinants not in every training trial, left out of the loss: {left}")
    if not dets:
        raise ValueError(f"identify {entry['name']}: no determinant common to the prediction and the training trials")
    progress(f"{pred.task}/{entry['name']}: {len(names)} weights {names}; train {[r.name for r in train]}, "
             f"test {[r.name for r in test]}; start {start}")
    res = bilevel.identify(pred, names, train, dets, start, entry.get("optimizer"), progress)
    ident = res["weights"]

    fit, errors = fit_tables(pred, dets, {"default": default, "identified": ident}, train, test, progress)
    wall = time.perf_counter() - t0
    summary = {
        "task": pred.task, "name": entry["name"], "engine": pred.engine, "n_weights": len(names),
        "n_inner_solves": int(pred.n_solves), "n_evaluations": int(res["n_evaluations"]), "wall_s": wall,
        "build_s": float(pred.build_s), "loss_default": errors[("default", "train")],
        "loss_identified": errors[("identified", "train")], "test_error_default": errors[("default", "test")],
        "test_error_identified": errors[("identified", "test")], "weights": dict(ident),
    }
    progress(f"{pred.task}/{entry['name']}: identified {ident}; train loss {summary['loss_default']:.4g} -> "
             f"{summary['loss_identified']:.4g} deg, test {summary['test_error_default']:.4g} -> "
             f"{summary['test_error_identified']:.4g} deg; {wall:.1f} s, {pred.n_solves} inner solves")
    hist = pd.DataFrame(res["history"])
    meta = {
        "task": pred.task, "case": entry["case"], "identification": entry["name"], "task_file": entry["task"],
        "method": METHOD, "optimizer": bilevel.options(entry.get("optimizer")), "loss": LOSS, "determinants": dets,
        "terms": names, "start_weights": start, "default_weights": default, "identified_weights": ident,
        "train": [r.name for r in train], "test": [r.name for r in test],
        "references": {r.name: r.source for r in train + test}, "message": res["message"],
    }
    hist_units = {**HISTORY_UNITS, **{f"w_{n}": "1 (normalised)" for n in names}}
    return {
        "weights": (weights_table(ident), WEIGHTS_UNITS),
        "history": (hist, {c: hist_units.get(c, "") for c in hist.columns}),
        "fit": (pd.DataFrame(fit, columns=list(FIT_UNITS)), FIT_UNITS),
        "metadata": meta,
        "summary": summary,
    }


def write(result, out, extra_meta=None):
    """Write weights, history and fit to out[role] (predyn.io.write_table)."""
    from predyn.io import config_hash, write_table

    meta = dict(result["metadata"], **(extra_meta or {}))
    meta.setdefault("config_hash", config_hash({k: v for k, v in meta.items() if k != "message"}))
    for role in ("weights", "history", "fit"):
        df, units = result[role]
        write_table(out[role], df, units, meta)
