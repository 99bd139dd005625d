"""A diagnosis (docs/realism.md, "Torque limits between the knots"): the walking case's
optimum with every DOF's torque limits at the knots only, checked against the task's own
rows (the legs' limits at every quadrature point), then the task's problem warm started
from it. Usage: benchmarks/torque_limits_knots_vs_all.py [case]  (default step)"""
import sys, time
from pathlib import Path
import numpy as np
REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))
import yaml
from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task
from predyn.tasks.wholebody_run import solve_stages
from predyn.tasks.named import named_trajectory
case = sys.argv[1] if len(sys.argv) > 1 else "step"
task = load_wholebody_task(REPO / "config/tasks/walking.yaml")
terms = yaml.safe_load((REPO / "config/tasks/walking.yaml").read_text())["terms"]
lim = lambda t: t["type"] == "joint_torques" and t.get("mode") == "path"  # noqa: E731
first = next(k for k, t in enumerate(terms) if lim(t))
knots = {"terms": [dict(type="joint_torques", mode="path", grid="knots") if k == first else t
                   for k, t in enumerate(terms) if k == first or not lim(t)]}
data = REPO.parent / "shared" / "data"
sk = build_wholebody_case(task, case, root=REPO, overrides=knots, data_dir=data)
st = dict(solve_stages(sk)); xk = st["optimal"]["x"]
print("knots-only:", st["optimal"]["status"], "J", st["optimal"]["objective"], flush=True)
sa = build_wholebody_case(task, case, root=REPO, data_dir=data)
nlp = sa.nlp
p = st["optimal"]["p"]
g = np.asarray(nlp.fg(xk, p)[1]).ravel()
v = np.maximum(np.maximum(nlp.lbg - g, g - nlp.ubg), 0.0)
tl = np.array(["joint_torques" in lb for lb in nlp.glabels])
print("rows", len(g), "torque rows", tl.sum())
# torque rows: g = tau/limit in [-1, 1]
print("max |tau/limit| at the task's rows:", np.abs(g[tl]).max(), "worst", nlp.glabels[int(np.argmax(np.where(tl, np.abs(g), 0)))])
print("max violation of the other rows:", (v * np.abs(nlp.gscale))[~tl].max())
t0 = time.perf_counter()
wa = dict(solve_stages(sa, start=named_trajectory(sk, xk)))
print("the task's rows warm started from it:", wa["optimal"]["status"], "J", wa["optimal"]["objective"], "its", wa["feasible"]["iterations"], "+", wa["optimal"]["iterations"], f"{time.perf_counter()-t0:.1f} s", flush=True)
