"""Cost-weight identification (predyn.identify; issue 17 sec. 3).

The oracle: the two-link lift of book 4.8 (config/tasks/arm2_lift.yaml, case lift) with its
objective split into its two criteria, J = w_T T + w_E int sum tau^2 dt, predicted at the
book's u = 0.01 (w = 0.99, 0.01) and treated as measured, must give those weights back from
equal weights (relative error <= 5 %); the test condition (a 20 N hand load, never fitted)
must then be predicted as well.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from predyn.errors import InputError
from predyn.identify import bilevel, metrics, spec, stage
from predyn.identify import weights as W
from predyn.io import read_table, write_table

REPO = Path(__file__).resolve().parents[1]
TRUE = {"mintime": 0.99, "effort": 0.01}


def oracle_entry():
    """The default config's oracle identification (config/config.yaml, identify)."""
    import yaml

    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    (entry,) = [e for e in cfg["identify"] if e["name"] == "arm2_oracle"]
    return entry


@pytest.fixture(scope="module")
def oracle_result():
    entry = oracle_entry()
    assert entry["train"][0]["oracle"]["weights"] == TRUE
    assert entry["start"] != TRUE  # a different start
    return stage.run(entry, root=REPO)


@pytest.mark.slow
def test_oracle_gives_the_known_weights_back(oracle_result):
    got = oracle_result["summary"]["weights"]
    for k, v in TRUE.items():
        assert abs(got[k] - v) / v <= 0.05, (k, got[k], v)
    # much tighter in fact: the loss has an exact zero at the true weights
    assert abs(got["effort"] - 0.01) / 0.01 < 1e-3
    s = oracle_result["summary"]
    assert s["loss_identified"] < 1e-2 < 10.0 < s["loss_default"]  # deg
    assert s["test_error_identified"] < 1e-2 < 1.0 < s["test_error_default"]  # the held-out load
    assert s["wall_s"] < 60.0


@pytest.mark.slow
def test_oracle_tables(oracle_result, tmp_path):
    w, _ = oracle_result["weights"]
    assert list(w["term"]) == ["mintime", "effort"] and abs(w["weight"].sum() - 1.0) < 1e-12
    hist, _ = oracle_result["history"]
    assert list(hist.columns) == ["evaluation", "w_mintime", "w_effort", "loss", "status", "solve_s"]
    assert np.allclose(hist[["w_mintime", "w_effort"]].sum(axis=1), 1.0)
    assert hist["evaluation"].tolist() == list(range(len(hist)))
    # the first evaluation is the start (equal weights), the best one the answer
    assert hist["w_effort"].iloc[0] == pytest.approx(0.5)
    assert hist["loss"].min() == pytest.approx(oracle_result["summary"]["loss_identified"], abs=1e-4)
    fit, _ = oracle_result["fit"]
    assert set(fit["role"]) == {"train", "test"} and set(fit["weights"]) == {"default", "identified"}
    assert set(fit["determinant"]) == {"q1", "q2"}
    ident = fit[fit["weights"] == "identified"]
    assert (ident["rms"] < 1e-2).all() and (ident["r2_keyframes"] > 0.999).all()
    out = {r: tmp_path / f"{r}.parquet" for r in ("weights", "history", "fit")}
    stage.write(oracle_result, out)
    df, units, meta = read_table(out["history"])
    assert units["loss"] == "deg (RMS)" and "Mombaur" in meta["method"]
    assert W.read_weights(out["weights"]) == pytest.approx(oracle_result["summary"]["weights"])


class _Quadratic:
    """A predictor whose curve is linear in the weights: q(u) = w0 a(u) + w1 b(u) + w2 c(u)."""

    names = ["a", "b", "c"]
    determinants = ["q"]

    def __init__(self):
        u = np.linspace(0, 1, 51)
        self.basis = {"a": np.sin(np.pi * u), "b": u**2, "c": np.cos(3 * u)}
        self.pct = 100 * u
        self.calls = 0

    def predict(self, w, params=None):
        self.calls += 1
        return {"q": 50 * sum(w[n] * self.basis[n] for n in self.names)}, {"success": True, "status": "ok", "solve_s": 0.0}


