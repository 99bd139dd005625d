"""Lifting studies (predyn.tasks.lifting_study): the dominance test on hand-made points,
the Pareto driver's bookkeeping (one normalisation, warm starts from the neighbour,
failed points kept) and the cannot-lift answer, with fake builds and solves (no NLP)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from predyn.errors import InputError
from predyn.tasks import lifting_study as ls

NAN = float("nan")


def test_dominated_hand_made_points():
    pts = [(1, 5), (2, 3), (3, 3), (2, 3), None, (NAN, 1), (4, 1), (5, 5), (4, 1)]
    # (3, 3) is beaten by (2, 3) (equal stability, less effort), (5, 5) by everything;
    # the two (2, 3) and the two (4, 1) tie and do not dominate each other; failures: None
    assert ls.dominated(pts) == [False, False, True, False, None, None, False, True, False]


def test_dominated_failures_dominate_nothing():
    # a failed point with a small effort must not dominate the valid one
    assert ls.dominated([(0.0, NAN), (1.0, 1.0)]) == [None, False]
    assert ls.dominated([]) == []
    assert ls.dominated([(1.0, 2.0)]) == [False]


def test_monotonicity():
    w1 = [0.0, 0.5, 1.0]
    assert ls.monotonicity(w1, [3.0, 2.0, 1.0], [1.0, 2.0, 3.0])["monotone"]
    m = ls.monotonicity(w1, [3.0, 2.5, 2.6], [1.0, 2.0, 3.0])  # effort rises from w1 0.5 to 1
    assert not m["monotone"] and not m["effort_monotone"] and m["stability_monotone"]
    assert m["violations"] == ["w1 1 -> 0.5: effort 2.6 -> 2.5"]
    # failed points (NaN) are left out
    assert ls.monotonicity(w1, [3.0, NAN, 1.0], [1.0, NAN, 3.0])["monotone"]


# -- fakes ---------------------------------------------------------------------------------
class FakeLayout:
    dof_names = ("a", "b")
    n_control = 2
    duration = 1.2

    def unpack(self, x):
        return {"P": np.asarray(x, float).reshape(2, 2)}


def fake_setup(terms=(), build_s=2.0):
    return SimpleNamespace(layout=FakeLayout(), build_s=build_s, task=SimpleNamespace(name="lifting", path="lifting.yaml",
                                                                                       data={}),
                           name="box_9kg", terms=list(terms))


def _stage(ok, x, status=None, worst="", iterations=3):
    return {"status": status or ("Solve_Succeeded" if ok else "Infeasible_Problem_Detected"), "success": ok,
            "iterations": iterations, "solve_s": 0.5, "x": np.asarray(x, float), "p": np.zeros(1), "max_violation": 0.0 if ok else 0.3,
            "worst_constraint": worst, "objective": 1.0 if ok else NAN}


def test_pareto_bookkeeping_shared_scales_warm_starts_failures():
    calls = []
    w1s = [1.0, 0.75, 0.5, 0.25, 0.0]

    def solve(setup, params, progress, start):
        w1 = params["cost_weight:effort"]
        calls.append({"params": dict(params), "start": start})
        feas_x = np.full(4, 10.0 + w1)  # the feasible solution depends on the start: not the reference
        opt_x = np.full(4, w1)  # the optimum encodes its w1
        if w1 == 0.5:
            return [("feasible", _stage(True, feas_x)), ("optimal", _stage(False, feas_x, "Maximum_Iterations_Exceeded"))]
        return [("feasible", _stage(True, feas_x)), ("optimal", _stage(True, opt_x))]

    def costs(setup, x, params):
        w1 = float(x[0])
        return {"effort": 2.0 - w1, "stability": 1.0 + w1 ** 2}

    def scales(setup, x, params):
        return {"cost_scale:effort": float(x[0]), "cost_scale:stability": 2.0 * float(x[0])}

    df, meta = ls.pareto_front("task.yaml", "box_9kg", w1s, build=lambda *a: fake_setup(), solve=solve, costs=costs, scales=scales,
                               retry=False)
    # one normalisation: from the first point's feasible solution (x = 11), for every later point
    assert meta["normalisation"] == {"cost_scale:effort": 11.0, "cost_scale:stability": 22.0}
    assert "cost_scale:effort" not in calls[0]["params"]
    for c in calls[1:]:
        assert c["params"]["cost_scale:effort"] == 11.0 and c["params"]["cost_scale:stability"] == 22.0
    for c, w1 in zip(calls, w1s):
        assert c["params"]["cost_weight:effort"] == w1 and c["params"]["cost_weight:stability"] == pytest.approx(1.0 - w1)
    # warm starts: nothing for the first, then the previous successful optimum (0.5 failed)
    assert calls[0]["start"] is None
    starts = [float(c["start"]["P"][0, 0]) for c in calls[1:]]
    assert starts == [1.0, 0.75, 0.75, 0.25]  # no retry asked
    # the table: sorted by w1, the solve order kept
    assert df.w1.tolist() == sorted(w1s) and df.solve_order.tolist() == [4, 3, 2, 1, 0]
    by_order = df.sort_values("solve_order")
    assert by_order.start_from_w1.tolist()[1:] == [1.0, 0.75, 0.75, 0.25] and np.isnan(by_order.start_from_w1.iloc[0])
    # the failed point keeps its row, its status, NaN values and dominated = NA
    assert len(df) == 5
    bad = df[df.w1 == 0.5].iloc[0]
    assert not bad.success and bad.status == "Maximum_Iterations_Exceeded" and np.isnan(bad.effort)
    assert pd.isna(bad.dominated)
    ok = df[df.success]
    assert (ok.dominated == False).all()  # noqa: E712
    assert ok.effort.tolist() == [2.0, 1.75, 1.25, 1.0]
    assert meta["monotone"] and meta["n_nondominated"] == 4 and meta["n_success"] == 4
    assert by_order.build_s.iloc[0] == 2.0 and by_order.build_s.iloc[1:].isna().all()
    assert by_order.effort_normalised.iloc[0] == pytest.approx(1.0 / 11.0)


def test_pareto_rejects_bad_weights():
    with pytest.raises(InputError):
        ls.pareto_front("task.yaml", w1_values=[0.0, 1.5], build=lambda *a: fake_setup(), solve=None)


def test_write_pareto(tmp_path):
    df = pd.DataFrame({"w1": [0.0, 1.0], "effort": [2.0, NAN], "stability": [1.0, NAN], "status": ["ok", "failed"],
                       "success": [True, False], "dominated": pd.array([False, None], dtype="boolean")})
    path = ls.write_pareto(tmp_path / "pareto.parquet", df, {"monotone": True, "n_nondominated": 1})
    back = pd.read_parquet(path)
    assert back.dominated.isna().tolist() == [False, True] and back.status.tolist() == ["ok", "failed"]


def test_binding_joint_labels():
    assert ls.binding_joint("joint_torques@stance[5] hip_flexion_r") == "hip_flexion_r"
    assert ls.binding_joint("strength_limits@stance[3] strength_limits:knee_flexion_r:extension") == "knee_flexion_r"
    assert ls.binding_direction("strength_limits@stance[3] strength_limits:knee_flexion_r:extension") == "extension"
    assert ls.binding_joint("zmp_support@stance[2]") == "" and ls.binding_joint("variable bounds") == ""


class FakeTask:
    path, name = "lifting.yaml", "lifting"

    def case(self, name):
        return {"terms": [{"type": "joint_torques", "mode": "path"}]}


def test_cannot_lift_is_an_answer():
    built, starts = [], []
    label = "strength_limits@stance[7] strength_limits:knee_flexion_r:extension"

    def build(task, case, root, progress, overrides):
        built.append(overrides)
        return fake_setup()

    def solve(setup, params, progress, start):
        m = built[-1]["box"]["mass_kg"]
        starts.append(None if start is None else float(start["P"][0, 0]))
        if m >= 25:
            feas = _stage(False, np.full(4, m), worst=label)
            return [("feasible", feas), ("optimal", {**_stage(False, np.full(4, m)), "status": "skipped: feasibility stage failed"})]
        return [("feasible", _stage(True, np.full(4, m))), ("optimal", _stage(True, np.full(4, m)))]

    measures = lambda setup, ev: {"hip_flexion_deg": 80.0, "knee_flexion_deg": 60.0, "peak_tau_lumbar_Nm": 100.0}  # noqa: E731
    df, meta = ls.mass_strength_study(FakeTask(), [25, 5, 15], [50], build=build, solve=solve,
                                      scales=lambda s, x, p: {"cost_scale:effort": 1.0}, evaluate=lambda s, x, p: {},
                                      measures=measures)
    # the strength term at the percentile, the case's own terms kept, the masses ascending
    assert [b["box"]["mass_kg"] for b in built] == [5.0, 15.0, 25.0]
    assert built[0]["terms"][-1] == {"type": "strength_limits", "mode": "path", "surfaces": ls.STRENGTH_SURFACES, "percentile": 50.0}
    assert built[0]["terms"][0] == {"type": "joint_torques", "mode": "path"}
    assert starts == [None, 5.0, 15.0]  # warm start along the mass axis
    bad = df[df.box_mass_kg == 25].iloc[0]
    assert bad.status == ls.CANNOT_LIFT and not bad.success
    assert bad.binding == label and bad.binding_joint == "knee_flexion_r" and bad.binding_direction == "extension"
    assert bad.solver_status == "Infeasible_Problem_Detected" and np.isnan(bad.hip_flexion_deg)
    assert (df[df.box_mass_kg < 25].status == ls.CAN_LIFT).all()
    assert meta["n_cannot_lift"] == 1 and meta["cannot_lift"] == ["25 kg at P50: knee_flexion_r (extension)"]


def test_lift_predictor_capacity_warm_start_and_failure():
    term = SimpleNamespace(kind="strength_limits", regions=["general", "knee"],
                           intensity=lambda q, qd, tau: {"general": np.full(3, 0.3), "knee": np.array([0.2, 1.0 + 1e-9, 0.1])})
    seen = []

    def solve(setup, params, progress, start):
        seen.append((dict(params), start))
        if params["strength_capacity:knee"] < 0.5:
            return [("feasible", _stage(False, np.zeros(4), worst="strength_limits@stance[1] strength_limits:knee_flexion_l:flexion")),
                    ("optimal", _stage(False, np.zeros(4)))]
        return [("feasible", _stage(True, np.ones(4))), ("optimal", _stage(True, np.full(4, 2.0)))]

    ev = {"t": np.array([0.0, 0.6, 1.2]), "q": np.zeros((2, 3)), "qd": np.zeros((2, 3)), "tau": np.zeros((2, 3))}
    pred = ls.LiftPredictor(fake_setup([term]), solve=solve, scales=lambda s, x, p: {"cost_scale:effort": 7.0},
                            evaluate=lambda s, x, p: ev,
                            measures=lambda s, e: {"hip_flexion_deg": 80.0, "knee_flexion_deg": 60.0, "peak_tau_lumbar_Nm": 150.0})
    out = pred({"general": 0.9, "knee": 0.8})
    assert out.success and out.hip_flexion_deg == 80.0 and out.peak_lumbar_torque_Nm == 150.0
    assert out.intensity["knee"].max() == 1.0  # round-off above the bound clipped
    assert seen[0][0] == {"strength_capacity:general": 0.9, "strength_capacity:knee": 0.8} and seen[0][1] is None
    out2 = pred({"general": 0.9, "knee": 0.4})
    # the first lift's normalisation and its optimum as the start of the next
    assert seen[1][0]["cost_scale:effort"] == 7.0 and float(seen[1][1]["P"][0, 0]) == 2.0
    assert not out2.success and out2.binding.endswith("knee_flexion_l:flexion")


def test_predictor_needs_strength_term():
    with pytest.raises(InputError):
        ls.LiftPredictor(fake_setup([]))


def test_pareto_retry_from_the_other_neighbour_and_dominated_alignment():
    starts = []

    def solve(setup, params, progress, start):
        w1 = params["cost_weight:effort"]
        s0 = None if start is None else float(start["P"][0, 0])
        starts.append((w1, s0))
        ok = not (w1 == 0.5 and s0 == 1.0)  # fails from above, succeeds from below
        return [("feasible", _stage(True, np.full(4, 9.0))), ("optimal", _stage(ok, np.full(4, w1)))]

    # w1 = 0 gives a point worse in both terms than w1 = 0.5: dominated, at its own row
    table = {1.0: (1.0, 3.0), 0.5: (2.0, 2.0), 0.0: (2.5, 2.5)}
    df, meta = ls.pareto_front("task.yaml", "box_9kg", [1.0, 0.5, 0.0], build=lambda *a: fake_setup(), solve=solve,
                               costs=lambda s, x, p: dict(zip(("effort", "stability"), table[float(x[0])])),
                               scales=lambda s, x, p: {"cost_scale:effort": 1.0, "cost_scale:stability": 1.0})
    assert starts == [(1.0, None), (0.5, 1.0), (0.0, 1.0), (0.5, 0.0)]  # the retry from w1 = 0, the other side
    row = df.set_index("w1").loc[0.5]
    assert row.success and row.attempts == 2 and row.start_from_w1 == 0.0 and row.solve_order == 3
    assert df.w1.tolist() == [0.0, 0.5, 1.0]
    assert df.dominated.tolist() == [True, False, False]
    assert meta["n_nondominated"] == 2 and not meta["stability_monotone"]


def test_torque_binding_names_the_joint_when_the_worst_row_does_not():
    labels = ["point_position@stance[5]", "joint_torques@stance[0] hip_flexion_r",
              "strength_limits@stance[0] strength_limits:knee_flexion_l:flexion"]
    # g: the rows' scaled values; bounds: point row == 0, torque row in [-1, 1], strength row >= 0
    nlp = SimpleNamespace(glabels=labels, lbg=np.array([0.0, -1.0, 0.0]), ubg=np.array([0.0, 1.0, np.inf]),
                          gscale=np.array([1.0, 216.0, 300.0]), fg=lambda x, p: (0.0, np.array([0.5, 0.9, -0.1])))
    setup = fake_setup()
    setup.nlp = nlp
    row, viol = ls.torque_binding(setup, np.zeros(4), np.zeros(1))
    assert row == labels[2] and viol == pytest.approx(30.0)  # 0.1 x 300 N m violated
    stages = {"feasible": _stage(False, np.zeros(4), worst=labels[0]), "optimal": _stage(False, np.zeros(4))}
    out, x = ls._point_row(setup, stages, None, None)
    assert x is None and out["status"] == ls.CANNOT_LIFT and out["binding"] == labels[0]
    assert out["binding_joint"] == "knee_flexion_l" and out["binding_direction"] == "flexion"
    assert ls.torque_binding(fake_setup(), np.zeros(4), np.zeros(1))[0] == ""
