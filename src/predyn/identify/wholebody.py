"""The whole-body engine's predictor: one walking case (predyn.tasks.wholebody) or lifting
case (predyn.tasks.lifting), built once, its candidate cost terms' weights the NLP
parameters `cost_weight:<name>` (predyn.tasks.body_case.name_cost_terms). Cost terms not
among the candidates keep their file weight; terms listed in `add_terms` (cost terms the
case does not have, e.g. zmp_support as a cost) are appended to the case's terms, and the
cost terms named in `drop_terms` left out (a fit over the task's other terms without them).

Each term is divided by its value at the feasible solution (`cost_scale:<name>`, book
eq. 8.19), computed once so that the weights mean the same in every evaluation, or by
its fixed `cost_scale` where the task file gives one (then the weights mean what the
task's do). Each solve (predyn.tasks.wholebody_run.solve_stages) is warm started from the
previous solution and its multipliers: a warm start that meets every constraint skips the
feasibility stage and its optimal stage starts from the primal-dual point. With
`inner_start: guess` every optimal stage starts instead from the feasible point of the
task's initial guess (solved once: the feasibility stage does not depend on the weights),
the path the task's own prediction takes, so that the weights found give the same
prediction in a case that uses them (the warm-started chain can end in other local optima:
docs/realism.md, "Heel rise adopted, and the weights fitted again").

Curves (deg) on 0..100 %: walking, the left side's stride of
predyn.validate.walking.stride_curves (the step and its mirror; time-normalised);
lifting, the six determinants of predyn.validate.lifting over % lift height.
"""

from __future__ import annotations

import numpy as np

from predyn.identify.metrics import grid, resample

WALKING_DETERMINANTS = ("hip_flexion_l", "knee_flexion_l", "ankle_dorsiflexion_l", "hip_adduction_l", "pelvic_tilt",
                        "pelvic_obliquity", "pelvic_rotation")
LIFTING_DETERMINANTS = ("hip_flexion", "knee_flexion", "ankle_dorsiflexion", "trunk_flexion", "shoulder_flexion",
                        "elbow_flexion")


def task_kind(task_file):
    """'walking' (kind: wholebody), 'lifting' (kind: lifting) or 'small' (a task.schema file)."""
    from predyn.schemas import read_yaml

    kind = (read_yaml(task_file) or {}).get("kind")
    return {"wholebody": "walking", "lifting": "lifting"}.get(kind, "small")


