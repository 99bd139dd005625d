"""Compiled-NLP cache: build an IPOPT solver once per problem shape, reuse it in other
processes (each Snakemake job of a study is its own process).

Why compiled code and not `Function.save`: the expanded (SX) solver of the two-link lift
serialises to 121 MB and takes longer to load (about 1.9 s) than to build (about 1.3 s);
the same functions generated as C (`generate_dependencies`) and compiled with a fast
compiler (tcc, about 1.5 s once) load with `dlopen` in about 1 ms. Solutions are
bit-identical to the in-memory solver (the generated code performs the SX algorithm's
operations in the same order; no optimisation, no FMA contraction).

Key: sha256 of the NLP itself (the MX graph of (x, p) -> (f, g), serialised: model
constants, transcription shape, objective and constraint structure), the solver plugin and
options, the casadi and predyn versions, the machine and the compiler. NLP parameters
(loads, torque limits, objective weight) are symbols in that graph, so cases that differ
only by them share one entry; a structural change (control points, another model file)
changes the graph and gets its own entry.

Layout: `<cache_dir>/<key>/nlp.so` + `meta.json`. An entry is built in a temporary
directory beside it and renamed into place (atomic), under a non-blocking `flock` on
`<cache_dir>/<key>.lock`: a second process that finds the lock taken builds its solver in
memory and does not wait. A damaged entry is rebuilt; any cache failure falls back to the
in-memory build, never to a different answer.

Use: `Problem(..., cache_dir=...)`, or `with nlp_cache(dir): build_case(...)` for code
that builds its Problem itself.
"""

from __future__ import annotations

import contextlib
import contextvars
import fcntl
import hashlib
import json
import os
import platform
import shlex
import shutil
import subprocess
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

__all__ = ["CacheConfig", "active_cache", "cached_build", "find_compiler", "nlp_cache", "nlp_key"]

FORMAT = 1  # bump when the entry layout changes
# compilers tried by compiler="auto": only fast ones (gcc -O0 needs about 80 s for the
# 36 MB of C of the two-link lift; more than the build it saves for any small study)
AUTO_COMPILERS = ("tcc",)
FLAGS = {"tcc": ["-shared", "-fPIC"], "gcc": ["-shared", "-fPIC", "-O0"], "cc": ["-shared", "-fPIC", "-O0"], "clang": ["-shared", "-fPIC", "-O0"]}


@dataclass(frozen=True)
class CacheConfig:
    dir: Path
    compiler: str = "auto"


_ACTIVE: contextvars.ContextVar = contextvars.ContextVar("predyn_nlp_cache", default=None)


@contextlib.contextmanager
def nlp_cache(cache_dir, compiler="auto"):
    """Within the block, every Problem built without an explicit cache_dir uses this cache.
    cache_dir None or "" disables caching inside the block."""
    token = _ACTIVE.set(CacheConfig(Path(cache_dir), compiler) if cache_dir else None)
    try:
        yield
    finally:
        _ACTIVE.reset(token)


def active_cache():
    """The CacheConfig set by an enclosing nlp_cache block, or None."""
    return _ACTIVE.get()


def find_compiler(spec="auto"):
    """Compiler command (list) for `spec`: "auto" (tcc if on PATH, else None = no
    compiled cache), a name or path (tcc, gcc, cc, clang, /usr/bin/tcc) with default
    flags, or a full command line ("gcc -O1 -shared -fPIC"). None if not found."""
    if not spec:
        return None
    if spec == "auto":
        for name in AUTO_COMPILERS:
            path = shutil.which(name)
            if path:
                return [path, *FLAGS[name]]
        return None
    parts = shlex.split(spec)
    path = shutil.which(parts[0])
    if not path:
        return None
    if len(parts) == 1:
        return [path, *FLAGS.get(Path(path).name, ["-shared", "-fPIC"])]
    return [path, *parts[1:]]


_COMPILER_IDS: dict = {}
_CWD_LOCK = threading.Lock()  # generate_dependencies writes into the working directory


def _compiler_id(cmd):
    """A string identifying the compiler binary (path, version text, size, mtime)."""
    exe = cmd[0]
    if exe not in _COMPILER_IDS:
        try:
            out = subprocess.run([exe, "-v"], capture_output=True, text=True, timeout=10)
            version = (out.stdout + out.stderr).strip().splitlines()[:1]
        except (OSError, subprocess.SubprocessError):
            version = []
        st = os.stat(exe)
        _COMPILER_IDS[exe] = f"{exe}|{version[0] if version else '?'}|{st.st_size}|{int(st.st_mtime)}"
    return _COMPILER_IDS[exe] + "|" + " ".join(cmd[1:])


def _jsonable_options(opts):
    return json.dumps(opts, sort_keys=True, default=str, separators=(",", ":"))


def nlp_key(nlp, plugin, opts, compiler_cmd):
    """sha256 hex key of an NLP dict (x, p, f, g as MX) + solver settings + toolchain."""
    import predyn

    graph = ca.Function("nlp", [nlp["x"], nlp["p"]], [nlp["f"], nlp["g"]], ["x", "p"], ["f", "g"]).serialize()
    h = hashlib.sha256()
    for part in (
        f"predyn-nlp-cache/{FORMAT}",
        graph,
        plugin,
        _jsonable_options(opts),
        ca.__version__,
        predyn.__version__,
        platform.machine(),
        platform.system(),
        _compiler_id(compiler_cmd) if compiler_cmd else "no-compiler",
    ):
        h.update(part.encode("utf-8"))
        h.update(b"\0")
    return h.hexdigest()


