"""The small engine's predictor (predyn.predict.problem, tasks/build.py): one case of a
task file (config/tasks/*.yaml, e.g. the two-link lift arm2_lift.yaml) with its terms
replaced by the candidate terms, each weight the NLP parameter `cost_weight:<type>`
(predyn.predict.objectives.ParameterWeighted), built once.

predict(weights, params) solves the optimal stage warm started from the last solution of
the same condition (its NLP parameters, e.g. `load:hand_load`), the first one from that
condition's feasible stage (J = constant from the case's initial guess), and returns the
joint angles (deg; prismatic DOFs in m) on 0..100 % of the motion's duration.
"""

from __future__ import annotations

import numpy as np

from predyn.identify.metrics import grid


def term_specs(terms):
    """Term entries of the task schema from candidate terms (a type name or an entry)."""
    return [{"type": t} if isinstance(t, str) else dict(t) for t in terms]


class SmallEnginePredictor:
    engine = "small"

    def __init__(self, task_file, case, terms, root=".", n_points=101, progress=None):
        from predyn.tasks.build import build_case
        from predyn.tasks.run import profile_function
        from predyn.tasks.spec import load_task

        self.progress = progress or (lambda m: None)
        self.spec = load_task(task_file, root=root)
        specs = term_specs(terms)
        self.names = [t["type"] for t in specs]
        self.file_weights = {t["type"]: float(t.get("weight", 1.0)) for t in specs}
        self.setup = build_case(self.spec, case, root=root, progress=None, overrides={"terms": specs}, weight_parameters=True)
        self.n_points = int(n_points)
        self.profiles = profile_function(self.setup, self.n_points)
        self.determinants = list(self.setup.model.dof_names)
        self.build_s = self.setup.problem.build_s
        self._feasible, self._last = {}, {}
        self.n_solves = 0

    @property
    def task(self):
        return self.spec.name

    def default_weights(self):
        """The weights the candidate entries give (1 each when unstated), normalised."""
        s = sum(self.file_weights.values())
        return {k: v / s for k, v in self.file_weights.items()}

    def reset(self):
        """Forget the warm starts (the next solves start from the feasible stage)."""
        self._last = {}

    @staticmethod
    def _key(params):
        return tuple(sorted((k, tuple(np.atleast_1d(np.asarray(v, float)).tolist())) for k, v in params.items()))

    def _start(self, params):
        key = self._key(params)
        if key in self._last:
            return self._last[key]
        if key not in self._feasible:
            pb = self.setup.problem
            sol = pb.solve(weight=0.0, params=dict(params), stage="feasible")
            self.n_solves += 1
            if not sol.success:
                raise RuntimeError(f"{self.spec.path} case {self.setup.name}: the feasibility stage failed ({sol.status}) "
                                   f"with parameters {params}: nothing to identify")
            self._feasible[key] = pb.warm_start_from(sol)
        return self._feasible[key]

    def curves(self, x_flat, p_flat):
        q = np.asarray(self.profiles(x=x_flat, p=p_flat)["q"])
        return {n: (np.rad2deg(q[i]) if self.setup.model.joints[i].revolute else q[i]) for i, n in enumerate(self.determinants)}

    def predict(self, weights, params=None):
        """({dof: (n,)} on metrics.grid(n), {success, status, solve_s, T})."""
        params = dict(params or {})
        x0 = self._start(params)
        p = {**params, **{f"cost_weight:{n}": float(weights[n]) for n in self.names}}
        sol = self.setup.problem.solve(x0, params=p, weight=1.0, stage="optimal")
        self.n_solves += 1
        if sol.success:
            self._last[self._key(params)] = sol.x_flat
        return self.curves(sol.x_flat, sol.p_flat), {"success": sol.success, "status": sol.status, "solve_s": sol.solve_s,
                                                     "T": sol.T}

    @property
    def pct(self):
        return grid(self.n_points)
