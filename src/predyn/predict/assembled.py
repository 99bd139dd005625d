"""An NLP over B-spline control points whose derivatives are assembled from per-node
functions (PERFORMANCE.md: "Per-evaluation-point SX functions, assembled derivatives").

A *node* is a tuple of normalised times (one time for a path constraint or a quadrature
point, two for a symmetry condition between 0 and T). Its local vector y stacks, for each
of its times, q, qd, qdd of the active DOFs (rad, m, per s, per s^2) and then every
auxiliary variable; y = A_k x + b_k is affine in the NLP variables x (the spline basis is
linear and T is fixed).

Free final time (Layout.free_time): T (s) is the auxiliary variable "T", so it is in
every node's y. The node matrix then gives the derivatives in normalised time u = t / T
(dq/du, d2q/du2), and the engine wraps each group's function h(y, p) into
h'(y', p) = h(y(y'), p) with qd = (dq/du) / T, qdd = (d2q/du2) / T^2 (node times are
u T); a group whose cost is an integral (`time_weighted`: weights are the quadrature
weights in u) has its cost multiplied by T. The derivatives stay assembled per node:
T is one more entry of y. Nodes sharing one SX function h(y, p) -> (g[n_g], c) form a
`NodeGroup`. The NLP is

    min  sum_groups sum_k w_k c(y_k, p)      s.t.  lb <= g(y_k, p) <= ub,  lbx <= x <= ubx

and its gradient, constraint Jacobian and Lagrangian Hessian are

    grad f = sum_k w_k A_k^T dc/dy,   J = blockdiag(dg/dy) A,
    H = sum_k A_k^T (sigma w_k d2c/dy2 + sum_i lam_ki d2g_i/dy2) A_k,

handed to nlpsol as its derivative functions, so no global expansion happens and the
solver's inner loop evaluates only small dense per-node functions.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np
import scipy.sparse as sp

from predyn.predict.bspline import ClampedBSpline
from predyn.predict.solver import ipopt_options, nlp_solver

# the whole-body engine's differences from the shared IPOPT_DEFAULTS (predict.solver): a
# looser tolerance, fewer iterations, and no explicit Hessian option (IPOPT's own
# default, exact, applies unless a stage asks for limited-memory)
IPOPT_OPTIONS = ipopt_options(tol=1e-6, max_iter=1000, hessian_approximation=None)


@dataclass
class NodeGroup:
    """Nodes sharing one function. times: (N, m) normalised times; function: SX
    Function (y[n_y], p[n_p]) -> (g[n_g], c[1]); lb, ub, scale: (n_g,) bounds in the
    scaled units and the constraint's own units per scaled unit; weights: (N,) cost weight
    of each node (quadrature weight times T for integrals); labels: (n_g,) row names."""

    name: str
    times: np.ndarray
    function: ca.Function
    lb: np.ndarray
    ub: np.ndarray
    scale: np.ndarray
    weights: np.ndarray
    labels: list = field(default_factory=list)
    # optional split through the inverse dynamics: function(y, p) = outer(y, inner(y, p), p)
    # with inner (y, p) -> z the node's tau_raw and outer (y, z, p) -> (g, c[, r]); the
    # Lagrangian Hessian is then assembled by the chain rule through z (AssembledNLP)
    outer: ca.Function | None = None
    inner: ca.Function | None = None
    # a callable building the Function (y, p) -> (z, dz/dy) of inner in closed form, or None
    inner_jac: object = None
    # inner reads phi(y) where this is set (SX Function y -> the terms' y: a warped
    # Layout's physical derivatives); inner's derivatives are then those of the unwarped
    # node (compiled once per body, shared with fixed-duration builds), chained through phi
    inner_map: ca.Function | None = None
    # weights are quadrature weights in u and the cost an integral over [0, T]: the engine
    # multiplies it by T (a number, or the variable T of a free-time Layout; s(u) of a warp)
    time_weighted: bool = False
    # the function reads the engine's y as it is (with a warp: t, s, ds/du per time at its
    # end; the phase-duration rows), not the terms' form
    engine_inputs: bool = False

    def __post_init__(self):
        if not self.labels:
            self.labels = [f"{self.name}[{i}]" for i in range(self.n_g)]

    @property
    def n(self):
        return self.times.shape[0]

    @property
    def n_g(self):
        return self.function.size1_out(0)


@dataclass
class Layout:
    """The NLP variables: control points of the active DOFs (n_a, M) column-major, then
    auxiliary scalars by name, then `extra_channels` more splines' control points
    (n_e, M) column-major (the torques of book sec. 5.2's torque variables, a double
    support's reaction split); T fixed (s) or, with free_time, the auxiliary "T" (s;
    `duration` is then its nominal value); `breakpoints`: the spline's inner knots (None:
    uniform). A node's y: q, qd, qdd per time, the auxiliaries, then the extra channels'
    values per time (never scaled by a free T). `warp` (a predict.time_warp.TimeWarp):
    free phase durations, one rate per phase after everything else in x (named "rates";
    `duration` is then the nominal T); a node's y then ends with t, s, ds/du per time and
    its derivatives are those in u (time_inputs makes them physical)."""

    dof_names: tuple
    n_control: int
    duration: float
    aux_names: tuple = ()
    breakpoints: tuple | None = None
    free_time: bool = False
    extra_channels: int = 0
    warp: object = None

    def __post_init__(self):
        if self.free_time and "T" not in self.aux_names:
            raise ValueError("a free-time Layout needs the auxiliary variable 'T' in aux_names")
        if self.free_time and self.warp is not None:
            raise ValueError("a Layout has a free T or free phase durations (warp), not both")

    def t_index(self):
        """Index of T in x (free time only)."""
        return self.n_active * self.n_control + self.aux_names.index("T")

    @property
    def n_active(self):
        return len(self.dof_names)

    @property
    def spline(self):
        return ClampedBSpline(self.n_control, self.breakpoints)

    @property
    def n_rates(self):
        return 0 if self.warp is None else self.warp.n

    @property
    def rates_offset(self):
        """Index in x of the first phase rate (warp only)."""
        return (self.n_active + self.extra_channels) * self.n_control + len(self.aux_names)

    @property
    def n_x(self):
        return self.rates_offset + self.n_rates

    def n_y_terms(self, m):
        """Size of a node's y as the terms read it (q, qd, qdd per time, aux, extra)."""
        return (3 * self.n_active + self.extra_channels) * m + len(self.aux_names)

    def n_y(self, m):
        """Size of a node's y in the engine (with a warp: t, s, ds/du per time after it)."""
        return self.n_y_terms(m) + (3 * m if self.warp is not None else 0)

    def nominal_rates(self):
        """Equal rates T (s per unit u): the fixed-duration clock."""
        return np.full(self.n_rates, float(self.duration))

    def extra_offset(self, m):
        """Index in a node's y (of m times) of the first extra channel's value."""
        return 3 * self.n_active * m + len(self.aux_names)

    def node_matrix(self, times):
        """Sparse (n_y, n_x) A of one node with the given normalised times (with free time
        or a warp, the derivatives are those in u: the node functions make them physical)."""
        return self.node_matrices(np.asarray(times, float)[None, :])

    def node_matrices(self, times):
        """Sparse (N n_y, n_x) stacked A_k of the nodes with normalised times (N, m): the
        spline basis of all of them at once (equal to stacking node_matrix)."""
        times = np.atleast_2d(np.asarray(times, float))
        N, m = times.shape
        na, M, naux = self.n_active, self.n_control, len(self.aux_names)
        T = 1.0 if (self.free_time or self.warp is not None) else self.duration
        n_y = self.n_y(m)
        rows, cols, vals = [], [], []
        eye = np.arange(na)
        for d in range(3):
            B = self.spline.basis(times.ravel(), d) / T**d  # (N m, M)
            B[np.abs(B) < 1e-15] = 0.0
            r, c = np.nonzero(B)
            k, j = np.divmod(r, m)
            rows.append(((k * n_y + (3 * j + d) * na)[:, None] + eye).ravel())
            cols.append(((c * na)[:, None] + eye).ravel())
            vals.append(np.repeat(B[r, c], na))
        if naux:
            k = np.repeat(np.arange(N), naux)
            a = np.tile(np.arange(naux), N)
            rows.append(k * n_y + 3 * na * m + a)
            cols.append(na * M + a)
            vals.append(np.ones(N * naux))
        ne = self.extra_channels
        if ne:
            B = self.spline.basis(times.ravel(), 0)
            B[np.abs(B) < 1e-15] = 0.0
            r, c = np.nonzero(B)
            k, j = np.divmod(r, m)
            ch = np.arange(ne)
            rows.append(((k * n_y + 3 * na * m + naux + j * ne)[:, None] + ch).ravel())
            cols.append(((na * M + naux + c * ne)[:, None] + ch).ravel())
            vals.append(np.repeat(B[r, c], ne))
        if self.warp is not None:
            # t, s, ds/du per time: linear in the rates
            base = self.n_y_terms(m)
            for d, w in enumerate((-1, 0, 1)):
                B = self.warp.basis(times.ravel(), w)  # (N m, P)
                r, c = np.nonzero(np.abs(B) > 1e-15)
                k, j = np.divmod(r, m)
                rows.append(k * n_y + base + 3 * j + d)
                cols.append(self.rates_offset + c)
                vals.append(B[r, c])
        shape = (N * n_y, self.n_x)
        return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=shape)

    def unpack(self, x):
        """Named trajectory {'P': (n_a, M), aux name: value} of a flat x."""
        x = np.asarray(x, float).ravel()
        na, M = self.n_active, self.n_control
        out = {"P": x[: na * M].reshape((na, M), order="F")}
        for k, name in enumerate(self.aux_names):
            out[name] = float(x[na * M + k])
        if self.extra_channels:
            k, ne = na * M + len(self.aux_names), self.extra_channels
            out["E"] = x[k : k + ne * M].reshape((ne, M), order="F")
        if self.warp is not None:
            out["rates"] = x[self.rates_offset :].copy()
        return out

    def pack(self, named):
        """Flat x of a named trajectory; without "rates" a warped layout starts from the
        nominal (fixed-duration) clock."""
        parts = [np.asarray(named["P"], float).reshape(-1, order="F")]
        parts += [np.atleast_1d(float(named[n])) for n in self.aux_names]
        if self.extra_channels:
            parts.append(np.asarray(named["E"], float).reshape(-1, order="F"))
        if self.warp is not None:
            r = named.get("rates")
            r = self.nominal_rates() if r is None else np.asarray(r, float).ravel()
            if r.size != self.n_rates:
                raise ValueError(f"warm start: {r.size} phase rates but this build has {self.n_rates} phases")
            parts.append(r)
        return np.concatenate(parts)

    def physical(self, y, m):
        """A node's y (engine form, (n_y(m),) or (n_y(m), N)) -> the terms' form: with a
        warp, qd = q_u / s, qdd = q_uu / s^2 - q_u s_u / s^3 and the t, s tail dropped
        (numpy or casadi); else y itself."""
        if self.warp is None:
            return y
        na, base = self.n_active, self.n_y_terms(m)
        cat = np.concatenate if isinstance(y, np.ndarray) else (lambda xs, axis=0: ca.vertcat(*xs))
        parts = []
        for j in range(m):
            b = 3 * na * j
            s, ds = y[base + 3 * j + 1], y[base + 3 * j + 2]
            q, qu, quu = y[b : b + na], y[b + na : b + 2 * na], y[b + 2 * na : b + 3 * na]
            parts += [q, qu / s, quu / s**2 - qu * ds / s**3]
        parts.append(y[3 * na * m : base])
        return cat(parts, axis=0)


