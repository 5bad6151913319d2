"""The house's floors (docs/index.md): each part of khepmj imports only the parts below it, and
no two modules import each other, at module level or inside a function."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "khepmj"
# lowest first; a part may import itself and any part before it. __init__ and __main__ (the face) may
# import anything: they are above every floor.
FLOORS = ("errors", "files", "fitness", "resources", "progress", "world", "config", "sim", "backends", "evolution",
          "viz", "envs", "study", "rl", "explain", "cli")


def modules() -> dict[str, Path]:
    return {".".join(p.relative_to(PACKAGE.parent).with_suffix("").parts): p for p in PACKAGE.rglob("*.py")}


def imports(path: Path, name: str) -> set[str]:
    """The khepmj modules `path` imports, anywhere in it (relative imports made absolute)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("khepmj")}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = name.split(".")[:-node.level] if not path.name == "__init__.py" else \
                    name.split(".")[:len(name.split(".")) - node.level + 1]
                base = ".".join(parent + ([base] if base else []))
            if base.startswith("khepmj"):
                found.add(base)
                found |= {f"{base}.{a.name}" for a in node.names}  # `from khepmj.sim import tree`
    known = modules()
    return {m for m in found if m in known or m.removesuffix(".__init__") in known or f"{m}.__init__" in known}


def floor(module: str) -> int | None:
    parts = module.split(".")
    if len(parts) < 2 or parts[1] in ("__init__", "__main__"):
        return None
    return FLOORS.index(parts[1])


def test_every_part_has_its_floor():
    parts = {name.split(".")[1] for name in modules() if name.count(".") >= 1} - {"__init__", "__main__"}
    assert parts <= set(FLOORS), f"parts without a floor in FLOORS: {sorted(parts - set(FLOORS))}"


def test_a_part_imports_only_the_parts_below_it():
    wrong = []
    for name, path in modules().items():
        mine = floor(name)
        if mine is None:
            continue
        for dep in imports(path, name):
            theirs = floor(dep)
            if theirs is not None and theirs > mine:
                wrong.append(f"{name} imports {dep} ({FLOORS[theirs]} is above {FLOORS[mine]})")
    assert not wrong, "\n".join(wrong)


def test_no_import_circles():
    mods = modules()
    graph = {name: {d.removesuffix(".__init__") for d in imports(p, name)} - {name} for name, p in mods.items()
             if not name.endswith(("__init__", "__main__"))}
    circles = []

    def visit(node, stack, seen):
        for dep in graph.get(node, ()):
            if dep in stack:
                circles.append(" -> ".join(stack[stack.index(dep):] + [dep]))
            elif dep not in seen:
                seen.add(dep)
                visit(dep, stack + [dep], seen)

    for start in graph:
        visit(start, [start], {start})
    assert not circles, "import circles:\n" + "\n".join(sorted(set(circles))[:10])


def test_the_checker_sees_a_violation(tmp_path):
    """The rule can fail: an evolution module importing the study is caught."""
    bad = tmp_path / "x.py"
    bad.write_text("def f():\n    from khepmj.study.report import write_report\n")
    deps = imports(bad, "khepmj.evolution.x")
    assert "khepmj.study.report" in deps and floor("khepmj.study.report") > floor("khepmj.evolution.x")