def test_outer_loop_recovers_three_weights_deterministically():
    p = _Quadratic()
    true = {"a": 0.2, "b": 0.5, "c": 0.3}
    ref = metrics.Reference("truth", p.pct, p.predict(true)[0])
    opts = {"maxfev": 400, "xatol": 1e-6, "fatol": 1e-10}
    r1 = bilevel.identify(p, p.names, [ref], ["q"], {"a": 1, "b": 1, "c": 1}, opts)
    r2 = bilevel.identify(_Quadratic(), p.names, [ref], ["q"], {"a": 1, "b": 1, "c": 1}, opts)
    for k, v in true.items():
        assert r1["weights"][k] == pytest.approx(v, rel=1e-3)
    assert [h["loss"] for h in r1["history"]] == [h["loss"] for h in r2["history"]]  # deterministic


def test_log_ratio_parametrisation():
    names = ["x", "y", "z"]
    w = {"x": 0.1, "y": 0.6, "z": 0.3}
    th = W.to_theta(w, names)
    assert th == pytest.approx([np.log(6.0), np.log(3.0)])
    assert W.to_weights(th, names) == pytest.approx(w)
    assert sum(W.to_weights([40.0, -40.0], names).values()) == pytest.approx(1.0)
    with pytest.raises(ValueError):
        W.normalise({"x": -1.0, "y": 2.0})


def test_loss_is_the_pooled_rms_in_degrees():
    pct = metrics.grid(11)
    ref = metrics.Reference("r", pct, {"a": np.zeros(11), "b": np.zeros(11)})
    curves = {"a": np.full(11, 3.0), "b": np.full(11, 4.0)}
    assert metrics.rms_loss({"r": curves}, [ref], ["a", "b"]) == pytest.approx(np.sqrt((9 + 16) / 2))
    # time normalisation: a curve sampled over 2 s on 0..100 %
    t = np.linspace(0.0, 2.0, 21)
    assert metrics.time_normalise(t, t**2, 3) == pytest.approx([0.0, 1.0, 4.0])
    with pytest.raises(KeyError, match="no determinant 'c'"):
        metrics.rms_loss({"r": curves}, [ref], ["c"])


def test_parameter_weighted_objective_scales_its_term():
    """ParameterWeighted(effort) at cost_weight w is w times the plain effort objective."""
    from predyn.tasks.build import build_case

    plain = build_case(REPO / "config/tasks/arm2_lift.yaml", "lift", root=REPO, overrides={"terms": [{"type": "effort"}]})
    weighted = build_case(REPO / "config/tasks/arm2_lift.yaml", "lift", root=REPO,
                          overrides={"terms": [{"type": "effort", "weight": 0.25}]}, weight_parameters=True)
    assert any(p.name == "cost_weight:effort" for p in weighted.transcription.parameters)
    pa, pb = plain.problem, weighted.problem
    x = pa.pack_x()
    j1 = pa.values(x, pa.pack_p())["J"].item()
    assert pb.values(x, pb.pack_p())["J"].item() == pytest.approx(0.25 * j1)  # the file's weight is the default
    assert pb.values(x, pb.pack_p({"cost_weight:effort": 3.0}))["J"].item() == pytest.approx(3.0 * j1)
    with pytest.raises(InputError, match="each term type once"):
        build_case(REPO / "config/tasks/arm2_lift.yaml", "lift", root=REPO,
                   overrides={"terms": [{"type": "effort"}, {"type": "effort", "normalise": True}]}, weight_parameters=True)


def _weights_file(path, weights):
    write_table(path, pd.DataFrame({"term": list(weights), "weight": list(weights.values())}), W.WEIGHTS_UNITS)
    return path