def time_inputs(layout, grp):
    """The group as the engine evaluates it over `layout`: with a fixed T, a time-weighted
    group's weights times T; with a free T, its function of y' (derivatives in u, T in
    the auxiliaries) -> h(y, p) with qd = q_u / T, qdd = q_uu / T^2, the cost times T when
    time-weighted (its inverse-dynamics split dropped: the Hessian is AD of the node);
    with free phase durations (layout.warp), _warped."""
    import dataclasses

    if layout.warp is not None:
        return _warped(layout, grp)
    if not layout.free_time:
        if not grp.time_weighted:
            return grp
        return dataclasses.replace(grp, weights=np.asarray(grp.weights, float) * layout.duration, time_weighted=False)
    fun, m, na = grp.function, grp.times.shape[1], layout.n_active
    n_y, n_p = fun.size1_in(0), fun.size1_in(1)
    if n_y != layout.n_y(m):
        raise ValueError(f"group {grp.name}: function input of size {n_y}, layout gives {layout.n_y(m)}")
    y, p = ca.SX.sym("y", n_y), ca.SX.sym("p", n_p)
    T = y[3 * na * m + layout.aux_names.index("T")]
    parts = []
    for j in range(m):
        b = 3 * na * j
        parts += [y[b : b + na], y[b + na : b + 2 * na] / T, y[b + 2 * na : b + 3 * na] / T**2]
    parts.append(y[3 * na * m :])
    outs = fun(ca.vertcat(*parts), p)
    c = outs[1] * T if grp.time_weighted else outs[1]
    wrapped = ca.Function(f"{fun.name()}_free_time", [y, p], [outs[0], c])
    return dataclasses.replace(grp, function=wrapped, outer=None, inner=None, inner_jac=None, time_weighted=False)


