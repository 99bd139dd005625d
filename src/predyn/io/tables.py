"""Parquet tables with units and provenance, written atomically and reproducibly.

Every column carries its unit as Arrow field metadata ``{"unit": ...}`` ("" = no unit:
text, flags, counts). The schema metadata holds the caller's provenance (model, config
hash, task, case, ...) plus ``predyn.version``, ``predyn.packages`` (JSON: versions of
numpy, scipy, casadi, pyarrow, pandas, python), ``predyn.units`` (JSON: the same units as
a column -> unit map, for readers that drop field metadata) and ``predyn.table`` (the
contract checked, if any). Nothing time-dependent is stored, and the Parquet writer
settings are fixed, so identical data give identical bytes (same package versions).

Table contracts (`summary`, `profiles`, `grf`, `zmp`) ship with the package as
``predyn/schemas/<name>.table.yaml``; ``schema=`` also accepts a path to such a file.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import platform
from functools import lru_cache
from importlib import metadata as _im
from importlib import resources
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

import predyn
from predyn.errors import InputError
from predyn.io._atomic import atomic_output
from predyn.schemas import read_yaml, validate

__all__ = [
    "write_table",
    "write_tables",
    "read_table",
    "config_hash",
    "table_schema",
    "table_units",
    "validate_table",
    "package_versions",
    "provenance",
]

PACKAGES = ("numpy", "scipy", "casadi", "pyarrow", "pandas")
RESERVED_PREFIX = "predyn."

# Fixed writer settings: changing them changes the bytes of every output.
_PARQUET_OPTIONS = dict(
    compression="zstd",
    compression_level=3,
    row_group_size=1 << 20,
    version="2.6",
    use_dictionary=True,
    write_statistics=True,
    store_schema=True,  # keeps the field metadata (units) in ARROW:schema
)

_DTYPES = {"string": pa.string(), "bool": pa.bool_(), "int64": pa.int64(), "float64": pa.float64()}


# -- provenance -------------------------------------------------------------------------


@lru_cache(maxsize=None)
def package_versions():
    """{package: version} of the numerical stack (and python), "not installed" if absent."""
    out = {}
    for name in PACKAGES:
        try:
            out[name] = _im.version(name)
        except _im.PackageNotFoundError:
            out[name] = "not installed"
    out["python"] = platform.python_version()
    return out


def _json_default(obj):
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, (set, frozenset)):
        return sorted(obj, key=repr)
    if isinstance(obj, Path):
        return obj.as_posix()
    raise TypeError(f"config_hash: cannot canonicalise a {type(obj).__name__}: {obj!r}")


def _canonical_json(obj):
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=False, default=_json_default, allow_nan=True)


def config_hash(obj):
    """sha256 hex digest of `obj` as canonical JSON (sorted keys, no whitespace).

    Tuples hash like lists, numpy scalars/arrays like their Python values, Paths like
    their POSIX strings; equal configs give equal hashes across runs and machines.
    """
    return hashlib.sha256(_canonical_json(obj).encode("utf-8")).hexdigest()


def provenance(model=None, config=None, **extra):
    """Schema metadata for a table: {"model": name, "model_digest": ..., "config_hash": ...}
    plus `extra` (task=..., case=..., stage inputs ...), all as strings for write_table.

    `config` is the (sub)config dict the output depends on; it is hashed, not stored.
    """
    out = {}
    if model is not None:
        out["model"] = model.name
        if getattr(model, "digest", ""):
            out["model_digest"] = model.digest
    if config is not None:
        out["config_hash"] = config_hash(config)
    for k, v in extra.items():
        out[k] = _metadata_value(v)
    return out


# -- table contracts --------------------------------------------------------------------


def _load_contract(text_or_data, where):
    data = text_or_data
    if not isinstance(data, dict):
        raise InputError(where, "<top level>", "a table contract mapping with name and columns", type(data).__name__)
    validate(data, "table", where)
    names = [c["name"] for c in data["columns"]]
    for k, n in enumerate(names):
        if names.index(n) != k:
            raise InputError(where, f"columns.{k}.name", "unique column names", n)
    return data


@lru_cache(maxsize=None)
def _packaged_contract(name):
    res = resources.files("predyn.schemas").joinpath(f"{name}.table.yaml")
    if not res.is_file():
        known = sorted(
            p.name[: -len(".table.yaml")] for p in resources.files("predyn.schemas").iterdir() if p.name.endswith(".table.yaml")
        )
        raise ValueError(f"no packaged table schema {name!r} (known: {', '.join(known)}; or pass a path to a .yaml file)")
    import yaml

    return _load_contract(yaml.safe_load(res.read_text()), f"predyn/schemas/{name}.table.yaml")


def table_schema(schema):
    """The table contract `schema` as a dict: a packaged name ('summary', 'profiles',
    'grf', 'zmp') or a path to a YAML file in the same format (schemas/table.schema.yaml)."""
    if isinstance(schema, dict):
        return _load_contract(schema, "<dict>")
    s = str(schema)
    if isinstance(schema, Path) or s.endswith((".yaml", ".yml")) or "/" in s:
        return _load_contract(read_yaml(s), s)
    return _packaged_contract(s)


def table_units(schema):
    """{column: unit} fixed by a table contract (columns without a fixed unit left out)."""
    return {c["name"]: c["unit"] for c in table_schema(schema)["columns"] if "unit" in c}


# -- building and checking Arrow tables -------------------------------------------------


def _to_arrow_array(values, name, file):
    """One column as an Arrow array; NaN in float data stays NaN (not null)."""
    try:
        if isinstance(values, pa.ChunkedArray):
            arr = values.combine_chunks()
        elif isinstance(values, pa.Array):
            arr = values
        elif isinstance(values, pd.Series):
            if isinstance(values.dtype, np.dtype) and values.dtype.kind in "fiub":
                arr = pa.array(values.to_numpy())
            else:
                arr = pa.array(values)  # str / nullable / object dtypes: None/NA -> null
        else:
            v = values if isinstance(values, np.ndarray) else np.asarray(values) if _is_numeric_list(values) else values
            if isinstance(v, np.ndarray) and v.ndim != 1:
                raise ValueError(f"a 1-D column, got shape {v.shape}")
            arr = pa.array(v)
    except (pa.ArrowException, ValueError, TypeError) as exc:
        raise InputError(file, name, f"a column convertible to Arrow ({exc})") from exc
    if pa.types.is_dictionary(arr.type):  # pandas categoricals: store the values
        arr = arr.dictionary_decode()
    if pa.types.is_large_string(arr.type):
        arr = arr.cast(pa.string())
    return arr


def _is_numeric_list(values):
    try:
        return len(values) > 0 and all(isinstance(x, (int, float, bool, np.number, np.bool_)) for x in values)
    except TypeError:
        return False


def _columns(data, file):
    if isinstance(data, pa.Table):
        items = [(n, data.column(n)) for n in data.column_names]
    elif isinstance(data, pd.DataFrame):
        items = [(c, data[c]) for c in data.columns]
    elif isinstance(data, dict):
        items = list(data.items())
    else:
        raise TypeError(f"write_table: data must be a DataFrame, a dict of columns or a pyarrow Table, got {type(data).__name__}")
    names = [n for n, _ in items]
    for n in names:
        if not isinstance(n, str) or not n:
            raise InputError(file, repr(n), "column names that are non-empty strings")
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise InputError(file, dup[0], "unique column names", "duplicated")
    arrays = [_to_arrow_array(v, n, file) for n, v in items]
    lengths = {len(a) for a in arrays}
    if len(lengths) > 1:
        got = {n: len(a) for n, a in zip(names, arrays)}
        raise InputError(file, "<columns>", "columns of equal length", got)
    return names, arrays


def _coerce(arr, want, name, file, schema_name):
    """Cast `arr` to the contract dtype `want` if that loses nothing, else InputError."""
    target = _DTYPES[want]
    have = arr.type
    if have == target:
        return arr
    expected = f"dtype {want} (table schema '{schema_name}')"
    ok = (
        pa.types.is_null(have)
        or (want == "string" and pa.types.is_large_string(have))
        or (want == "int64" and pa.types.is_integer(have))
        or (want == "float64" and (pa.types.is_integer(have) or pa.types.is_floating(have)))
    )
    if want == "int64" and pa.types.is_floating(have):
        # integral floats (pandas turns int columns with missing values into float): NaN -> null
        vals = arr.to_numpy(zero_copy_only=False)
        finite = vals[~np.isnan(vals)]
        if np.all(finite == np.round(finite)) and np.all(np.abs(finite) < 2**53):
            arr = pc.if_else(pc.is_nan(arr), pa.scalar(None, have), arr)
            ok = True
    if not ok:
        raise InputError(file, name, expected, str(have))
    try:
        return arr.cast(target, safe=True)
    except pa.ArrowInvalid as exc:
        raise InputError(file, name, expected, f"{have} not losslessly castable ({exc})") from exc


def validate_table(names, arrays, schema, file):
    """Check columns against a contract; return (arrays cast to the contract dtypes, contract).

    Raises InputError naming `file` and the offending column: a required column missing,
    a dtype that does not cast without loss, a null where the contract forbids it.
    """
    contract = table_schema(schema)
    sname = contract["name"]
    index = {n: i for i, n in enumerate(names)}
    arrays = list(arrays)
    for col in contract["columns"]:
        n = col["name"]
        if n not in index:
            if col.get("required", True):
                raise InputError(
                    file, n, f"a column '{n}' of dtype {col['dtype']} (required by table schema '{sname}')", "missing"
                )
            continue
        i = index[n]
        arrays[i] = _coerce(arrays[i], col["dtype"], n, file, sname)
        if not col.get("nullable", True) and arrays[i].null_count:
            raise InputError(file, n, f"no missing values (table schema '{sname}')", f"{arrays[i].null_count} nulls")
    return arrays, contract


def _units_for(names, arrays, units, contract, file):
    units = dict(units or {})
    unknown = sorted(set(units) - set(names))
    if unknown:
        raise ValueError(f"{file}: units given for columns not in the table: {unknown}")
    fixed = {c["name"]: c["unit"] for c in contract["columns"] if "unit" in c} if contract else {}
    out = {}
    for n, a in zip(names, arrays):
        u = units.get(n)
        if n in fixed:
            if u is not None and u != fixed[n]:
                raise InputError(file, n, f"unit {fixed[n]!r} (table schema '{contract['name']}')", u)
            u = fixed[n]
        if u is None:
            if pa.types.is_floating(a.type):
                raise ValueError(f"{file}: column {n!r}: no unit given (pass units={{{n!r}: ...}}; '' if it has none)")
            u = ""
        if not isinstance(u, str):
            raise ValueError(f"{file}: column {n!r}: unit must be a string, got {u!r}")
        out[n] = u
    return out


def _metadata_value(v):
    return v if isinstance(v, str) else _canonical_json(v)


# -- public API -------------------------------------------------------------------------


def write_table(path, data, units, metadata=None, schema=None):
    """Write `data` to the Parquet file `path` with units and provenance.

    data: a pandas DataFrame, a dict of 1-D columns, or a pyarrow Table.
    units: {column: unit} (SI, "" for none). Every float column needs one unless the
        contract `schema` fixes it; a unit that contradicts the contract is an error.
    metadata: {key: value} provenance (model, config_hash, task, case, ...); non-string
        values are stored as canonical JSON. Keys starting with "predyn." are reserved.
    schema: a packaged table contract name ('summary', 'profiles', 'grf', 'zmp') or a
        path to one; required columns, dtypes (cast when lossless) and units are checked.

    The write is atomic (temporary file + os.replace) and byte-reproducible. Returns the
    Path written.
    """
    return write_tables([(path, data, units, metadata, schema)])[0]


def write_tables(entries):
    """Write several tables as one: entries are (path, data, units, metadata, schema)
    tuples, each as write_table's arguments. Every table is built and checked before any
    file is written, and all are written to temporary files before the first is moved
    onto its path: an error in any of them (bad column, unit, schema) leaves none of the
    targets written or changed. Returns the Paths written."""
    tables = [(Path(e[0]), _arrow_table(Path(e[0]), *e[1:])) for e in entries]
    with contextlib.ExitStack() as stack:
        for path, table in tables:
            tmp = stack.enter_context(atomic_output(path))
            pq.write_table(table, tmp, **_PARQUET_OPTIONS)
    return [path for path, _ in tables]


def _arrow_table(path, data, units, metadata=None, schema=None):
    """The Arrow table write_table writes: columns checked against `schema`, units as
    field metadata, provenance and the predyn.* keys as schema metadata."""
    names, arrays = _columns(data, path)
    contract = None
    if schema is not None:
        arrays, contract = validate_table(names, arrays, schema, path)
    col_units = _units_for(names, arrays, units, contract, path)

    meta = {}
    for k, v in (metadata or {}).items():
        k = str(k)
        if k.startswith(RESERVED_PREFIX):
            raise ValueError(f"{path}: metadata key {k!r}: the prefix {RESERVED_PREFIX!r} is reserved")
        meta[k] = _metadata_value(v)
    meta["predyn.version"] = predyn.__version__
    meta["predyn.packages"] = _canonical_json(package_versions())
    meta["predyn.units"] = _canonical_json(col_units)
    if contract is not None:
        meta["predyn.table"] = contract["name"]

    fields = [pa.field(n, a.type, metadata={"unit": col_units[n]}) for n, a in zip(names, arrays)]
    arrow_schema = pa.schema(fields, metadata={k: meta[k] for k in sorted(meta)})
    return pa.Table.from_arrays(arrays, schema=arrow_schema)


def read_table(path, columns=None):
    """Read a table written by write_table: (DataFrame, {column: unit}, {key: value}).

    The metadata dict holds the caller's provenance and the predyn.* keys, all strings.
    A missing or unreadable file is an InputError naming it.
    """
    path = Path(path)
    try:
        table = pq.read_table(path, columns=columns)
    except FileNotFoundError as exc:
        raise InputError(path, "<file>", "an existing Parquet file") from exc
    except (pa.ArrowException, OSError) as exc:
        raise InputError(path, "<file>", f"a readable Parquet file ({exc})") from exc
    units = {}
    for f in table.schema:
        md = f.metadata or {}
        units[f.name] = md.get(b"unit", b"").decode("utf-8") if b"unit" in md else None
    meta = {k.decode("utf-8"): v.decode("utf-8") for k, v in (table.schema.metadata or {}).items() if not k.startswith(b"ARROW:")}
    if any(u is None for u in units.values()) and "predyn.units" in meta:
        stored = json.loads(meta["predyn.units"])
        units = {n: (stored.get(n) if u is None else u) for n, u in units.items()}
    df = table.replace_schema_metadata(None).to_pandas()
    return df, units, meta