def test_read_weights_errors_name_the_table(tmp_path):
    with pytest.raises(InputError, match="absent"):
        W.read_weights(tmp_path / "none.parquet", where="task.yaml")
    bad = _weights_file(tmp_path / "bad.parquet", {"a": 0.5, "b": 0.6})
    with pytest.raises(InputError, match="sum to 1"):
        W.read_weights(bad)


def test_weights_from_sets_the_cost_weights_in_the_builder(tmp_path, monkeypatch):
    """A whole-body case with weights_from: the builder sets cost_weight:<name> from the
    table (the NLP assembly is stubbed: only the parameters are checked)."""
    import predyn.tasks.body_case as bc
    import predyn.tasks.wholebody as wb

    class StubNLP:
        def __init__(self, *a, **k):
            pass

    def stub_groups(body, layout, phases, terms, trc, params, closed_end, end_phase=None):
        bc.name_cost_terms(terms, params)
        return []

    monkeypatch.setattr(bc, "AssembledNLP", StubNLP)
    monkeypatch.setattr(bc, "assemble_groups", stub_groups)
    task = wb.load_wholebody_task(REPO / "config/tasks/walking.yaml")
    terms = list(task.case("step")["terms"]) + [{"type": "zmp_support", "mode": "cost", "name": "stability"}]
    table = _weights_file(tmp_path / "weights.parquet", {"joint_torques": 0.3, "stability": 0.7})
    s = wb.build_wholebody_case(task, "step", root=REPO, overrides={"terms": terms, "weights_from": str(table)})
    p = s.params.pack()
    assert p[s.params.slice("cost_weight:joint_torques")] == pytest.approx([0.3])
    assert p[s.params.slice("cost_weight:stability")] == pytest.approx([0.7])
    unknown = _weights_file(tmp_path / "unknown.parquet", {"joint_torques": 0.4, "smoothness": 0.6})
    with pytest.raises(InputError, match="weights_from") as err:
        wb.build_wholebody_case(task, "step", root=REPO, overrides={"terms": terms, "weights_from": str(unknown)})
    assert "smoothness" in str(err.value) and "walking.yaml" in str(err.value)


def test_cost_terms_are_numbered_among_the_unnamed_of_their_kind():
    """A named group effort beside the task's unnamed effort leaves it `joint_torques`
    (an identification's candidates name it so); two unnamed ones are numbered."""
    from types import SimpleNamespace as NS

    from predyn.tasks.body_case import name_cost_terms

    class Params:
        def __init__(self):
            self.values = {}

        def add(self, name, value):
            self.values[name] = value

    def term(kind, name=None, weight=1.0, mode="cost", cost_scale=None):
        return NS(kind=kind, name=name, weight=weight, mode=mode, cost_scale=cost_scale)

    terms = [term("joint_torques"), term("joint_torques", mode="path"), term("joint_torques", "effort_hip", 0.2, cost_scale=0.3)]
    params = Params()
    name_cost_terms(terms, params)
    assert [t.name for t in terms if t.mode == "cost"] == ["joint_torques", "effort_hip"]
    # a fixed normaliser (cost_scale in the task file) is its parameter's default
    assert params.values == {"cost_weight:joint_torques": 1.0, "cost_scale:joint_torques": 1.0,
                             "cost_weight:effort_hip": 0.2, "cost_scale:effort_hip": 0.3}
    two = [term("joint_torques"), term("dof_value", "pelvis"), term("joint_torques")]
    name_cost_terms(two, Params())
    assert [t.name for t in two] == ["joint_torques_1", "pelvis", "joint_torques_2"]
    with pytest.raises(ValueError, match="more than once"):
        name_cost_terms([term("joint_torques"), term("dof_value", "joint_torques")], Params())


def test_weights_from_names_the_terms_as_the_builder_does(tmp_path):
    """weights_from reaches the unnamed effort beside a named group effort (the names of
    name_cost_terms above), not only a type used once."""
    case = {"name": "step", "weights_from": "w.parquet", "terms": [
        {"type": "joint_torques", "mode": "cost"}, {"type": "joint_torques", "mode": "path"},
        {"type": "joint_torques", "mode": "cost", "name": "effort_hip", "dofs": ["hip_*"]}]}
    _weights_file(tmp_path / "w.parquet", {"joint_torques": 0.6, "effort_hip": 0.4})
    terms = W.apply_weights_from(case, "task.yaml", root=tmp_path)
    assert [t.get("weight") for t in terms] == [0.6, None, 0.4]


