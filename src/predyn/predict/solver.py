"""The one place that builds IPOPT solvers (issue 18, "one engine").

Every solver of predyn (the assembled engine's AssembledNLP, the posture problems, the
lifting task's static posture, motion-capture IK, the task files' option check) is
created by `nlp_solver` here, from options merged by
`ipopt_options` over one set of defaults, `IPOPT_DEFAULTS`. A caller passes only what it
does differently; `None` as a value removes a default (IPOPT's own setting applies
then), so a caller that never set e.g. `constr_viol_tol` keeps IPOPT's own value.

Options are CasADi nlpsol options with IPOPT's under the `ipopt.` prefix
(`{"ipopt.max_iter": 300, "print_time": False}`); a nested `{"ipopt": {...}}` is
accepted and flattened (CasADi reads both the same way).

    opts = ipopt_options(max_iter=300, mu_strategy=None)      # IPOPT names as keywords
    opts = ipopt_options({"error_on_fail": False}, {"ipopt": task_ipopt})
    solver = nlp_solver("name", {"x": x, "f": f, "g": g}, opts)
"""

from __future__ import annotations

from collections.abc import Mapping

import casadi as ca

__all__ = ["IPOPT_DEFAULTS", "QUIET", "flat_options", "ipopt_option_error", "ipopt_options", "nlp_solver"]

PLUGIN = "ipopt"

# The defaults every solver starts from (the small engine's settings since its first
# version); each caller's differences are its own overrides, next to its call.
IPOPT_DEFAULTS = {
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "ipopt.tol": 1e-8,
    "ipopt.constr_viol_tol": 1e-8,
    "ipopt.max_iter": 3000,
    "ipopt.hessian_approximation": "exact",
    "ipopt.mu_strategy": "adaptive",
    "print_time": False,
}
# the output settings of the defaults (no banner, no iteration log, no timing line)
QUIET = ("ipopt.print_level", "ipopt.sb", "print_time")


def flat_options(opts):
    """CasADi options with a nested `{"ipopt": {...}}` flattened to `"ipopt.name"` keys; other entries (including Function values such as
    grad_f) unchanged."""
    out = {}
    for k, v in (opts or {}).items():
        if k == PLUGIN and isinstance(v, Mapping):
            out.update({f"{k}.{k2}": v2 for k2, v2 in v.items()})
        else:
            out[k] = v
    return out


def ipopt_options(*overrides, **ipopt):
    """IPOPT_DEFAULTS with `overrides` (CasADi option dicts, applied in order) and then
    the keyword IPOPT options (`max_iter=300` is `"ipopt.max_iter": 300`) over them. A
    value None removes the option (the solver's own default applies). Returns a new flat
    dict."""
    out = dict(IPOPT_DEFAULTS)
    for layer in (*overrides, {f"{PLUGIN}.{k}": v for k, v in ipopt.items()}):
        for k, v in flat_options(layer).items():
            if v is None:
                out.pop(k, None)
            else:
                out[k] = v
    return out


def _nlpsol(name, nlp, options):
    """The only ca.nlpsol of predyn: an IPOPT solver of `nlp` (a dict x, p, f, g or the
    path of a compiled NLP library) with exactly `options`."""
    return ca.nlpsol(name, PLUGIN, nlp, options)


def nlp_solver(name, nlp, options=None):
    """IPOPT solver `name` of `nlp` ({"x", "f"} and optionally "p", "g") with exactly
    `options` (build them with ipopt_options; None: IPOPT_DEFAULTS)."""
    return _nlpsol(name, nlp, ipopt_options() if options is None else options)


def ipopt_option_error(ipopt):
    """None if IPOPT accepts the options `ipopt` ({name: value}, no prefix), else the last
    line of CasADi's error: a one-variable solver is built with them over the quiet
    defaults (CasADi rejects an unknown name or a value of the wrong type there)."""
    x = ca.SX.sym("x")
    opts = {k: IPOPT_DEFAULTS[k] for k in QUIET}
    opts.update({f"{PLUGIN}.{k}": v for k, v in ipopt.items()})
    try:
        _nlpsol("ipopt_option_check", {"x": x, "f": x * x}, opts)
    except RuntimeError as err:
        return str(err).strip().splitlines()[-1]
    return None
