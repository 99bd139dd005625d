"""Weights of candidate cost terms: the log-ratio parametrisation of the outer loop and the
weights table (results/identify/<task>/<name>/weights.parquet: term, weight; sum 1).

theta (n - 1,) <-> w (n,): w = softmax([0, theta]), theta_i = log(w_i / w_0). Every theta
gives positive weights that sum to 1; the first term is the reference of the ratios.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from predyn.errors import InputError
from predyn.predict.term_base import cost_term_names

WEIGHTS_UNITS = {"term": "", "weight": "1 (normalised: the weights sum to 1)"}
SUM_TOL = 1e-6


def normalise(weights):
    """{term: weight} scaled to sum 1; every weight >= 0 and at least one > 0."""
    w = {k: float(v) for k, v in dict(weights).items()}
    if not w or any(not np.isfinite(v) or v < 0 for v in w.values()) or sum(w.values()) <= 0:
        raise ValueError(f"weights must be finite, >= 0 and not all 0, got {w}")
    s = sum(w.values())
    return {k: v / s for k, v in w.items()}


def to_weights(theta, names):
    """{name: weight} of log-ratios theta (len(names) - 1,) against names[0]."""
    z = np.concatenate([[0.0], np.asarray(theta, float).ravel()])
    if z.size != len(names):
        raise ValueError(f"{len(names)} terms need {len(names) - 1} log-ratios, got {z.size - 1}")
    e = np.exp(z - z.max())
    return dict(zip(names, e / e.sum()))


def to_theta(weights, names, floor=1e-12):
    """Log-ratios log(w_i / w_0) of {name: weight} (weights below `floor` are raised to it:
    a zero weight has no finite log-ratio)."""
    w = normalise({n: weights[n] for n in names})
    v = np.maximum(np.array([w[n] for n in names]), floor)
    return np.log(v[1:] / v[0])


def weights_table(weights):
    """DataFrame (term, weight) of {term: weight}, normalised to sum 1."""
    w = normalise(weights)
    return pd.DataFrame({"term": list(w), "weight": list(w.values())})


def read_weights(path, where=None, field="weights_from"):
    """{term: weight} from a weights table (weights.parquet of rule identify). where: the
    file that names the table (for the error message), field: its field. An absent table,
    missing columns, repeated terms, negative weights or weights that do not sum to 1 are an
    InputError naming the table (and who asked for it)."""
    from predyn.io import read_table

    path = Path(path)
    who = f" (named by {where}, field {field})" if where else ""
    if not path.is_file():
        raise InputError(path, "<file>", f"a weights table written by rule identify{who}", "absent")
    df, _, _ = read_table(path)
    if not {"term", "weight"} <= set(df.columns):
        raise InputError(path, "columns", f"term and weight{who}", sorted(df.columns))
    terms = [str(t) for t in df["term"]]
    dup = sorted({t for t in terms if terms.count(t) > 1})
    if dup:
        raise InputError(path, "term", f"each term once{who}", dup)
    w = df["weight"].to_numpy(float)
    if len(w) == 0 or not np.all(np.isfinite(w)) or np.any(w < 0):
        raise InputError(path, "weight", f"finite weights >= 0{who}", w.tolist())
    if abs(w.sum() - 1.0) > SUM_TOL:
        raise InputError(path, "weight", f"weights that sum to 1 (within {SUM_TOL}){who}", float(w.sum()))
    return dict(zip(terms, w.tolist()))


def apply_weights_from(case, path, root="."):
    """The case's term list with the weights of its `weights_from` table (relative to `root`)
    set on the cost terms it names, by the builder's names (predyn.predict.term_base.
    cost_term_names: a term's `name`, else its `type`, numbered when several unnamed share
    it). A table term that names no cost term of the case is an InputError (task file,
    field, the names it has)."""
    ref = case.get("weights_from")
    terms = [dict(t) for t in case["terms"]]
    if not ref:
        return terms
    field = f"cases.{case['name']}.weights_from"
    weights = read_weights(Path(root) / ref, where=path, field=field)
    cost = [t for t in terms if t.get("mode") == "cost"]
    names = dict(zip(cost_term_names([(t["type"], t.get("name") or None) for t in cost]), cost))
    unknown = sorted(set(weights) - set(names))
    if unknown:
        raise InputError(path, field, f"a table of the case's cost terms ({sorted(names)})", f"terms {unknown} in {ref}")
    for n, w in weights.items():
        names[n]["weight"] = float(w)
    return terms


def weights_from_inputs(task_file, case):
    """[path] of the weights table a whole-body or lifting case reads (`weights_from` of
    the case, else of the task), [] without one: the prediction rules' input, so that
    Snakemake runs rule identify first."""
    from predyn.schemas import read_yaml

    data = read_yaml(task_file) or {}
    for c in data.get("cases") or []:
        if c.get("name") == case and c.get("weights_from"):
            return [str(c["weights_from"])]
    return [str(data["weights_from"])] if data.get("weights_from") else []