def test_config_entries_are_checked():
    e = oracle_entry()
    assert spec.check([e], root=REPO)[0][0] == "arm2"
    bad = {**e, "train": [{"oracle": {"weights": {"mintime": 1.0}}}]}
    with pytest.raises(InputError, match=r"identify\.0\.train\.0\.oracle\.weights"):
        spec.check([bad], root=REPO)
    with pytest.raises(InputError, match="name used once"):
        spec.check([e, e], root=REPO)
    with pytest.raises(InputError, match="identify.0.start"):
        spec.check([{**e, "start": {"jerk": 1.0}}], root=REPO)


def test_weights_from_inputs_name_the_table_for_the_prediction_rules(tmp_path):
    f = tmp_path / "task.yaml"
    f.write_text("task: t\nweights_from: results/identify/t/a/weights.parquet\n"
                 "cases:\n  - {name: one}\n  - {name: two, weights_from: results/identify/t/b/weights.parquet}\n")
    assert W.weights_from_inputs(f, "one") == ["results/identify/t/a/weights.parquet"]
    assert W.weights_from_inputs(f, "two") == ["results/identify/t/b/weights.parquet"]
    f.write_text("task: t\ncases:\n  - {name: one}\n")
    assert W.weights_from_inputs(f, "one") == []


def test_a_measured_walk_as_reference(tmp_path):
    """A cycles table of the mocap stage's form: both feet's cycles pooled as the left
    side's, the mean cycle the reference, its band from 3 cycles."""
    import json

    from predyn.identify.references import walking_trial

    pct = np.linspace(0, 100, 51)
    rows = []
    for k, (foot, off) in enumerate((("l", -2.0), ("r", 0.0), ("l", 2.0))):
        for det, f in (("hip_flexion", lambda p: 30 * np.cos(2 * np.pi * p / 100)), ("pelvic_tilt", lambda p: 10 + 0 * p)):
            name = det if det.startswith("pelvic") else f"{det}_{foot}"
            rows.append(pd.DataFrame({"trial": "t", "cycle": k + 1, "foot": foot, "pct": pct, "determinant": name,
                                      "value": f(pct) + off}))
    path = tmp_path / "cycles.parquet"
    write_table(path, pd.concat(rows, ignore_index=True), {"pct": "%", "value": "deg", "cycle": ""},
                {"cycles": json.dumps([["l", 0.0, 1.0], ["r", 0.5, 1.5], ["l", 1.0, 2.0]])})
    ref = walking_trial({"trial": "t"}, path, n=101)
    assert set(ref.mean) == {"hip_flexion_l", "pelvic_tilt"}
    assert ref.mean["hip_flexion_l"] == pytest.approx(30 * np.cos(2 * np.pi * ref.pct / 100), abs=0.2)
    assert ref.mean["pelvic_tilt"] == pytest.approx(10.0)
    # band mean +- 1.96 SD of (-2, 0, 2): SD 2
    assert (ref.upper["pelvic_tilt"] - ref.mean["pelvic_tilt"]) == pytest.approx(1.96 * 2.0)


