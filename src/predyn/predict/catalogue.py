"""The catalogue of whole-body task terms: importing this module imports every term module
(each registers its classes with predyn.predict.term_base.register), so TERMS holds them
all. The builders build terms here (`term_from_spec`) and check term entries against
`term_schema`; the term modules never import this one.
"""

from __future__ import annotations

# the term modules, in the catalogue's order (each registers its terms when imported)
import predyn.predict.terms  # noqa: F401  (core: torques, contact, ZMP, friction, ...)
import predyn.predict.lifting_terms  # noqa: F401
import predyn.predict.strength_terms  # noqa: F401
import predyn.predict.gait_terms  # noqa: F401
import predyn.predict.comfort_terms  # noqa: F401  (the book's discomfort, sec. 3.7.4)
import predyn.predict.momentum_terms  # noqa: F401  (whole-body angular momentum, point accelerations)
import predyn.predict.performance_terms  # noqa: F401  (the book's mechanical energy, smoothness)
from predyn.predict.term_base import COMMON_SCHEMA, TERMS

__all__ = ["TERMS", "term_from_spec", "term_schema"]


def term_from_spec(spec, ctx):
    kind = spec.get("type")
    if kind not in TERMS:
        raise ValueError(f"unknown term type {kind!r}; known: {sorted(TERMS)}")
    cls = TERMS[kind]
    mode = spec.get("mode", "path")
    if mode not in cls.modes:
        raise ValueError(f"term {kind!r} cannot be used in mode {mode!r} (allowed: {list(cls.modes)})")
    return cls.from_spec(spec, ctx)


def term_schema():
    """JSON schema of one term entry: the common fields and, per type, its own."""
    variants = []
    for kind, cls in TERMS.items():
        props = dict(COMMON_SCHEMA)
        props.update(getattr(cls, "schema_props", {}))
        props["type"] = {"const": kind}
        props["mode"] = {"enum": list(cls.modes)}
        variants.append({"if": {"properties": {"type": {"const": kind}}}, "then": {"properties": props, "additionalProperties": False}})
    return {"type": "object", "required": ["type"], "properties": {"type": {"enum": sorted(TERMS)}}, "allOf": variants}