def _load_opts(opts):
    """Options for an nlpsol created from a compiled library (no expansion to do)."""
    return {k: v for k, v in opts.items() if k != "expand"}


def _check_entry(entry, key, n_x, n_g):
    meta_path, lib = entry / "meta.json", entry / "nlp.so"
    if not (meta_path.is_file() and lib.is_file()):
        return False
    try:
        meta = json.loads(meta_path.read_text())
    except (OSError, ValueError):
        return False
    return (
        meta.get("key") == key
        and meta.get("n_variables") == n_x
        and meta.get("n_constraints") == n_g
        and meta.get("format") == FORMAT
        and meta.get("library_bytes") == lib.stat().st_size  # cheap guard against truncation
    )


def _compile(solver, tmpdir, cmd, progress):
    t0 = time.perf_counter()
    with _CWD_LOCK:  # casadi takes a bare file name and writes into the working directory
        cwd = os.getcwd()
        try:
            os.chdir(tmpdir)
            solver.generate_dependencies("nlp.c")
        finally:
            os.chdir(cwd)
    t1 = time.perf_counter()
    src, lib = Path(tmpdir) / "nlp.c", Path(tmpdir) / "nlp.so"
    res = subprocess.run([*cmd, "-o", str(lib), str(src), "-lm"], capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"compiling the NLP failed ({' '.join(cmd)}): {res.stderr.strip()[:2000]}")
    size = src.stat().st_size
    src.unlink()
    progress(f"NLP cache: generated {size / 1e6:.1f} MB of C in {t1 - t0:.2f} s, compiled in {time.perf_counter() - t1:.2f} s")
    return lib


def cached_build(cache, nlp, opts, build, plugin="ipopt", progress=None):
    """The solver `build(nlp, opts)` through the compiled cache `cache` (a CacheConfig
    or a directory): `build` is called with the NLP dict (in-memory solver) or with the
    path of the entry's compiled library and the options for it (a cache hit); it is
    predyn.predict.solver's nlpsol, the only one (this module keys, compiles and loads).
    Returns (solver, info) with info = {"cache": "hit" | "miss" | "busy" | "off" |
    "error", "key": ..., "entry": path or None, "detail": text}."""
    progress = progress or (lambda msg: None)
    if not isinstance(cache, CacheConfig):
        cache = CacheConfig(Path(cache))
    cmd = find_compiler(cache.compiler)
    if cmd is None:
        progress(f"NLP cache off: no compiler for {cache.compiler!r} (install tcc, or set the compiler)")
        return build(nlp, opts), {"cache": "off", "key": None, "entry": None, "detail": f"no compiler ({cache.compiler})"}
    n_x, n_g = int(nlp["x"].numel()), int(nlp["g"].numel())
    key = nlp_key(nlp, plugin, opts, cmd)
    root = Path(cache.dir)
    entry = root / key
    info = {"key": key, "entry": str(entry)}

    def load():
        solver = build(str(entry / "nlp.so"), _load_opts(opts))
        if int(solver.size1_in("x0")) != n_x:
            raise RuntimeError(f"cached solver has {solver.size1_in('x0')} variables, expected {n_x}")
        return solver

    if _check_entry(entry, key, n_x, n_g):
        try:
            solver = load()
            progress(f"NLP cache hit: {entry}")
            return solver, {**info, "cache": "hit", "detail": ""}
        except Exception as exc:  # damaged entry: rebuild below
            progress(f"NLP cache entry {entry} unusable ({exc}); rebuilding")

    root.mkdir(parents=True, exist_ok=True)
    lock = open(root / f"{key}.lock", "a+")
    try:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            progress("NLP cache: another process is compiling this NLP; building in memory")
            return build(nlp, opts), {**info, "cache": "busy", "detail": "entry being built elsewhere"}
        if _check_entry(entry, key, n_x, n_g):  # finished while we looked
            with contextlib.suppress(Exception):
                return load(), {**info, "cache": "hit", "detail": "after lock"}
        for stale in root.glob(f".{key}.*"):  # left by a killed build (we hold the lock)
            shutil.rmtree(stale, ignore_errors=True)
        solver = build(nlp, opts)
        tmp = Path(tempfile.mkdtemp(prefix=f".{key}.", dir=root))
        try:
            lib = _compile(solver, tmp, cmd, progress)
            meta = {
                "format": FORMAT,
                "key": key,
                "n_variables": n_x,
                "n_constraints": n_g,
                "plugin": plugin,
                "casadi": ca.__version__,
                "compiler": " ".join(cmd),
                "library_bytes": lib.stat().st_size,
            }
            (tmp / "meta.json").write_text(json.dumps(meta, indent=1, sort_keys=True))
            os.chmod(tmp, 0o755)
            if entry.exists():  # damaged: replace
                shutil.rmtree(entry, ignore_errors=True)
            os.rename(tmp, entry)
        except Exception as exc:
            progress(f"NLP cache: could not write an entry ({exc}); using the in-memory solver")
            return solver, {**info, "cache": "error", "detail": str(exc)[:500]}
        finally:  # also on KeyboardInterrupt / SystemExit
            if tmp.exists():
                shutil.rmtree(tmp, ignore_errors=True)
        try:  # use the compiled code from the first case on: every case runs the same code
            return load(), {**info, "cache": "miss", "detail": "compiled"}
        except Exception as exc:
            progress(f"NLP cache: new entry does not load ({exc}); using the in-memory solver")
            return solver, {**info, "cache": "error", "detail": str(exc)[:500]}
    finally:
        lock.close()