def _warped(layout, grp):
    """A group over a warped Layout (free phase durations): its functions of the terms' y
    composed with Layout.physical; a time-weighted cost (one time per node) times s(u), so
    that the weights are quadrature weights in u. The inverse-dynamics split is kept
    (outer composed with the map, inner's derivatives chained through it: NodeGroup.inner_map)."""
    import dataclasses

    if grp.engine_inputs:
        return grp
    m = grp.times.shape[1]
    fun = grp.function
    if fun.size1_in(0) != layout.n_y_terms(m):
        raise ValueError(f"group {grp.name}: function input of size {fun.size1_in(0)}, layout gives {layout.n_y_terms(m)}")
    if grp.time_weighted and m != 1:
        raise ValueError(f"group {grp.name}: a time-weighted cost needs one time per node, got {m}")
    n_p = fun.size1_in(1)
    y, p = ca.SX.sym("y", layout.n_y(m)), ca.SX.sym("p", n_p)
    yt = layout.physical(y, m)
    s = y[layout.n_y_terms(m) + 1] if grp.time_weighted else 1.0

    def scaled(outs):
        # (g, c[, r]): the cost times s, its residuals (c = r^T r) times sqrt(s)
        return [outs[0], outs[1] * s] + ([outs[2] * ca.sqrt(s)] if len(outs) > 2 else [])

    wrapped = ca.Function(f"{fun.name()}_warped", [y, p], scaled(fun(yt, p)))
    split = {}
    if grp.outer is not None:
        z = ca.SX.sym("z", grp.outer.size1_in(1))
        split["outer"] = ca.Function(f"{grp.outer.name()}_warped", [y, z, p], scaled(grp.outer(yt, z, p)))
        split["inner_map"] = ca.Function(f"physical_{m}", [y], [yt])
    return dataclasses.replace(grp, function=wrapped, time_weighted=False, outer=split.get("outer"),
                               inner=grp.inner if split else None, inner_jac=grp.inner_jac if split else None,
                               inner_map=split.get("inner_map"))


def _to_dm(a):
    a = sp.csc_matrix(a)
    a.sort_indices()
    spars = ca.Sparsity(a.shape[0], a.shape[1], a.indptr.tolist(), a.indices.tolist())
    return ca.DM(spars, a.data.tolist())


def _blockdiag(mat, n_cols, n):
    return ca.diagcat(*ca.horzsplit(mat, n_cols)) if n > 1 else mat


