"""The small tasks on the assembled per-node engine (predyn.predict.node_problem) against
an independent build of the same case as one MX graph (tests/mx_problem.py, the tests'
oracle): same variables, constraints, optimum and profiles."""

from __future__ import annotations

import numpy as np
import pytest

from predyn.predict.node_problem import NodeProblem
from predyn.tasks import build_case, load_task
from predyn.tasks.run import run_feasible, run_optimal, solution_profiles

from conftest import REPO
from mx_problem import MXProblem

TASKS = REPO / "config" / "tasks"


def _both(task, case, **trc):
    spec = load_task(TASKS / task)
    out = {}
    for engine, nlp in (("mx", MXProblem), ("assembled", NodeProblem)):
        setup = build_case(spec, case, root=REPO, overrides={"transcription": trc}, nlp=nlp)
        first, r1 = run_feasible(setup)
        sol, r2 = run_optimal(setup, first.x_flat, first.success, first.status)
        out[engine] = (setup, sol, r2, solution_profiles(setup, sol, 101))
    return out


@pytest.mark.parametrize("task,case", [("pendulum.yaml", "case1_mintime"), ("pendulum.yaml", "case3_minmax"),
                                       ("arm2_lift.yaml", "lift"), ("arm2_time_optimal.yaml", "time_optimal")])
def test_assembled_engine_equals_mx_engine(task, case):
    both = _both(task, case, control_points=10)
    (sm, solm, rm, pm), (sa, sola, ra, pa) = both["mx"], both["assembled"]
    assert isinstance(sm.problem, MXProblem) and isinstance(sa.problem, NodeProblem)
    assert ra["success"] and rm["success"]
    assert (ra["n_variables"], ra["n_constraints"]) == (rm["n_variables"], rm["n_constraints"])
    assert sola.T == pytest.approx(solm.T, rel=1e-8)
    assert ra["objective"] == pytest.approx(rm["objective"], rel=1e-8)
    for col in ("q", "qd", "tau"):
        scale = max(np.abs(pm[col]).max(), 1.0)
        np.testing.assert_allclose(pa[col], pm[col], atol=1e-6 * scale, err_msg=col)
    # the evaluated quantities agree at the same point
    va, vm = sa.problem.values(solm.x_flat, solm.p_flat), sm.problem.values(solm.x_flat, solm.p_flat)
    for k in ("J", "T", "tau_constraint", "tau_quadrature"):
        np.testing.assert_allclose(va[k], vm[k], rtol=1e-10, atol=1e-12, err_msg=k)
    assert sa.problem.max_violation(solm.x_flat, solm.p_flat) == pytest.approx(sm.problem.max_violation(solm.x_flat, solm.p_flat), abs=1e-12)


def test_torque_variables_on_the_assembled_engine_equal_the_mx_build():
    """Book sec. 5.2's torque control points (free T): the assembled build has the MX
    build's variables, rows (the dynamics rows first), optimum and profiles, and its
    torque spline meets the inverse dynamics at the Greville abscissae."""
    both = _both("arm2_lift.yaml", "lift", control_points=8, torque_variables=True)
    (sm, solm, rm, pm), (sa, sola, ra, pa) = both["mx"], both["assembled"]
    assert isinstance(sm.problem, MXProblem) and isinstance(sa.problem, NodeProblem)
    assert sa.problem.layout.extra_channels == sa.model.ndof and ra["success"] and rm["success"]
    n_ctrl = sa.transcription.spline.n_control
    plain = build_case(load_task(TASKS / "arm2_lift.yaml"), "lift", root=REPO, overrides={"transcription": {"control_points": 8}})
    assert ra["n_variables"] == plain.problem.n_variables + sa.model.ndof * n_ctrl == rm["n_variables"]
    assert ra["n_constraints"] == rm["n_constraints"]
    assert sola.T == pytest.approx(solm.T, rel=1e-7)
    assert ra["objective"] == pytest.approx(rm["objective"], rel=1e-8)
    np.testing.assert_allclose(sola.x["Ptau"], solm.x["Ptau"], atol=1e-5 * np.abs(solm.x["Ptau"]).max())
    for col in ("q", "tau"):
        np.testing.assert_allclose(pa[col], pm[col], atol=1e-6 * max(np.abs(pm[col]).max(), 1.0), err_msg=col)
    g = sa.problem.rows[0]
    vals = sa.problem.values(sola.x_flat, sola.p_flat)
    assert (g.name, g.n) == ("dynamics", sa.model.ndof * n_ctrl) and np.abs(vals["g"][: g.n]).max() < 1e-7