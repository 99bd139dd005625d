"""JSON schemas (YAML) for predyn's data files, and a validator that names file and field."""

import math
from functools import lru_cache
from importlib import resources

import jsonschema
import yaml

from predyn.errors import InputError


@lru_cache(maxsize=None)
def load_schema(name):
    """The schema `name` (e.g. 'skeleton') shipped with the package, as a dict."""
    text = resources.files("predyn.schemas").joinpath(f"{name}.schema.yaml").read_text()
    return yaml.safe_load(text)


_SafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def validate(data, schema_name, file, prefix=""):
    """Validate `data` against a schema; raise InputError naming file and field.

    schema_name: a packaged schema's name (e.g. 'task') or a path to a schema file (a
    dict is used as is); prefix: dotted path of `data` inside `file` (e.g. 'studies').
    A failed oneOf/anyOf says what is expected (the schema's `description`, else the
    alternatives' descriptions), not "not valid under any of the given schemas".
    Defaults declared in the schema are not filled in: readers apply their own.
    """
    if isinstance(schema_name, dict):
        schema = schema_name
    elif str(schema_name).endswith((".yaml", ".yml", ".json")):
        schema = read_yaml(schema_name)
    else:
        schema = load_schema(schema_name)
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(data), key=lambda e: [str(p) for p in e.absolute_path])
    if errors:
        err = errors[0]
        field = ".".join([prefix] * bool(prefix) + [str(p) for p in err.absolute_path]) or "<top level>"
        raise InputError(file, field, *expected_text(err))


def expected_text(err):
    """(expected, got) of a jsonschema ValidationError, in words."""
    if err.validator in ("oneOf", "anyOf"):
        desc = err.schema.get("description") if isinstance(err.schema, dict) else None
        if not desc:
            alts = [_describe(s) for s in err.validator_value]
            desc = " or ".join(alts) if all(alts) else None
        if desc:
            if "valid under each of" in err.message:
                desc = f"exactly one of: {desc}"
            return desc, _short(err.instance)
    return err.message, None


def _describe(schema):
    if not isinstance(schema, dict):
        return ""
    if schema.get("description"):
        return schema["description"]
    if "required" in schema and set(schema) <= {"required", "not"}:
        text = "a mapping with " + " and ".join(schema["required"])
        nots = schema.get("not", {})
        nots = nots.get("anyOf", [nots]) if isinstance(nots, dict) else []
        others = [k for n in nots if isinstance(n, dict) for k in n.get("required", [])]
        return text + (f" (without {', '.join(others)})" if others else "")
    if "const" in schema:
        return repr(schema["const"])
    if "enum" in schema:
        return "one of " + ", ".join(map(repr, schema["enum"]))
    if "type" in schema:
        t = schema["type"]
        return f"a {t}" if isinstance(t, str) else "one of types " + ", ".join(t)
    return ""


def _short(v, n=120):
    text = repr(v)
    return v if len(text) <= n else type(v).__name__ + " " + text[: n - 3] + "..."


def _duplicate_key(node, path=(), seen_nodes=None):
    """(dotted field, line) of the first key given twice in one mapping of a composed YAML
    node tree, or None (plain PyYAML keeps the last value without a word)."""
    seen_nodes = set() if seen_nodes is None else seen_nodes
    if id(node) in seen_nodes:  # an alias of an anchored node: checked once
        return None
    seen_nodes.add(id(node))
    if isinstance(node, yaml.MappingNode):
        keys = set()
        for key_node, value_node in node.value:
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else None
            if key is not None and key != "<<":
                if key in keys:
                    return ".".join(path + (key,)), key_node.start_mark.line + 1
                keys.add(key)
            hit = _duplicate_key(value_node, path + ((key if key is not None else "?"),), seen_nodes)
            if hit:
                return hit
    elif isinstance(node, yaml.SequenceNode):
        for k, item in enumerate(node.value):
            hit = _duplicate_key(item, path + (str(k),), seen_nodes)
            if hit:
                return hit
    return None


def _non_finite(node, path=()):
    """(dotted field, value) of the first NaN or infinite number in parsed YAML, or None."""
    if isinstance(node, float) and not math.isfinite(node):
        return ".".join(map(str, path)) or "<top level>", node
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for k, v in items:
        hit = _non_finite(v, path + (k,))
        if hit:
            return hit
    return None


def load_yaml_text(text, file="<string>"):
    """Parse YAML text strictly: a duplicate key or a non-finite number (.nan, .inf) is an
    InputError naming file and field."""
    try:
        # one parse (libyaml's where PyYAML has it: the model file took 0.5 s in Python),
        # the node tree checked for duplicate keys, then constructed as safe_load does
        loader = _SafeLoader(text)
        try:
            node = loader.get_single_node()
            dup = _duplicate_key(node) if node is not None else None
            if dup:
                raise InputError(file, dup[0], f"a key given once per mapping (given again on line {dup[1]})")
            data = loader.construct_document(node) if node is not None else None
        finally:
            loader.dispose()
    except yaml.YAMLError as exc:
        raise InputError(file, "<syntax>", f"valid YAML ({exc})") from exc
    hit = _non_finite(data)
    if hit:
        raise InputError(file, hit[0], "a finite number (no .nan or .inf)", hit[1])
    return data


def read_yaml(path):
    """Read a YAML file strictly (load_yaml_text): a syntax error, a key given twice in a
    mapping or a non-finite number becomes an InputError naming the file."""
    try:
        with open(path) as fh:
            text = fh.read()
    except OSError as exc:
        raise InputError(path, "<file>", f"a readable file ({exc.strerror})") from exc
    return load_yaml_text(text, path)
