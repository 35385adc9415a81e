"""The parts of ARCHITECTURE.md: every import of cmaplib runs to its own part or to one its row may import; no cycle."""

import ast
import json
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "cmaplib"


def _parts() -> tuple[dict[str, str], dict[str, set[str]]]:
    """ARCHITECTURE.md's table of parts: module or subpackage -> part, and part -> the parts it may import."""
    where, may = {}, {}
    for line in (ROOT / "ARCHITECTURE.md").read_text().splitlines():
        match = re.match(r"\| \*\*(\w+)\*\* \| ([^|]+) \| [^|]+ \| ([^|]+) \|$", line)
        if match:
            part = match.group(1)
            for name in re.findall(r"`([^`]+)`", match.group(2)):
                where[name.rstrip("/").replace("/", ".")] = part
            may[part] = set(re.findall(r"\w+", match.group(3))) - {"nothing"}
    return where, may


def _modules() -> dict[str, Path]:
    """Every module of the package by its dotted name below ``cmaplib`` (a package by its own name)."""
    found = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1] or ("__init__",)
        found[".".join(parts)] = path
    return found


def _part_of(module: str, where: dict[str, str]) -> str | None:
    name = module
    while name not in where and "." in name:
        name = name.rsplit(".", 1)[0]  # sim.explore.phases -> sim.explore -> sim
    return where.get(name)


def _imports(module: str, path: Path, modules: dict[str, Path]) -> list[str]:
    """The cmaplib modules ``module`` imports, anywhere in it (relative and absolute, in functions too)."""
    package = module.split(".") if path.name == "__init__.py" and module != "__init__" else module.split(".")[:-1]
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            elif node.module and (node.module == "cmaplib" or node.module.startswith("cmaplib.")):
                target = node.module.removeprefix("cmaplib").lstrip(".")
            else:
                continue
            for alias in node.names:  # a name that is a module is that module; else the module it comes from
                name = ".".join(filter(None, [target, alias.name]))
                found.append(name if name in modules else (target or "__init__"))
        elif isinstance(node, ast.Import):
            found.extend(a.name.removeprefix("cmaplib.") for a in node.names if a.name.startswith("cmaplib."))
    return [name for name in found if name != module]


def _graph() -> dict[str, set[str]]:
    modules = _modules()
    return {module: {t for t in _imports(module, path, modules) if t in modules} for module, path in modules.items()}


def test_every_module_has_a_part():
    where, may = _parts()
    assert set(may) >= {"foundation", "method", "formats", "sim", "evaluation", "replication", "interface"}
    missing = [module for module in _modules() if _part_of(module, where) is None]
    assert not missing, f"not placed in ARCHITECTURE.md: {missing}"


def test_every_import_runs_to_its_own_part_or_one_it_may_import():
    where, may = _parts()
    upward = []
    for module, targets in _graph().items():
        here = _part_of(module, where)
        for target in targets:
            there = _part_of(target, where)
            if there != here and there not in may[here]:
                upward.append(f"{module} ({here}) imports {target} ({there}); {here} may import {sorted(may[here])}")
    assert not upward, "\n".join(upward)


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The import cycles of ``graph``: one path round each strongly connected part of more than one module."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(node):  # Tarjan's strongly connected components
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for other in sorted(graph[node]):
            if other not in index:
                visit(other)
                low[node] = min(low[node], low[other])
            elif other in on_stack:
                low[node] = min(low[node], index[other])
        if low[node] == index[node]:
            component = []
            while True:
                other = stack.pop()
                on_stack.discard(other)
                component.append(other)
                if other == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return found


def test_no_import_cycle():
    assert not _cycles(_graph())


def test_the_checks_see_what_they_must():
    # a check of the checkers: relative imports two levels up, imports inside functions, the table's rows, a cycle
    modules = _modules()
    assert "method.identify" in _imports("sim.explore.explorer", modules["sim.explore.explorer"], modules)
    assert "sim.car" in _imports("evaluation.quality3d", modules["evaluation.quality3d"], modules)
    study = "replication.planning_study"
    assert "method.model" in _imports(study, modules[study], modules)  # (in a def)
    assert "method.primitives.kernels" in _imports("method.primitives.arc", modules["method.primitives.arc"], modules)
    where, may = _parts()
    assert _part_of("sim.explore.phases", where) == "sim" and _part_of("errors", where) == "foundation"
    assert may["foundation"] == set() and "replication" not in may["evaluation"]
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_module_is_over_600_lines():
    long = {module: n for module, path in _modules().items() if (n := len(path.read_text().splitlines())) > 600}
    assert not long


def _notebook_code(path: Path) -> list[str]:
    return ["".join(cell["source"]) for cell in json.loads(path.read_text())["cells"] if cell["cell_type"] == "code"]


def test_notebooks_call_the_library_they_neither_define_functions_nor_draw_by_hand():
    # a figure cell is one call into cmaplib.replication.plotting; a rule is one call into the library
    found = []
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for cell in _notebook_code(path):
            tree = ast.parse("\n".join(line for line in cell.splitlines() if not line.lstrip().startswith(("%", "!"))))
            for node in ast.walk(tree):
                if isinstance(node, (ast.FunctionDef, ast.ClassDef, ast.Lambda)):
                    found.append(f"{path.name}: defines {getattr(node, 'name', 'a lambda')}")
                elif isinstance(node, (ast.Import, ast.ImportFrom)):
                    names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module or ""]
                    found.extend(f"{path.name}: imports {n}" for n in names if n.split(".")[0] == "matplotlib")
    assert not found, "\n".join(found)


def test_the_studies_are_read_by_the_report_and_never_read_it():
    # (each study in one module: the report, the docs tables and make reproduce iterate over them, one way)
    modules = _modules()
    studies = [name for name in modules if name.startswith("replication.studies")]
    assert len(studies) >= 15
    for name in studies:
        assert not {"replication.report", "replication.reproduce", "replication.doc_tables"} & set(
            _imports(name, modules[name], modules)), name
    for reader in ("replication.report", "replication.reproduce", "replication.doc_tables"):
        assert "replication.studies" in _imports(reader, modules[reader], modules), reader
