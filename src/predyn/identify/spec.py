"""The config's identifications (section `identify:`, schema src/predyn/schemas/
identify.schema.yaml): checks beyond the schema, and the files each one reads."""

from __future__ import annotations

from pathlib import Path

from predyn.errors import InputError
from predyn.identify import references

def check(entries, file="<config>", root="."):
    """Validate the entries (schema; unique names per task; weights, start and default
    naming only candidate terms; oracles only for prediction data). Returns
    [(task name, entry)] in order."""
    from predyn.identify.wholebody import task_kind
    from predyn.schemas import read_yaml, validate

    entries = list(entries or [])
    validate(entries, "identify", file, prefix="identify")
    out, seen = [], {}
    for k, e in enumerate(entries):
        where = f"identify.{k}"
        tf = Path(root) / e["task"]
        if not tf.is_file():
            raise InputError(file, f"{where}.task", "a task file that exists", e["task"])
        task = (read_yaml(tf) or {}).get("task")
        engine = task_kind(tf)
        key = (task, e["name"])
        if key in seen:
            raise InputError(file, f"{where}.name", f"a name used once per task (identify.{seen[key]} has it)", e["name"])
        seen[key] = k
        names = [t if isinstance(t, str) else (t.get("name") or t["type"]) for t in e["terms"]]
        if len(set(names)) != len(names):
            raise InputError(file, f"{where}.terms", "each candidate term once", names)
        for field in ("start", "default"):
            extra = sorted(set(e.get(field) or {}) - set(names))
            if extra:
                raise InputError(file, f"{where}.{field}", f"weights of the candidate terms {names}", extra)
        for role in ("train", "test"):
            for j, r in enumerate(e.get(role) or []):
                if "oracle" in r:
                    w = r["oracle"]["weights"]
                    if set(w) != set(names):
                        raise InputError(file, f"{where}.{role}.{j}.oracle.weights", f"a weight for each of {names}", sorted(w))
                if "schwartz2008" in r and engine != "walking":
                    raise InputError(file, f"{where}.{role}.{j}", "a Schwartz 2008 band only for a walking task", engine)
                if "trial" in r and engine == "small":
                    raise InputError(file, f"{where}.{role}.{j}", "an oracle for a small-engine task (no mocap trial)", r["trial"])
        rnames = [references.name(r) for role in ("train", "test") for r in (e.get(role) or [])]
        dup = sorted({n for n in rnames if rnames.count(n) > 1})
        if dup:
            raise InputError(file, f"{where}", "train and test references with distinct names (set `name`)", dup)
        out.append((task, e))
    return out


def rule_inputs(entry, data_dir, mocap_trials):
    """{role: path}: the task file and the files the references read."""
    from predyn.identify.wholebody import task_kind

    engine = task_kind(entry["task"])
    out = {"task": entry["task"]}
    for role in ("train", "test"):
        for r in entry.get(role) or []:
            out.update(references.inputs(r, engine, data_dir, mocap_trials or {}))
    return out


def needs_data(entry):
    """Whether an identification reads published or processed data (any non-oracle
    reference) or a whole-body task (whose initial guess may read data_dir)."""
    return any("oracle" not in r for role in ("train", "test") for r in (entry.get(role) or []))