class NativeFunctions:
    """Node groups' gradient, Jacobian and Hessian functions as compiled code: tcc compiles
    a whole-body node's Hessian (600k instructions; 1.6 s of code generation before) in
    0.3-0.5 s into code that evaluates it 2.2x faster than CasADi's virtual machine
    (measured, lifting path node: 2.7 vs 5.9 ms; gcc -O0 took 51 s for 2.3 ms). It
    performs the same operations in the same order (tests/test_assembled.py).
    compiler: "auto" (tcc if on PATH, else the virtual machine), "tcc", or "none".

    Libraries go to the persistent node-function cache (predyn.predict.node_cache: keyed by
    the group's own function, so a hit skips deriving the function as well as compiling
    it), or, with that cache off (PREDYN_CACHE_DIR=off), to a temporary directory.

    compiler "gcc": the inverse dynamics' Jacobian and Hessian (the functions every dynamics
    node of a body shares: `derived(..., shared=True)`) with gcc -O1 -fno-math-errno into
    the persistent cache, the other large functions as "auto". gcc's optimised code
    evaluates the walking body's inverse-dynamics Hessian 15x faster than the virtual
    machine (0.085 against 1.26 ms per node; tcc: 0.39 ms) with the same numbers, for
    about 30 s of compiling once per body (-O2: 554 s, and no faster); a group's own
    Jacobian (64k instructions) compiles in 0.3 s with tcc (3.2x faster than the virtual
    machine) and 7.8 s with gcc (12x). Without gcc on PATH, or with the persistent cache
    off, the shared functions stay in the virtual machine."""

    # compiling costs about 3 us per instruction (code generation, mostly) and saves about
    # 5 ns per instruction and evaluation: worth it for large functions of groups with
    # several nodes (a one-node Hessian: 2 s to compile, 1 s saved over 300 iterations).
    # With the persistent cache the compile is paid once: every large function is compiled
    MIN_INSTRUCTIONS = 20000
    MIN_NODES = 4
    # -O1: -O2 took 554 s for the walking body's Hessian and ran no faster; without
    # -fno-math-errno every sqrt is a library call (0.140 against 0.085 ms per node).
    # Neither flag reorders arithmetic (x86-64 has no FMA by default): the same numbers
    GCC_FLAGS = ("-O1", "-fno-math-errno")
    # gcc -O1's time grows faster than the function: 28 s for walking's 192k-instruction
    # Hessian, 575 s for the 53-DOF lift's 684k (with its 281k Jacobian); larger shared
    # functions go to tcc
    GCC_MAX_INSTRUCTIONS = 250000

    def __init__(self, compiler="none"):
        import shutil

        if compiler not in ("auto", "tcc", "gcc", "none", None):
            raise ValueError(f"compiler must be 'auto', 'tcc', 'gcc' or 'none', got {compiler!r}")
        found = shutil.which("tcc")
        if compiler == "tcc" and not found:
            raise RuntimeError("compiler 'tcc' requested but not on PATH (Debian package tcc)")
        # (compiler, flags) of the shared inverse-dynamics functions and of the others
        tcc = ("tcc", ()) if compiler in ("auto", "tcc", "gcc") and found else None
        self.toolchains = {True: ("gcc", self.GCC_FLAGS) if compiler == "gcc" and shutil.which("gcc") else tcc, False: tcc}
        self.compiler = "+".join(dict.fromkeys(t[0] for t in self.toolchains.values() if t)) or None
        self._dir = None
        self._persistent = None
        self.compiled, self.compile_s, self.cache_hits, self.derive_s = 0, 0.0, 0, 0.0
        self._memo = {}
        self.progress = lambda msg: None

    def directory(self):
        if self._dir is None:
            import tempfile

            from predyn.predict.node_cache import cache_root

            root = cache_root()
            self._persistent = root is not None
            if root is not None:
                self._dir = root
            else:
                self._tmp = tempfile.TemporaryDirectory(prefix="predyn_nodes_")
                self._dir = Path(self._tmp.name)
        return self._dir

    def derived(self, name, source, build, n_nodes, recipe="", shared=False):
        """The function `build()` derives from the group function `source` (named `name`,
        evaluated at `n_nodes` nodes per call): compiled when it is large (loaded from the
        persistent cache without calling `build` when an entry exists), else as built.
        shared: a derivative of the inverse dynamics, which every dynamics group uses
        (what compiler "gcc" compiles with gcc)."""
        import hashlib

        memo = (name, recipe, hashlib.sha256(source.serialize().encode()).hexdigest())
        if memo not in self._memo:  # a function shared by groups (the inverse dynamics) once
            self._memo[memo] = self._derived(name, source, build, n_nodes, recipe, bool(shared))
        return self._memo[memo]

    def _derived(self, name, source, build, n_nodes, recipe, shared=False):
        toolchain = self.toolchains[shared]
        if toolchain is None:
            return self._build(build)
        compiler, flags = toolchain
        from predyn.dynamics.compiled import compile_function

        d = self.directory()
        if not self._persistent:  # private directory: compile only what pays back in one run
            fun = self._build(build)
            if compiler != "tcc" or n_nodes < self.MIN_NODES or fun.n_instructions() < self.MIN_INSTRUCTIONS:
                return fun  # gcc's half minute pays back over several runs only
            t0 = time.perf_counter()
            out = compile_function(fun, d, compiler=compiler, flags=flags, key=str(self.compiled))
            self.compiled += 1
            self.compile_s += time.perf_counter() - t0
            return out
        lib, key = self._entry(d, name, source, recipe, toolchain)
        if compiler == "tcc":
            return self._load_or_compile(name, lib, key, build, compiler, flags, source, recipe)
        fallback = self.toolchains[False]
        if fallback is not None:  # a shared function too large for gcc, compiled by tcc before
            lib_t, key_t = self._entry(d, name, source, recipe, fallback)
            if lib_t.is_file():
                return self._load_or_compile(name, lib_t, key_t, build, *fallback, source, recipe)
        # gcc's half minute: a second process (snakemake -j2) waits for the first's library
        # instead of compiling its own
        import fcntl

        try:
            d.mkdir(parents=True, exist_ok=True)
            lock = open(d / f"{name}_{key}.lock", "w")
        except OSError:
            return self._load_or_compile(name, lib, key, build, compiler, flags, source, recipe)
        with lock:
            try:
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                self.progress(f"waiting for another process compiling {name} into {d}")
                fcntl.flock(lock, fcntl.LOCK_EX)
            return self._load_or_compile(name, lib, key, build, compiler, flags, source, recipe)

    @staticmethod
    def _entry(d, name, source, recipe, toolchain):
        """(library path, key) of the persistent cache entry of `name` derived from `source`
        with `recipe` and built by toolchain (compiler, flags)."""
        from predyn.predict.node_cache import derived_key

        key = derived_key(source, name, recipe, *toolchain, deriver=__file__)
        return d / f"{name}_{key}.so", key

    def _load_or_compile(self, name, lib, key, build, compiler, flags, source=None, recipe=""):
        from predyn.dynamics.compiled import compile_function
        from predyn.predict.node_cache import prune, touch

        d = lib.parent
        if lib.is_file():
            try:
                out = ca.external(name, str(lib))
                self.compiled += 1
                self.cache_hits += 1
                touch(lib)
                return out
            except Exception:  # damaged entry (a truncated file): rebuilt below
                lib.unlink(missing_ok=True)
        fun = self._build(build)
        if fun.n_instructions() < self.MIN_INSTRUCTIONS:
            return fun
        if compiler != "tcc" and fun.n_instructions() > self.GCC_MAX_INSTRUCTIONS:
            if self.toolchains[False] is None:
                return fun
            compiler, flags = self.toolchains[False]
            lib, key = self._entry(d, name, source, recipe, (compiler, flags))
        t0 = time.perf_counter()
        if compiler != "tcc":
            self.progress(f"compiling {name} ({fun.n_instructions()} instructions) with {compiler} {' '.join(flags)}:"
                          f" about 30 s, once (kept in {d})")
        try:
            out = compile_function(fun, d, compiler=compiler, flags=flags, key=key)
        except (OSError, RuntimeError):  # an unwritable cache: the virtual machine, same numbers
            return fun
        finally:
            self.compile_s += time.perf_counter() - t0
        self.compiled += 1
        prune(d)
        return out

    def _build(self, build):
        t0 = time.perf_counter()
        fun = build()
        self.derive_s += time.perf_counter() - t0
        return fun


_IPOPT_TIMERS = {  # IPOPT's timing statistics (CPU s) kept by solve_timing
    "LinearSystemSymbolicFactorization": "linsys_symbolic_s",
    "LinearSystemFactorization": "linsys_factor_s",
    "LinearSystemBackSolve": "linsys_backsolve_s",
    "PDSystemSolverTotal": "pd_system_s",
    "OverallAlgorithm": "ipopt_total_s",
}


