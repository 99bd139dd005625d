"""Published fatigue constants: the project copy (config/fatigue/constants.yaml) and the
shared CSVs it was copied from (shared/data/fatigue/, MANIFEST §7)."""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import jsonschema

from predyn.errors import InputError
from predyn.fatigue.endurance import PowerModel
from predyn.schemas import read_yaml

THREE_COMPARTMENT_CSV = "three_compartment_model_constants.csv"
POWER_MODEL_CSV = "endurance_time_power_model_FreyLawAvin2010.csv"

_TC_ROW = {
    "type": "object",
    "required": ["model", "joint_region", "parameter", "value", "unit", "status", "source", "note"],
    "properties": {
        "model": {"type": "string"},
        "joint_region": {"type": "string"},
        "parameter": {"type": "string"},
        "value": {"type": ["number", "null"]},
        "unit": {"type": "string"},
        "status": {"type": "string"},
        "source": {"type": "string"},
        "note": {"type": "string"},
    },
}
_PM_ROW = {
    "type": "object",
    "required": ["joint_region", "b0_seconds", "b1", "r2", "status", "source"],
    "properties": {
        "joint_region": {"type": "string"},
        "b0_seconds": {"type": "number", "exclusiveMinimum": 0},
        "b1": {"type": "number", "exclusiveMaximum": 0},
        "r2": {"type": ["number", "null"]},
        "status": {"type": "string"},
        "source": {"type": "string"},
    },
}
SCHEMA = {
    "type": "object",
    "required": ["citations", "three_compartment", "endurance_power_model"],
    "properties": {
        "citations": {"type": "object", "additionalProperties": {"type": "string"}},
        "three_compartment": {
            "type": "object",
            "required": ["rows"],
            "properties": {"rows": {"type": "array", "minItems": 1, "items": _TC_ROW}},
        },
        "endurance_power_model": {
            "type": "object",
            "required": ["rows"],
            "properties": {"rows": {"type": "array", "minItems": 1, "items": _PM_ROW}},
        },
    },
}


@dataclass(frozen=True)
class PublishedFR:
    """Published three-compartment F and R (1/s) of one joint region, with provenance."""

    joint_region: str
    F: float
    R: float
    status: str
    source: str


@dataclass(frozen=True)
class FatigueConstants:
    """Controller gain L, rest multiplier r, published F/R and endurance power models."""

    L: float
    r: float | None
    published: dict = field(default_factory=dict)  # region -> PublishedFR (both F and R known)
    power_models: dict = field(default_factory=dict)  # region -> PowerModel
    citations: dict = field(default_factory=dict)
    file: str = ""


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and v == v


def load_constants(path):
    """Read and check config/fatigue/constants.yaml; InputError names file and field."""
    doc = read_yaml(path)
    validator = jsonschema.Draft202012Validator(SCHEMA)
    errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))
    if errors:
        err = errors[0]
        raise InputError(path, ".".join(map(str, err.absolute_path)) or "<top level>", err.message)

    L = r = field_L = None
    values = {}
    for i, row in enumerate(doc["three_compartment"]["rows"]):
        par = row["parameter"]
        if par.startswith("L"):
            L = row["value"]
            field_L = f"three_compartment.rows.{i}.value"
        elif par.startswith("r "):
            r = row["value"]
            # r (rest recovery multiplier) may be unknown (null); if given, a number > 0
            if r is not None and not (_is_number(r) and r > 0):
                raise InputError(path, f"three_compartment.rows.{i}.value", "rest multiplier r: a number > 0 or null",
                                 r)
        elif par in ("F", "R") and row["value"] is not None:
            if not (_is_number(row["value"]) and row["value"] > 0):
                raise InputError(path, f"three_compartment.rows.{i}.value", f"a rate {par} > 0 (1/s) for {row['joint_region']}",
                                 row["value"])
            values.setdefault(row["joint_region"], {})[par] = row
    if field_L is None:
        raise InputError(path, "three_compartment.rows", "a row with parameter 'L ...' (controller gain)")
    if not (_is_number(L) and L > 0):
        raise InputError(path, field_L, "controller gain L: a number > 0 (1/s)", L)
    published = {}
    for region, pair in values.items():
        if set(pair) == {"F", "R"}:
            f_row, r_row = pair["F"], pair["R"]
            status = f_row["status"] if f_row["status"] == r_row["status"] else f"{f_row['status']}/{r_row['status']}"
            published[region] = PublishedFR(region, float(f_row["value"]), float(r_row["value"]), status, f_row["source"])
    power = {}
    for row in doc["endurance_power_model"]["rows"]:
        power[row["joint_region"]] = PowerModel(
            joint_region=row["joint_region"],
            b0=float(row["b0_seconds"]),
            b1=float(row["b1"]),
            r2=row["r2"],
            status=row["status"],
            source=row["source"],
        )
    return FatigueConstants(
        L=float(L), r=r, published=published, power_models=power, citations=doc["citations"], file=str(path)
    )


def shared_rows(data_dir):
    """The shared CSVs as rows in the project copy's layout (None where the files are absent).

    Returns {"three_compartment": [...], "endurance_power_model": [...]} or None.
    """
    d = Path(data_dir) / "fatigue"
    tc, pm = d / THREE_COMPARTMENT_CSV, d / POWER_MODEL_CSV
    if not (tc.is_file() and pm.is_file()):
        return None
    with open(tc, newline="") as fh:
        tc_rows = [dict(r, value=float(r["value"]) if r["value"] != "" else None) for r in csv.DictReader(fh)]
    with open(pm, newline="") as fh:
        pm_rows = [
            {k: (float(v) if k in ("b0_seconds", "b1", "r2") else v) for k, v in r.items()}
            for r in csv.DictReader(fh)
        ]
    return {"three_compartment": tc_rows, "endurance_power_model": pm_rows}