def test_fit_makes_one_prediction_per_weight_set_and_conditions():
    """Train and test references of the same conditions share one solve per weight set
    (a second solve from another warm start may end elsewhere); other conditions get
    their own."""
    from types import SimpleNamespace

    from predyn.identify.stage import fit_tables

    pct = np.linspace(0.0, 100.0, 11)
    calls = []

    class Fake:
        def predict(self, w, params):
            calls.append((dict(w), dict(params or {})))
            return {"a": pct * w["x"] + sum(np.sum(v) for v in (params or {}).values())}, {"success": True, "status": "ok"}

    ref = lambda name, params=None: SimpleNamespace(name=name, pct=pct, mean={"a": pct * 0.5}, lower=None, upper=None,  # noqa: E731
                                                    params=params)
    train, test = [ref("t1")], [ref("t2"), ref("loaded", {"load": np.array([20.0])})]
    fit, err = fit_tables(Fake(), ["a"], {"default": {"x": 1.0}, "identified": {"x": 0.5}}, train, test)
    assert len(calls) == 4  # (default, identified) x (no load, 20 N load)
    assert err[("identified", "train")] == pytest.approx(0.0)
    rows = {(r["trial"], r["weights"]): r["rms"] for r in fit}
    assert rows[("t2", "identified")] == pytest.approx(0.0) and rows[("loaded", "identified")] == pytest.approx(20.0)


def test_identified_weights_apply_to_normalised_terms(tmp_path):
    """The identification's weights are for cost terms divided by their feasible values:
    a whole-body case with weights_from normalises them by default (and may say so, or
    not, in the task file); a case without weights_from does not."""
    import yaml

    from predyn.tasks.wholebody import load_wholebody_task
    from predyn.tasks.wholebody_run import normalises_objectives

    assert normalises_objectives({"weights_from": "results/identify/walking/x/weights.parquet"})
    assert not normalises_objectives({})
    assert not normalises_objectives({"weights_from": "w.parquet", "normalise_objectives": False})
    assert normalises_objectives({"normalise_objectives": True})
    data = yaml.safe_load((REPO / "config/tasks/walking.yaml").read_text())
    data["normalise_objectives"] = True
    data["cases"].append({"name": "step_identified", "weights_from": "w.parquet", "normalise_objectives": False})
    path = tmp_path / "walking.yaml"
    path.write_text(yaml.safe_dump(data))
    task = load_wholebody_task(path)
    assert task.case("step")["normalise_objectives"] is True
    assert task.case("step_identified")["normalise_objectives"] is False


def test_drop_terms_leave_the_named_cost_terms_out_of_the_prediction(monkeypatch):
    """An identification over the walking step's effort alone (`drop_terms`: the task's
    joint-group efforts) builds the step without them; a name that is not a cost term of
    the case is an InputError naming the task file and the names it has."""
    from types import SimpleNamespace as NS

    import predyn.tasks.wholebody as wb
    from predyn.identify.wholebody import WholeBodyPredictor

    seen = {}

    def stub_build(task, case, root=".", progress=None, overrides=None, data_dir=None):
        seen["terms"] = (overrides or {}).get("terms", task.case(case)["terms"])
        cost = [NS(mode="cost", name=t.get("name", t["type"]), weight=t.get("weight", 1.0)) for t in seen["terms"] if t.get("mode") == "cost"]
        return NS(terms=cost, build_s=0.0)

    monkeypatch.setattr(wb, "build_wholebody_case", stub_build)
    task = REPO / "config/tasks/walking.yaml"
    # the task's named cost terms beside its effort (joint-group efforts, the pelvis term)
    groups = [t["name"] for t in wb.load_wholebody_task(task).case("step")["terms"] if t.get("mode") == "cost" and t.get("name")]
    assert len(groups) >= 3
    full = WholeBodyPredictor(task, "step", ["joint_torques", *groups])
    assert [t.name for t in full.setup.terms] == ["joint_torques", *groups]
    alone = WholeBodyPredictor(task, "step", ["joint_torques"], drop_terms=groups)
    assert [t.name for t in alone.setup.terms] == ["joint_torques"]
    # the task's constraints stay: only cost terms are dropped
    assert sum(t.get("mode") != "cost" for t in seen["terms"]) == sum(t.get("mode") != "cost" for t in wb.load_wholebody_task(task).case("step")["terms"])
    with pytest.raises(InputError, match="drop_terms") as err:
        WholeBodyPredictor(task, "step", ["joint_torques"], drop_terms=["effort_ankle"])
    assert "effort_ankle" in str(err.value) and "walking.yaml" in str(err.value)