def solve_timing(stats, timing_file=None):
    """Where a solve's time went: CasADi's per-function CPU times and call counts (f, g,
    grad_f, jac_g, hess_l) and, from IPOPT's timing statistics in `timing_file` (written
    with print_timing_statistics), its linear-solver times (CPU s)."""
    out = {}
    for k in ("nlp_f", "nlp_g", "nlp_grad_f", "nlp_jac_g", "nlp_hess_l"):
        short = k[4:]
        out[f"t_{short}_s"] = float(stats.get(f"t_proc_{k}", 0.0))
        out[f"n_{short}"] = int(stats.get(f"n_call_{k}", 0))
    out["t_functions_s"] = sum(out[f"t_{k[4:]}_s"] for k in ("nlp_f", "nlp_g", "nlp_grad_f", "nlp_jac_g", "nlp_hess_l"))
    if timing_file and Path(timing_file).is_file():
        import re

        text = Path(timing_file).read_text()
        for label, name in _IPOPT_TIMERS.items():
            m = re.search(rf"^\s*{label}\.*:\s*([0-9.eE+-]+)", text, re.M)
            if m:
                out[name] = float(m.group(1))
        m = re.search(r"Total seconds in IPOPT \(w/o function evaluations\)\s*=\s*([0-9.eE+-]+)", text)
        if m:
            out["ipopt_wo_functions_s"] = float(m.group(1))
        out["linsys_s"] = sum(out.get(v, 0.0) for v in ("linsys_symbolic_s", "linsys_factor_s", "linsys_backsolve_s"))
    return out


def _closed_form_recipe():
    import hashlib

    import predyn.dynamics.spatial as spatial
    import predyn.predict.dynamics_split as split

    h = hashlib.sha256()
    for mod in (spatial, split):
        h.update(Path(mod.__file__).read_bytes())
    return "closed_form:" + h.hexdigest()[:16]


