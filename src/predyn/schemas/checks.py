"""Checks a JSON schema cannot express, shared by every file reader: names that must be
unique across files or entries, lower/upper pairs in order, and per-DOF vectors of the
right length. Each raises predyn.errors.InputError naming file, field, expected and got.
"""

from __future__ import annotations

import numbers
import re

from predyn.errors import InputError

__all__ = ["check_bounds", "check_unique", "config_source", "per_dof", "unique_config_names"]


def check_unique(items, what):
    """items: iterable of (name, file, field). Raise on the second use of a name, naming
    both places (file and field of each)."""
    seen = {}
    for name, file, field in items:
        if name in seen:
            f0, fld0 = seen[name]
            raise InputError(file, field, f"a {what} name used once (it is also {f0}: field '{fld0}')", name)
        seen[name] = (str(file), str(field))


def config_source(key, files, default="config/config.yaml"):
    """The config file that gives the top-level `key` (the last of `files` with it, as
    Snakemake's --configfile files override in order): the file an error in that section
    names. Each file is read strictly (predyn.schemas.read_yaml: a duplicate key or a
    non-finite number is an InputError naming it)."""
    from predyn.schemas import read_yaml

    found = default
    for f in files or []:
        data = read_yaml(f)
        if isinstance(data, dict) and key in data:
            found = str(f)
    return found


def unique_config_names(config, source="config/config.yaml"):
    """Trials, comparisons and studies of the config: one entry per name."""
    sections = (
        (("mocap", "trials"), "mocap trial"),
        (("validate", "comparisons"), "comparison"),
        (("studies", "run"), "study"),
    )
    for (sec, key), what in sections:
        entries = ((config or {}).get(sec) or {}).get(key) or []
        check_unique(
            ((e["name"], source, f"{sec}.{key}.{k}.name") for k, e in enumerate(entries) if isinstance(e, dict) and "name" in e),
            what,
        )


# -- lower <= upper ---------------------------------------------------------------------
# keys whose value is a [lower, upper] pair (or a mapping of such pairs, e.g. limits_deg)
_PAIR_KEY = re.compile(r"^(bounds|limits|limits_[a-z]+|(.*_)?range(_[a-z]+)?)$")
_DICT_PAIRS = (("lower", "upper"), ("start", "stop"), ("min", "max"), ("start_frac", "end_frac"))


def _num(v):
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _pair(v):
    return isinstance(v, (list, tuple)) and len(v) == 2 and all(_num(x) for x in v)


def _order(lo, hi, file, field, what):
    los = lo if isinstance(lo, (list, tuple)) else None
    his = hi if isinstance(hi, (list, tuple)) else None
    if los is None and his is None:
        if _num(lo) and _num(hi) and lo > hi:
            raise InputError(file, field, f"{what} (lower <= upper)", [lo, hi])
        return
    n = len(los if los is not None else his)
    for i in range(n):
        a = los[i] if los is not None else lo
        b = his[i] if his is not None else hi
        if _num(a) and _num(b) and a > b:
            raise InputError(file, f"{field}[{i}]" if n > 1 else field, f"{what} (lower <= upper)", [a, b])


def check_bounds(data, file, prefix=""):
    """Walk a parsed file (dicts, lists) and reject every reversed lower/upper pair:
    values of keys named bounds, limits, limits_*, *range, *_range_* given as [lo, hi]
    (or mappings of them), and sibling keys lower/upper, start/stop, min/max, *_min/*_max,
    *_lower/*_upper, start_frac/end_frac. Equal values are allowed (a frozen DOF)."""

    def walk(node, path):
        if isinstance(node, dict):
            for a, b in _DICT_PAIRS:
                if a in node and b in node:
                    _order(node[a], node[b], file, ".".join(path + [f"{a}/{b}"]) or f"{a}/{b}", f"{a} <= {b}")
            for k in node:
                if isinstance(k, str):
                    for sa, sb in (("_min", "_max"), ("_lower", "_upper")):
                        if k.endswith(sa) and (k[: -len(sa)] + sb) in node:
                            other = k[: -len(sa)] + sb
                            _order(node[k], node[other], file, ".".join(path + [f"{k}/{other}"]), f"{k} <= {other}")
            for k, v in node.items():
                sub = path + [str(k)]
                if isinstance(k, str) and _PAIR_KEY.match(k):
                    if _pair(v):
                        _order(v[0], v[1], file, ".".join(sub), "a [lower, upper] pair")
                    elif isinstance(v, dict) and v and all(_pair(x) for x in v.values()):
                        for name, x in v.items():
                            _order(x[0], x[1], file, ".".join(sub + [str(name)]), "a [lower, upper] pair")
                walk(v, sub)
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, path + [str(i)])

    walk(data, [prefix] if prefix else [])


# -- per-DOF vectors --------------------------------------------------------------------
def per_dof(value, names, file, field, what="value"):
    """A per-DOF vector as a list of len(names) numbers: `value` may be a scalar (every DOF),
    a list of exactly len(names) numbers, or a mapping {DOF name: number} naming each DOF
    once. Anything else is an InputError naming file, field, expected and got."""
    n = len(names)
    expected = f"{n} {what}s (one per DOF: {', '.join(names)}), a single number for all, or a mapping by DOF name"
    if _num(value):
        return [value] * n
    if isinstance(value, (list, tuple)):
        if len(value) != n or not all(_num(v) for v in value):
            got = f"{len(value)} value{'s' if len(value) != 1 else ''} {list(value)!r}"
            raise InputError(file, field, expected, _Raw(got))
        return list(value)
    if isinstance(value, dict):
        unknown = [k for k in value if k not in names]
        missing = [k for k in names if k not in value]
        if unknown or missing or not all(_num(v) for v in value.values()):
            bits = []
            if unknown:
                bits.append(f"unknown DOF(s) {unknown}")
            if missing:
                bits.append(f"missing DOF(s) {missing}")
            if not bits:
                bits.append(f"non-numbers in {value!r}")
            raise InputError(file, field, expected, _Raw("a mapping with " + " and ".join(bits)))
        return [value[k] for k in names]
    raise InputError(file, field, expected, value)


class _Raw(str):
    """A `got` text shown as is (InputError shows got with repr)."""

    def __repr__(self):
        return str(self)
