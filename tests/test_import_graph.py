"""No import circles among predyn's modules (issue 18): every `import` / `from ... import`
of src/predyn, at module level or inside a function, read with ast, is an arrow from the
importing module to the predyn module it names; the arrows must form no cycle."""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"

# arrows left out of the check until the work that removes them lands
KNOWN = set()  # arrows of a cycle accepted for now (none)


def module_files(src=SRC):
    """{dotted module name: file} of the predyn package under `src`."""
    out = {}
    for f in sorted((src / "predyn").rglob("*.py")):
        parts = list(f.relative_to(src).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = f
    return out


def _resolve(name, modules):
    """The predyn module a dotted name refers to (its longest prefix that is one), or None."""
    while name and name not in modules:
        name = name.rpartition(".")[0]
    return name or None


def imports_of(name, file, modules):
    """The predyn modules module `name` (at `file`) imports."""
    package = name if file.name == "__init__.py" else name.rpartition(".")[0]
    targets = set()
    for node in ast.walk(ast.parse(file.read_text(encoding="utf-8"), filename=str(file))):
        if isinstance(node, ast.Import):
            targets.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            # `from pkg import sub` imports the submodule; `from mod import name`, the module
            targets.update(f"{mod}.{a.name}" if f"{mod}.{a.name}" in modules else mod for a in node.names)
    out = {_resolve(t, modules) for t in targets if t.startswith("predyn")}
    return {m for m in out if m is not None and m != name}


def import_graph(src=SRC):
    modules = module_files(src)
    return {name: imports_of(name, f, modules) for name, f in modules.items()}


def find_cycle(graph, skip=frozenset()):
    """One cycle [a, b, ..., a] of the graph without the arrows in `skip`, or None."""
    state, stack = {}, []

    def visit(v):
        state[v] = "open"
        stack.append(v)
        for w in sorted(graph.get(v, ())):
            if (v, w) in skip:
                continue
            if state.get(w) == "open":
                return stack[stack.index(w):] + [w]
            if w not in state:
                found = visit(w)
                if found:
                    return found
        stack.pop()
        state[v] = "done"
        return None

    for v in sorted(graph):
        if v not in state:
            found = visit(v)
            if found:
                return found
    return None


def test_reads_the_package():
    graph = import_graph()
    assert len(graph) > 50 and "predyn.predict.catalogue" in graph
    # the catalogue imports every term module; none of them imports it back
    assert {"predyn.predict.terms", "predyn.predict.gait_terms"} <= graph["predyn.predict.catalogue"]
    assert "predyn.predict.catalogue" not in graph["predyn.predict.gait_terms"]


def test_no_import_cycle():
    cycle = find_cycle(import_graph(), skip=KNOWN)
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_known_exceptions_are_still_needed():
    """An exception whose arrow is gone must leave KNOWN (so none hides a new circle)."""
    graph = import_graph()
    gone = [(a, b) for a, b in KNOWN if b not in graph.get(a, ())]
    assert gone == [], f"these arrows are gone: remove them from KNOWN in {Path(__file__).name}: {gone}"


def test_detects_a_cycle(tmp_path):
    pkg = tmp_path / "predyn"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from predyn.sub import b\n")
    (pkg / "sub" / "b.py").write_text("def f():\n    from ..c import x\n")
    (pkg / "c.py").write_text("import predyn.a\nx = 1\n")
    cycle = find_cycle(import_graph(tmp_path))
    assert cycle is not None and set(cycle) == {"predyn.a", "predyn.sub.b", "predyn.c"}
