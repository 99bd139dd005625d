"""Where a block of code keeps its compiled node functions.

The assembled engine compiles its node groups' derivatives once per body and transcription
(predyn.predict.node_cache: `<dir>/node_functions/`). By default they go to the project's
`.cache/predyn/`; a study job names the directory of its case with

    with nlp_cache(".cache/predyn"):
        setup = build_case(...)

`nlp_cache(None)` leaves the default. (Before the small tasks moved to the assembled
engine, this module also compiled whole MX solvers with tcc; that build is retired: the
`compiler` entry of a cache setting is accepted for old configs and not used.)
"""

from __future__ import annotations

import contextlib
import contextvars
from dataclasses import dataclass
from pathlib import Path

__all__ = ["CacheConfig", "active_cache", "nlp_cache"]


@dataclass(frozen=True)
class CacheConfig:
    dir: Path
    compiler: str = "auto"


_ACTIVE: contextvars.ContextVar = contextvars.ContextVar("predyn_nlp_cache", default=None)


@contextlib.contextmanager
def nlp_cache(cache_dir, compiler="auto"):
    """Within the block, node functions are compiled into (and loaded from) `cache_dir`
    (predyn.predict.node_cache.cache_root). cache_dir None or "": the default location."""
    token = _ACTIVE.set(CacheConfig(Path(cache_dir), compiler) if cache_dir else None)
    try:
        yield
    finally:
        _ACTIVE.reset(token)


def active_cache():
    """The CacheConfig set by an enclosing nlp_cache block, or None."""
    return _ACTIVE.get()