class AssembledNLP:
    """The NLP of node groups over a Layout, with parameters p (n_p,) and variable
    bounds lbx, ubx (n_x,). build_s is the wall time of building; `timing` its parts (s):
    nodes_s (values, gradients, Jacobians), hessian_s (the assembled Hessian, with its
    per-node functions), nlpsol_s, derive_s (AD of the node functions: within nodes_s and
    hessian_s), compile_s (compiling, within them too), cache_hits (compiled node
    functions loaded from the persistent cache). Set `ipopt_timing` for IPOPT's timing
    statistics in each solve's `timing`."""

    ipopt_timing = False

    def __init__(self, layout, groups, n_p, lbx, ubx, options=None, progress=None, cost_hessian="exact", compiler="none", hessian="split", id_jacobian="ad"):
        t0 = time.perf_counter()
        self.timing, self._timing_dir, self._timing_files = {}, None, {}
        if cost_hessian not in ("exact", "gauss_newton"):
            raise ValueError(f"cost_hessian must be 'exact' or 'gauss_newton', got {cost_hessian!r}")
        if hessian not in ("split", "ad"):
            raise ValueError(f"hessian must be 'split' or 'ad', got {hessian!r}")
        self.hessian_mode = hessian
        if id_jacobian not in ("closed_form", "ad"):
            raise ValueError(f"id_jacobian must be 'closed_form' or 'ad', got {id_jacobian!r}")
        self.id_jacobian = id_jacobian
        self.cost_hessian = cost_hessian
        self._native = NativeFunctions(compiler)
        # the groups as evaluated: time-weighted costs times T, free T an input (time_inputs)
        self.layout, self.groups, self.n_p = layout, [time_inputs(layout, g) for g in groups], int(n_p)
        self.lbx, self.ubx = np.asarray(lbx, float), np.asarray(ubx, float)
        self.progress = progress or (lambda msg: None)
        self._native.progress = self.progress
        nx = layout.n_x
        x = ca.MX.sym("x", nx)
        p = ca.MX.sym("p", self.n_p)
        self._x, self._p = x, p
        f = ca.MX(0)
        grad = ca.MX.zeros(nx, 1)
        gs, jacs = [], []
        self.A, self._blocks = [], []
        for grp in self.groups:
            N, fun = grp.n, grp.function
            n_y = fun.size1_in(0)
            A = layout.node_matrices(grp.times)
            self.A.append(A)
            Adm = _to_dm(A)
            Y = ca.reshape(ca.mtimes(Adm, x), n_y, N)
            P = ca.repmat(p, 1, N)
            y1, p1 = ca.SX.sym("y", n_y), ca.SX.sym("p", self.n_p)
            outs = fun(y1, p1)
            g1, c1 = outs[0], outs[1]
            r1 = outs[2] if len(outs) > 2 else None
            # values, the cost gradient and the constraint Jacobian as separate calls: f
            # and g alone (the line search) skip the derivatives, and grad_f does not
            # evaluate the Jacobian (a whole-body node's is 7x its gradient: measured).
            # Values stay in the virtual machine: nlpsol differentiates f and g (compiled
            # code has no derivatives), and they are cheap
            fv = ca.Function(f"{grp.name}_val", [y1, p1], [g1, c1])
            G, C = fv.map(N)(Y, P)
            w = ca.DM(np.asarray(grp.weights, float)).T
            f = f + ca.dot(C, w)
            if not c1.is_zero():  # a group with a cost term
                fc = self._native.derived(f"{grp.name}_grad", fun, lambda: ca.Function(f"{grp.name}_grad", [y1, p1], [ca.gradient(c1, y1)]), N)
                grad = grad + ca.mtimes(Adm.T, ca.vec(fc.map(N)(Y, P) * ca.repmat(w, n_y, 1)))
            if grp.n_g:
                gs.append(ca.vec(G))
                if self._closed_form(grp):  # dg/dy + dg/dz dz/dy, dz/dy in closed form
                    jacs.append(ca.mtimes(self._split_jacobian(grp, Y, P), Adm))
                else:
                    fj = self._native.derived(f"{grp.name}_jac", fun, lambda: ca.Function(f"{grp.name}_jac", [y1, p1], [ca.jacobian(g1, y1)]), N)
                    jacs.append(ca.mtimes(_blockdiag(fj.map(N)(Y, P), n_y, N), Adm))
            self._blocks.append((grp, Adm, Y, P, w, y1, p1, g1, c1, r1))
        self.timing["nodes_s"] = time.perf_counter() - t0
        g = ca.vertcat(*gs) if gs else ca.MX(0, 1)
        J = ca.vertcat(*jacs) if jacs else ca.MX(0, nx)
        self._f, self._g = f, g
        self.lbg = np.concatenate([np.tile(grp.lb, grp.n) for grp in self.groups if grp.n_g]) if gs else np.zeros(0)
        self.ubg = np.concatenate([np.tile(grp.ub, grp.n) for grp in self.groups if grp.n_g]) if gs else np.zeros(0)
        self.gscale = np.concatenate([np.tile(grp.scale, grp.n) for grp in self.groups if grp.n_g]) if gs else np.zeros(0)
        self.glabels = [lab for grp in self.groups if grp.n_g for _ in range(grp.n) for lab in grp.labels]
        self.n_variables, self.n_constraints = nx, int(g.numel())
        self.progress(f"building NLP: {nx} variables, {self.n_constraints} constraints in {len(self.groups)} node groups")
        self.options = dict(IPOPT_OPTIONS)
        self.options.update(options or {})
        self.derivatives = {
            "grad_f": ca.Function("nlp_grad_f", [x, p], [f, grad], ["x", "p"], ["f", "grad_f_x"]),
            "jac_g": ca.Function("nlp_jac_g", [x, p], [g, J], ["x", "p"], ["g", "jac_g_x"]),
        }
        self.fg = ca.Function("fg", [x, p], [f, g], ["x", "p"], ["f", "g"])
        self._solvers = {}
        if self.options.get("ipopt.hessian_approximation", "exact") == "exact":
            self.solver_for(self.options)
        self.build_s = time.perf_counter() - t0
        nat = self._native
        self.timing.update({"derive_s": nat.derive_s, "compile_s": nat.compile_s, "compiled": nat.compiled, "cache_hits": nat.cache_hits})
        self.progress(f"built in {self.build_s:.2f} s" + (f" ({nat.compiled} node functions compiled with {nat.compiler}, {nat.cache_hits} of them"
                                                          f" from the cache, {nat.compile_s:.1f} s compiling)" if nat.compiled else ""))

    def _hessian(self):
        """The Lagrangian Hessian Function, assembled from per-node Hessians (built once)."""
        if "hess_lag" in self.derivatives:
            return self.derivatives["hess_lag"]
        t0 = time.perf_counter()
        nx = self.layout.n_x
        lam_f = ca.MX.sym("lam_f")
        lam_g = ca.MX.sym("lam_g", self.n_constraints)
        hess = ca.MX(nx, nx)
        k_g = 0
        for grp, Adm, Y, P, w, y1, p1, g1, c1, r1 in self._blocks:
            N, n_y = grp.n, y1.numel()
            gauss_newton = self.cost_hessian == "gauss_newton" and r1 is not None and r1.numel()
            lam_k = ca.reshape(lam_g[k_g : k_g + N * grp.n_g], grp.n_g, N) if grp.n_g else ca.MX(0, N)
            k_g += N * grp.n_g
            if self.hessian_mode == "split" and grp.outer is not None and not gauss_newton:
                hess = hess + ca.mtimes(Adm.T, ca.mtimes(self._split_hessian(grp, Y, P, lam_f * w, lam_k), Adm))
                continue

            def build(grp=grp, y1=y1, p1=p1, g1=g1, c1=c1, r1=r1, n_y=n_y, gauss_newton=gauss_newton):
                sig, lam = ca.SX.sym("sigma"), ca.SX.sym("lam", grp.n_g)
                if gauss_newton:
                    # c = r^T r: 2 J_r^T J_r, positive semi-definite (the residuals' own
                    # curvature dropped), plus the constraints' exact curvature
                    jr = ca.jacobian(r1, y1)
                    hc = 2.0 * sig * ca.mtimes(jr.T, jr)
                    hg = ca.hessian(ca.dot(lam, g1), y1)[0] if grp.n_g else ca.SX(n_y, n_y)
                    hl = hc + hg
                else:
                    lag = sig * c1 + (ca.dot(lam, g1) if grp.n_g else 0)
                    hl = ca.hessian(lag, y1)[0]
                return ca.Function(f"{grp.name}_hess", [y1, p1, sig, lam], [hl])

            fh = self._native.derived(f"{grp.name}_hess", grp.function, build, N, recipe="gauss_newton" if gauss_newton else "exact")
            Hm = fh.map(N)(Y, P, lam_f * w, lam_k)
            hess = hess + ca.mtimes(Adm.T, ca.mtimes(_blockdiag(Hm, n_y, N), Adm))
        self.derivatives["hess_lag"] = ca.Function("nlp_hess_l", [self._x, self._p, lam_f, lam_g], [ca.triu(hess)],
                                                   ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])
        self.timing["hessian_s"] = time.perf_counter() - t0
        return self.derivatives["hess_lag"]

    def _closed_form(self, grp):
        return self.id_jacobian == "closed_form" and grp.outer is not None and grp.inner_jac is not None

    @staticmethod
    def _phi(grp):
        """(phi, dphi/dy, d2(w^T phi)/dy2) of a group whose inner reads phi(y) (SX)."""
        phi = grp.inner_map
        ys, w = ca.SX.sym("y", phi.size1_in(0)), ca.SX.sym("w", phi.size1_out(0))
        v = phi(ys)
        return phi, ca.Function("dphi", [ys], [ca.jacobian(v, ys)]), ca.Function("d2phi", [ys, w], [ca.hessian(ca.dot(w, v), ys)[0]])

    def _inner_jacobian(self, grp):
        """(y, p) -> (z, dz/dy) of a split group's inverse dynamics (through inner_map
        where the group has one)."""
        fj = self._inner_jacobian_terms(grp)
        if grp.inner_map is None:
            return fj
        phi, dphi, _ = self._phi(grp)
        yv, pv = ca.MX.sym("y", phi.size1_in(0)), ca.MX.sym("p", grp.inner.size1_in(1))
        z, J = fj(phi(yv), pv)
        return ca.Function("tau_raw_jac_mapped", [yv, pv], [z, ca.mtimes(J, dphi(yv))])

    def _inner_jacobian_terms(self, grp):
        """(y, p) -> (z, dz/dy) of a split group's inverse dynamics on the terms' y: the
        closed form where the group has it and id_jacobian is closed_form, else AD
        (derived once per body)."""
        inner = grp.inner
        if self._closed_form(grp):
            # built once per inverse dynamics (memo by inner); the recipe names the code of
            # the closed form, so that a change of it is a new cache entry
            return self._native.derived("tau_raw_jac_cf", inner, grp.inner_jac, grp.n, recipe=_closed_form_recipe(), shared=True)
        n_y, n_p = inner.size1_in(0), inner.size1_in(1)
        y, p = ca.SX.sym("y", n_y), ca.SX.sym("p", n_p)

        def build():
            zv = inner(y, p)
            return ca.Function("tau_raw_jac", [y, p], [zv, ca.jacobian(zv, y)])

        return self._native.derived("tau_raw_jac", inner, build, grp.n, shared=True)

    def _split_jacobian(self, grp, Y, P):
        """Block-diagonal constraint Jacobian dg/dy + dg/dz dz/dy of a split group."""
        outer, N = grp.outer, grp.n
        n_y, n_z, n_p = outer.size1_in(0), outer.size1_in(1), outer.size1_in(2)
        y, z, p = ca.SX.sym("y", n_y), ca.SX.sym("z", n_z), ca.SX.sym("p", n_p)

        def build():
            g = outer(y, z, p)[0]
            return ca.Function(f"{grp.name}_outer_jac", [y, z, p], [ca.jacobian(g, y), ca.jacobian(g, z)])

        fo = self._native.derived(f"{grp.name}_outer_jac", outer, build, N)
        Z, JZ = self._inner_jacobian(grp).map(N)(Y, P)
        Gy, Gz = fo.map(N)(Y, Z, P)
        return _blockdiag(Gy, n_y, N) + ca.mtimes(_blockdiag(Gz, n_z, N), _blockdiag(JZ, n_y, N))

    def _split_hessian(self, grp, Y, P, sig, lam):
        """Block-diagonal (N n_y, N n_y) Lagrangian Hessian of a group split through its
        inverse dynamics z = inner(y, p) (L = sig c + lam^T g of outer(y, z, p)):

            H = L_yy + L_yz J + J^T L_zy + J^T L_zz J + d2(mu^T z)/dy2,  J = dz/dy, mu = L_z.

        Per node: the outer function's Hessian over (y, z) (small: the dynamics are not in
        it), the inner Jacobian and the Hessian of mu^T z (the same functions for every
        group of a body: derived once); the products in sparse MX. Equal to the Hessian of
        the composed function up to round-off (tests/test_assembled.py)."""
        inner, outer, N = grp.inner, grp.outer, grp.n
        n_y, n_z, n_p = outer.size1_in(0), outer.size1_in(1), outer.size1_in(2)
        y, z, p = ca.SX.sym("y", n_y), ca.SX.sym("z", n_z), ca.SX.sym("p", n_p)
        n_yi = inner.size1_in(0)  # = n_y unless inner reads inner_map(y)
        yi = ca.SX.sym("y", n_yi)

        def build_inner_hess():
            mu = ca.SX.sym("mu", n_z)
            return ca.Function("tau_raw_hess", [yi, p, mu], [ca.hessian(ca.dot(mu, inner(yi, p)), yi)[0]])

        def build_outer_hess():
            s, lm = ca.SX.sym("sigma"), ca.SX.sym("lam", grp.n_g)
            outs = outer(y, z, p)
            lag = s * outs[1] + (ca.dot(lm, outs[0]) if grp.n_g else 0)
            hw = ca.hessian(lag, ca.vertcat(y, z))[0]
            return ca.Function(f"{grp.name}_outer_hess", [y, z, p, s, lm],
                               [hw[:n_y, :n_y], hw[:n_y, n_y:], hw[n_y:, n_y:], ca.gradient(lag, z)])

        fi = self._native.derived("tau_raw_hess", inner, build_inner_hess, N, shared=True)
        fo = self._native.derived(f"{grp.name}_outer_hess", outer, build_outer_hess, N)
        if grp.inner_map is None:
            Z, JZ = self._inner_jacobian(grp).map(N)(Y, P)
            Hyy, Hyz, Hzz, Gz = fo.map(N)(Y, Z, P, sig, lam)
            H = _blockdiag(Hyy + fi.map(N)(Y, P, Gz), n_y, N)
            Jb = _blockdiag(JZ, n_y, N)
        else:
            # z = inner(phi(y)): dz/dy = J_i D, d2(mu^T z)/dy2 = D^T H_i D + d2(w^T phi)/dy2
            # with w = J_i^T mu (D = dphi/dy; J_i, H_i the unwarped node's, shared)
            phi, dphi, d2phi = self._phi(grp)
            Yi = phi.map(N)(Y)
            Z, JZi = self._inner_jacobian_terms(grp).map(N)(Yi, P)
            D = _blockdiag(dphi.map(N)(Y), n_y, N)
            Jb = ca.mtimes(_blockdiag(JZi, n_yi, N), D)
            Hyy, Hyz, Hzz, Gz = fo.map(N)(Y, Z, P, sig, lam)
            jm, gm = ca.SX.sym("j", n_z, n_yi), ca.SX.sym("g", n_z)
            W = ca.Function("jtg", [jm, gm], [ca.mtimes(jm.T, gm)]).map(N)(JZi, Gz)
            H = (_blockdiag(Hyy + d2phi.map(N)(Y, W), n_y, N)
                 + ca.mtimes(D.T, ca.mtimes(_blockdiag(fi.map(N)(Yi, P, Gz), n_yi, N), D)))
        K = ca.mtimes(_blockdiag(Hyz, n_z, N), Jb)
        return H + K + K.T + ca.mtimes(Jb.T, ca.mtimes(_blockdiag(Hzz, n_z, N), Jb))

    def _scaled_functions(self, exact):
        """The NLP in scaled variables z (x = d * z, d a solver parameter after p):
        IPOPT regularises the Hessian with a multiple of the identity, which is not
        invariant to variable scaling; with per-variable d the curvature of the pelvis
        translations (1e4) and of the toes (1e-6) meet in the middle."""
        key = ("hess" if exact else "nohess")
        if key in getattr(self, "_zfun", {}):
            return self._zfun[key]
        nx = self.layout.n_x
        z, pp = ca.MX.sym("z", nx), ca.MX.sym("pz", self.n_p + nx)
        p, d = pp[: self.n_p], pp[self.n_p :]
        x = d * z
        f, g = self.fg(x, p)
        _, gf = self.derivatives["grad_f"](x, p)
        _, J = self.derivatives["jac_g"](x, p)
        D = ca.diag(d)
        out = {"f": f, "g": g, "x": z, "p": pp,
               "grad_f": ca.Function("nlp_grad_f", [z, pp], [f, d * gf], ["x", "p"], ["f", "grad_f_x"]),
               "jac_g": ca.Function("nlp_jac_g", [z, pp], [g, ca.mtimes(J, D)], ["x", "p"], ["g", "jac_g_x"])}
        if exact:
            lf, lg = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", self.n_constraints)
            H = self._hessian()(x, p, lf, lg)
            out["hess_lag"] = ca.Function("nlp_hess_l", [z, pp, lf, lg], [ca.mtimes(D, ca.mtimes(H, D))],
                                          ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])
        self._zfun = getattr(self, "_zfun", {})
        self._zfun[key] = out
        return out

    def solver_for(self, options):
        """An IPOPT solver over the same functions with these options (cached by them);
        its variables are z = x / d and its parameters (p, d). With `ipopt_timing` set,
        IPOPT's timing statistics go to a file (read by solve into its `timing`)."""
        opts = dict(self.options)
        opts.update(options or {})
        if self.ipopt_timing:
            import tempfile

            if self._timing_dir is None:
                self._timing_dir = tempfile.TemporaryDirectory(prefix="predyn_ipopt_")
            opts.update({"ipopt.print_timing_statistics": "yes", "ipopt.file_print_level": 3,
                         "ipopt.output_file": str(Path(self._timing_dir.name) / f"ipopt_{len(self._solvers)}.txt")})
            key = repr(sorted((k, v) for k, v in opts.items() if k != "ipopt.output_file"))
            if key in self._solvers:
                return self._solvers[key]
        else:
            key = repr(sorted(opts.items()))
        if key not in self._solvers:
            exact = opts.get("ipopt.hessian_approximation", "exact") == "exact"
            fz = self._scaled_functions(exact)
            full = dict(opts)
            full["grad_f"], full["jac_g"] = fz["grad_f"], fz["jac_g"]
            if exact:
                full["hess_lag"] = fz["hess_lag"]
            t0 = time.perf_counter()
            self._solvers[key] = nlp_solver("predyn_wholebody", {"x": fz["x"], "p": fz["p"], "f": fz["f"], "g": fz["g"]}, full)
            self.timing["nlpsol_s"] = self.timing.get("nlpsol_s", 0.0) + time.perf_counter() - t0
            self._timing_files[id(self._solvers[key])] = opts.get("ipopt.output_file")
        return self._solvers[key]

    def jacobi_scale(self, x, p, lo=0.1, hi=10.0):
        """Per-variable scale d (n_x,) from the objective Hessian's diagonal at x:
        d_i = sqrt(median |H_ii| / |H_ii|), clipped to [lo, hi] (1 where H_ii = 0)."""
        H = self._hessian()(x, p, 1.0, np.zeros(self.n_constraints))
        h = np.abs(np.asarray(ca.diag(H)).ravel())
        med = np.median(h[h > 0]) if np.any(h > 0) else 1.0
        d = np.where(h > 0, np.sqrt(med / np.where(h > 0, h, 1.0)), 1.0)
        return np.clip(d, lo, hi)

    def violation(self, x, p):
        """Largest constraint violation in the constraints' own units, and its row label."""
        g = np.asarray(self.fg(x, p)[1]).ravel()
        if not g.size:
            return 0.0, ""
        v = np.maximum(np.maximum(self.lbg - g, g - self.ubg), 0.0) * np.abs(self.gscale)
        k = int(np.argmax(v))
        vx = np.maximum(np.maximum(self.lbx - x, x - self.ubx), 0.0)
        return float(max(v[k], vx.max(initial=0.0))), self.glabels[k] if v[k] >= vx.max(initial=0.0) else "variable bounds"

    def solve(self, x0, p, stage, options=None, scale=None, lam=None):
        """Solve from flat x0 with parameters p (IPOPT options over the build's; scale:
        per-variable d, x = d z, default 1; lam: (lam_g (n_g,), lam_x (n_x,)) initial
        multipliers of the objective f as p gives it, lam_x per unit of x, for IPOPT's
        warm_start_init_point); returns a dict with the solver's outcome (x unscaled, and
        the multipliers `lam_g`, `lam_x` in the same convention)."""
        solver = self.solver_for(options)
        d = np.ones(self.layout.n_x) if scale is None else np.asarray(scale, float)
        x0 = np.clip(np.asarray(x0, float), self.lbx, self.ubx)
        self.progress(f"[{stage}] solving with IPOPT ({self.n_variables} variables, {self.n_constraints} constraints)")
        kw = {} if lam is None else {"lam_g0": np.asarray(lam[0], float), "lam_x0": d * np.asarray(lam[1], float)}
        t0, c0 = time.perf_counter(), time.process_time()
        res = solver(x0=x0 / d, p=np.concatenate([p, d]), lbx=self.lbx / d, ubx=self.ubx / d, lbg=self.lbg, ubg=self.ubg, **kw)
        solve_s, solve_cpu_s = time.perf_counter() - t0, time.process_time() - c0
        st = solver.stats()
        xf = np.clip(d * np.asarray(res["x"]).ravel(), self.lbx, self.ubx)
        viol, where = self.violation(xf, p)
        out = {"status": st["return_status"], "success": bool(st["success"]), "iterations": int(st["iter_count"]),
               "solve_s": solve_s, "x": xf, "f": float(res["f"]), "max_violation": viol, "worst_constraint": where,
               "lam_g": np.asarray(res["lam_g"], float).ravel(), "lam_x": np.asarray(res["lam_x"], float).ravel() / d,
               "timing": {"solve_cpu_s": solve_cpu_s, **solve_timing(st, self._timing_files.get(id(solver)))}}
        self.progress(f"[{stage}] {out['status']} after {out['iterations']} iterations, {solve_s:.2f} s (max violation {viol:.2e} at {where})")
        return out
