"""One solver module (issue 18, "one engine"): predyn.predict.solver is the only module of
src/predyn that builds an IPOPT solver; its options are IPOPT_DEFAULTS with a caller's
overrides (a task's max_iter reaches the solver, the defaults it does not name stay)."""

from __future__ import annotations

import re
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import predyn.predict.solver as solver_mod
from predyn.predict.assembled import IPOPT_OPTIONS, AssembledNLP, Layout, NodeGroup
from predyn.predict.solver import IPOPT_DEFAULTS, QUIET, flat_options, ipopt_option_error, ipopt_options, nlp_solver

SRC = Path(__file__).resolve().parents[1] / "src" / "predyn"
SOLVER_FILE = Path(solver_mod.__file__).resolve()


def test_only_the_solver_module_calls_nlpsol():
    """`grep -rn "nlpsol(" src/` (the issue's check) and any `.nlpsol` attribute (an alias
    of casadi's) find the solver module only."""
    found = {}
    for f in sorted(SRC.rglob("*.py")):
        text = f.read_text(encoding="utf-8")
        hits = [i + 1 for i, line in enumerate(text.splitlines()) if "nlpsol(" in line or re.search(r"\.nlpsol\b", line)]
        if hits:
            found[str(f.relative_to(SRC))] = hits
    assert list(found) == [str(SOLVER_FILE.relative_to(SRC))], found
    assert "ca.nlpsol(" in SOLVER_FILE.read_text(encoding="utf-8")


def test_ipopt_options_merge_over_the_defaults():
    assert ipopt_options() == IPOPT_DEFAULTS and ipopt_options() is not IPOPT_DEFAULTS
    o = ipopt_options(max_iter=7)
    assert o["ipopt.max_iter"] == 7
    assert {k: v for k, v in o.items() if k != "ipopt.max_iter"} == {k: v for k, v in IPOPT_DEFAULTS.items() if k != "ipopt.max_iter"}
    # layers in order, keywords last; None removes a default; nested ipopt dicts flatten
    o = ipopt_options({"ipopt.tol": 1e-3, "expand": True}, {"ipopt": {"tol": 1e-4, "mu_init": 0.1}}, constr_viol_tol=None)
    assert o["ipopt.tol"] == 1e-4 and o["ipopt.mu_init"] == 0.1 and o["expand"] is True
    assert "ipopt.constr_viol_tol" not in o and "ipopt" not in o
    assert flat_options({"ipopt": {"a": 1}, "print_time": False}) == {"ipopt.a": 1, "print_time": False}
    assert IPOPT_DEFAULTS["ipopt.max_iter"] == 3000  # the defaults are not changed by a merge
    assert all(k in IPOPT_DEFAULTS for k in QUIET)


def _rosenbrock():
    x = ca.SX.sym("x", 2)
    return {"x": x, "f": (1 - x[0]) ** 2 + 100 * (x[1] - x[0] ** 2) ** 2, "g": x[0] + x[1]}


def test_a_max_iter_override_reaches_ipopt_and_the_quiet_defaults_stay(capfd):
    nlp = _rosenbrock()
    free = nlp_solver("free", nlp, ipopt_options())
    res = free(x0=[-1.2, 1.0], lbg=-10, ubg=10)
    assert free.stats()["success"] and free.stats()["iter_count"] > 3
    np.testing.assert_allclose(np.asarray(res["x"]).ravel(), [1.0, 1.0], atol=1e-6)
    capped = nlp_solver("capped", nlp, ipopt_options(max_iter=3))
    capped(x0=[-1.2, 1.0], lbg=-10, ubg=10)
    st = capped.stats()
    assert st["iter_count"] == 3 and st["return_status"] == "Maximum_Iterations_Exceeded"
    assert capfd.readouterr().out == ""  # print_level 0, no banner, no timing: the defaults


