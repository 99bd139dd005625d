"""Persistent compile cache of the node groups' derivative functions (issue 19).

The assembled NLP (predyn.predict.assembled) derives, per node group, a cost gradient, a
constraint Jacobian and a Lagrangian Hessian from the group's SX function, and may compile
them to native code. Deriving them (the whole-body Hessians: about 1 M SX instructions
each) and compiling them are most of a walking build; both are the same for every run of
the same problem. This cache keeps the compiled libraries between runs and processes:

    <dir>/<name>_<key>.so (+ .json: compiler, flags, compile time)

key = sha256 of the group's own SX function (its serialisation, small: the node function,
not its derivative), the kind of derivative and its recipe (cost Hessian mode), the source
text of the module that derives it (a change of the derivation code changes every key),
the CasADi version, and the compiler (binary, version) and its flags. A hit skips the
derivation *and* the compile: the library is loaded with `ca.external` (milliseconds).
Serialising the derived functions themselves instead was measured and rejected: a
walking step's Hessians serialise to 577 MB and take 8 s to write and 8 s to read, more
than deriving them.

Directory: `$PREDYN_CACHE_DIR/node_functions` when that variable is set (empty, `0`, `off`
or `none` turn the cache off: compiled code then goes to a private temporary directory,
as before), else the directory of an active `nlp_cache` block, else
`<project>/.cache/predyn/node_functions` for a source checkout (`.cache/` is git-ignored),
else the user cache (`$XDG_CACHE_HOME` or `~/.cache`)`/predyn/node_functions`.
Libraries are written atomically (predyn.dynamics.compiled.compile_function); a damaged
one that does not load is rebuilt. A hit refreshes the entry's modification time; after
a compile, the least recently used entries are deleted while the directory holds more
than `$PREDYN_CACHE_MAX_MB` (default 1000) MB (every change of the deriving code makes new
keys, so old entries are left behind). Delete the directory to reclaim all of its space.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
from functools import lru_cache
from pathlib import Path

import casadi as ca

__all__ = ["OFF", "cache_root", "cached_function", "compiler_id", "derived_key", "prune", "touch"]

FORMAT = 1  # bump when the layout of an entry changes
OFF = ("", "0", "off", "none", "false", "no")
SUBDIR = "node_functions"
DEFAULT_MAX_MB = 1000.0


def _project_root():
    """The checkout holding this package (an editable install), or None."""
    here = Path(__file__).resolve()
    for parent in here.parents[:4]:
        if (parent / "pyproject.toml").is_file() and (parent / "src" / "predyn").is_dir():
            return parent
    return None


def cache_root():
    """The persistent directory of compiled node functions, or None (cache off)."""
    env = os.environ.get("PREDYN_CACHE_DIR")
    if env is not None:
        return None if env.strip().lower() in OFF else Path(env).expanduser() / SUBDIR
    from predyn.predict.cache import active_cache

    active = active_cache()
    if active is not None:
        return Path(active.dir) / SUBDIR
    root = _project_root()
    if root is not None:
        return root / ".cache" / "predyn" / SUBDIR
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "predyn" / SUBDIR


@lru_cache(maxsize=None)
def compiler_id(compiler):
    """Identity of a compiler binary: path, first line of its version text, size, mtime."""
    exe = shutil.which(compiler)
    if exe is None:
        return f"{compiler}|missing"
    try:
        out = subprocess.run([exe, "-v"], capture_output=True, text=True, timeout=10)
        version = ((out.stdout + out.stderr).strip().splitlines() or ["?"])[0]
    except (OSError, subprocess.SubprocessError):
        version = "?"
    st = os.stat(exe)
    return f"{exe}|{version}|{st.st_size}|{int(st.st_mtime)}"


@lru_cache(maxsize=None)
def _module_digest(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def derived_key(source: ca.Function, kind: str, recipe: str, compiler: str, flags=(), deriver=None) -> str:
    """Key (hex, 32 characters) of the function of kind `kind` derived from `source` with
    `recipe`, compiled by `compiler` with `flags`; `deriver`: the file of the deriving code."""
    h = hashlib.sha256()
    for part in (
        f"predyn-node-cache/{FORMAT}",
        source.serialize(),
        kind,
        recipe,
        _module_digest(str(deriver)) if deriver else "",
        ca.__version__,
        compiler_id(compiler),
        " ".join(flags),
    ):
        h.update(part.encode("utf-8"))
        h.update(b"\0")
    return h.hexdigest()[:32]


def cached_function(name: str, source: ca.Function, build, deriver) -> ca.Function:
    """The Function `build()` derives from `source`, kept serialised in the cache root as
    `<name>_<key>.casadi` (key: the source function, the deriving module `deriver`'s text,
    the CasADi version). For functions that are slow to build in Python and small to keep:
    the closed-form RNEA derivatives of the 55-DOF model take 1.7-2.5 s of SX operations
    to build, 8 MB and 0.13 s to load. With the cache off, or when the entry cannot be
    written or read, `build()` as before (the same function)."""
    root = cache_root()
    if root is None:
        return build()
    h = hashlib.sha256()
    for part in (f"predyn-serialized/{FORMAT}", name, source.serialize(), _module_digest(str(deriver)), ca.__version__):
        h.update(part.encode("utf-8"))
        h.update(b"\0")
    path = Path(root) / f"{name}_{h.hexdigest()[:32]}.casadi"
    if path.is_file():
        try:
            out = ca.Function.load(str(path))
            touch(path)
            return out
        except Exception:  # a damaged entry: rebuilt below
            path.unlink(missing_ok=True)
    out = build()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        out.save(str(tmp))
        os.replace(tmp, path)  # atomic: a reader sees the whole entry or none
    except (OSError, RuntimeError):
        pass
    return out


def touch(lib):
    """Mark a library as used now (least-recently-used pruning)."""
    try:
        os.utime(lib)
    except OSError:
        pass


def prune(root, max_mb=None):
    """Delete the least recently used libraries (and their .json) of `root` until it holds
    at most 80 % of `max_mb` MB, when it holds more than `max_mb`. Returns the number of
    entries deleted."""
    if max_mb is None:
        try:
            max_mb = float(os.environ.get("PREDYN_CACHE_MAX_MB", DEFAULT_MAX_MB))
        except ValueError:
            max_mb = DEFAULT_MAX_MB
    entries = []
    for lib in [*Path(root).glob("*.so"), *Path(root).glob("*.casadi")]:
        try:
            st = lib.stat()
        except OSError:
            continue
        entries.append((st.st_mtime, st.st_size, lib))
    total = sum(e[1] for e in entries)
    if total <= max_mb * 1e6:
        return 0
    removed = 0
    for _, size, lib in sorted(entries):
        if total <= 0.8 * max_mb * 1e6:
            break
        for path in (lib, lib.with_suffix(".json"), lib.with_suffix(".lock")):
            try:
                path.unlink()
            except OSError:
                pass
        total -= size
        removed += 1
    return removed