class WholeBodyPredictor:
    def __init__(self, task_file, case, terms, add_terms=(), root=".", data_dir=None, n_points=101, progress=None,
                 side="mean", rest_tol_m=0.002, drop_terms=(), inner_start="previous"):
        from predyn.errors import InputError

        if inner_start not in ("previous", "guess"):
            raise InputError(task_file, "inner_start", "previous or guess", inner_start)
        self.inner_start = inner_start

        self.progress = progress or (lambda m: None)
        self.engine = task_kind(task_file)
        if self.engine == "walking":
            from predyn.tasks.wholebody import build_wholebody_case as build
            from predyn.tasks.wholebody import load_wholebody_task as load
        else:
            from predyn.tasks.lifting import build_lifting_case as build
            from predyn.tasks.lifting import load_lifting_task as load
        self.task_obj = load(task_file)
        base = self.task_obj.case(case)
        extra = [{**dict(t), "mode": "cost"} for t in add_terms]
        drop = set(drop_terms)
        named = {t.get("name") for t in base["terms"] if t.get("mode") == "cost"}
        if drop - named:
            raise InputError(task_file, f"cases.{case}.terms", f"drop_terms naming cost terms of the case ({sorted(n for n in named if n)})",
                             sorted(drop - named))
        kept = [t for t in base["terms"] if not (t.get("mode") == "cost" and t.get("name") in drop)]
        overrides = {"terms": kept + extra} if extra or drop else {}
        self.progress(f"building {self.task_obj.name}/{case}")
        self.setup = build(self.task_obj, case, root=root, progress=None, overrides=overrides, data_dir=data_dir)
        self.build_s = self.setup.build_s
        cost = {t.name: t for t in self.setup.terms if t.mode == "cost"}
        self.names = [t if isinstance(t, str) else t["name"] for t in terms]
        missing = [n for n in self.names if n not in cost]
        if missing:
            raise InputError(task_file, f"cases.{case}.terms", f"candidate cost terms among the case's ({sorted(cost)})", missing)
        self.file_weights = {n: float(cost[n].weight) for n in self.names}
        self.n_points, self.side, self.rest_tol_m = int(n_points), side, float(rest_tol_m)
        self.determinants = list(WALKING_DETERMINANTS if self.engine == "walking" else LIFTING_DETERMINANTS)
        self._scales, self._last = None, None
        self.n_solves = 0

    @property
    def task(self):
        return self.task_obj.name

    @property
    def pct(self):
        return grid(self.n_points)

    def default_weights(self):
        s = sum(self.file_weights.values())
        if s <= 0:
            return {k: 1.0 / len(self.file_weights) for k in self.file_weights}
        return {k: v / s for k, v in self.file_weights.items()}

    def reset(self):
        self._last = None

    def _normalisation(self, params):
        """cost_scale:<name> of every cost term at the feasible solution (once)."""
        from predyn.tasks.named import map_named, named_trajectory
        from predyn.tasks.wholebody_run import cost_scales, stage_options

        if self._scales is None:
            s, nlp = self.setup, self.setup.nlp
            x0 = s.layout.pack(s.initial_guess())
            feas = nlp.solve(x0, s.params.pack({**params, "objective_weight": 0.0}), "feasible", stage_options(s, "feasible"))
            self.n_solves += 1
            if not feas["success"] and feas["max_violation"] >= 1e-8:
                raise RuntimeError(f"{self.task_obj.path} case {s.name}: the feasibility stage failed ({feas['status']})")
            named = named_trajectory(s, feas["x"])
            self._scales = cost_scales(s, map_named(s, named), params)
            self._last = self._feasible = named
            fixed = {t.name: t.cost_scale for t in s.terms if t.mode == "cost" and t.cost_scale is not None}
            self.progress("normalisation at the feasible solution: " + ", ".join(f"{k} {v:.10g}" for k, v in self._scales.items())
                          + ("; fixed in the task file: " + ", ".join(f"{k} {v:.10g}" for k, v in fixed.items()) if fixed else ""))
        return self._scales

    def predict(self, weights, params=None):
        from predyn.tasks.named import named_trajectory
        from predyn.tasks.wholebody_run import evaluate_grid, solve_stages

        params = dict(params or {})
        p = {**params, **self._normalisation(params), **{f"cost_weight:{n}": float(weights[n]) for n in self.names}}
        start = self._feasible if self.inner_start == "guess" else self._last
        out = dict(solve_stages(self.setup, p, progress=None, start=start))
        # the feasibility stage when it ran, and an optimal stage solved again without the
        # start's multipliers (wholebody_run.solve_stages)
        self.n_solves += 1 + int(out["feasible"]["iterations"] > 0) + int(out["optimal"].get("warm_start", "").startswith("primal ("))
        opt = out["optimal"]
        use = opt if opt["success"] else out["feasible"]
        if opt["success"]:
            self._last = named_trajectory(self.setup, opt["x"], opt)
        ev = evaluate_grid(self.setup, use["x"], use["p"], int(self.task_obj.data.get("output", {}).get("profile_points", 101)))
        solve_s = float(out["feasible"]["solve_s"]) + float(opt["solve_s"])
        return self.curves(ev), {"success": bool(opt["success"]), "status": str(opt["status"]), "solve_s": solve_s}

    def curves(self, ev):
        from predyn.tasks.wholebody_run import grf_table, grid_profiles

        s = self.setup
        prof = grid_profiles(s, ev)
        if self.engine == "walking":
            from predyn.validate.determinants import pelvis_asis_psis_tilt
            from predyn.validate.walking import stride_curves

            c = stride_curves(prof, grf_table(ev), None, s.body.mass, asis_psis_tilt_deg=pelvis_asis_psis_tilt(s.model),
                              mirror=int(s.gait.get("steps", 1)) == 1)
            return {d: resample(g["pct"], g["value"], self.n_points) for d, g in c.groupby("quantity") if d in self.determinants}
        from predyn.validate.lifting import lift_curves, predicted_series, six_determinants

        box = s.extra_tables(ev)["box"][0]
        t, dets = predicted_series(prof, s.model)
        _, c = lift_curves(t, six_determinants(dets, self.side), box["time"], box["y"], self.n_points, self.rest_tol_m,
                           where="predicted box")
        return {d: np.asarray(v, float) for d, v in c.items()}