def _tiny_assembled(options=None):
    """A one-DOF AssembledNLP: q(u) through 4 control points, cost (q - p)^2 + qd^2 at 5
    nodes, q(0) = 0."""
    lay = Layout(("a",), 4, 1.0)
    y, p = ca.SX.sym("y", 3), ca.SX.sym("p", 1)
    path = ca.Function("path", [y, p], [ca.SX(0, 1), (y[0] - p[0]) ** 2 + y[1] ** 2])
    start = ca.Function("start", [y, p], [y[0], ca.SX(0)])
    groups = [
        NodeGroup("path", np.linspace(0, 1, 5)[:, None], path, np.zeros(0), np.zeros(0), np.ones(0), np.full(5, 0.2)),
        NodeGroup("start", np.zeros((1, 1)), start, np.zeros(1), np.zeros(1), np.ones(1), np.zeros(1)),
    ]
    return AssembledNLP(lay, groups, 1, -np.full(lay.n_x, 5.0), np.full(lay.n_x, 5.0), options=options)


def test_a_task_ipopt_field_reaches_the_whole_body_solver(monkeypatch):
    """A task file's `ipopt: {max_iter: 2}` (as lifting and wholebody pass it) is in the
    options the solver is built with; the engine's other settings stay, and a stage's
    options go over both."""
    built = []
    real = solver_mod._nlpsol
    monkeypatch.setattr(solver_mod, "_nlpsol", lambda name, nlp, opts: built.append((name, dict(opts))) or real(name, nlp, opts))
    task_ipopt = {"max_iter": 2}
    nlp = _tiny_assembled({f"ipopt.{k}": v for k, v in task_ipopt.items()})
    name, opts = built[-1]
    assert name == "predyn_wholebody" and opts["ipopt.max_iter"] == 2
    plain = {k: v for k, v in opts.items() if not isinstance(v, ca.Function)}
    assert plain == {**IPOPT_OPTIONS, "ipopt.max_iter": 2}
    assert IPOPT_OPTIONS == ipopt_options(tol=1e-6, max_iter=1000, hessian_approximation=None)
    out = nlp.solve(np.zeros(nlp.layout.n_x), np.array([1.0]), "optimal")
    assert out["iterations"] == 2 and out["status"] == "Maximum_Iterations_Exceeded"
    nlp.solver_for({"ipopt.mu_init": 1e-3})
    assert built[-1][1]["ipopt.max_iter"] == 2 and built[-1][1]["ipopt.mu_init"] == 1e-3 and built[-1][1]["ipopt.tol"] == 1e-6


def test_a_posture_task_ipopt_field_reaches_its_solvers(monkeypatch):
    from predyn.posture import PostureProblem, load_posture_task
    from predyn.posture.problem import POSTURE_IPOPT

    built = {}
    real = solver_mod._nlpsol
    monkeypatch.setattr(solver_mod, "_nlpsol", lambda name, nlp, opts: built.__setitem__(name, dict(opts)) or real(name, nlp, opts))
    task = load_posture_task(Path(__file__).resolve().parents[1] / "config" / "tasks" / "posture_arm3.yaml")
    task.data["ipopt"] = {"max_iter": 7}
    PostureProblem(task)
    expect = ipopt_options({"error_on_fail": False}, {"ipopt": POSTURE_IPOPT}, max_iter=7)
    assert built["posture"] == built["posture_ori"] == expect
    assert expect["ipopt.mu_strategy"] == "monotone" and expect["ipopt.print_level"] == 0
    # the closest-point problems keep their own iteration limit over the task's
    assert built["closest"]["ipopt.max_iter"] == 60 and built["closest"]["ipopt.tol"] == 1e-10


def test_option_check_names_the_bad_option():
    assert ipopt_option_error({"max_iter": 5}) is None
    assert "No such IPOPT option" in ipopt_option_error({"max_itr": 5})
    assert ipopt_option_error({"max_iter": "many"}) is not None


@pytest.mark.parametrize("bad", [{"max_itr": 10}])
def test_wholebody_task_check_uses_the_solver_module(bad):
    from predyn.errors import InputError
    from predyn.tasks.body_task import _check_ipopt

    with pytest.raises(InputError, match="max_itr"):
        _check_ipopt(bad, "task.yaml", "ipopt")
    _check_ipopt({"max_iter": 10}, "task.yaml", "ipopt")
