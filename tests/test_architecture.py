"""The layers of ARCHITECTURE.md: no import of cmaplib runs from a lower layer to a higher one."""

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "cmaplib"


def _layers() -> dict[str, int]:
    """Module name (``sim.explore``; a package's modules by its name) -> layer, read from ARCHITECTURE.md's table."""
    layers = {}
    for line in (ROOT / "ARCHITECTURE.md").read_text().splitlines():
        match = re.match(r"\| (\d) [^|]+ \| ([^|]+) \|", line)
        if match:
            for name in re.findall(r"`([^`]+)`", match.group(2)):
                if not name.endswith(".ipynb"):
                    layers[name.rstrip("/")] = int(match.group(1))
    return layers


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" and len(parts) > 1 else parts)


def _layer(name: str, layers: dict[str, int]) -> int:
    while name not in layers and "." in name:
        name = name.rsplit(".", 1)[0]  # sim.explore -> sim (the package's layer)
    return layers[name]


def _imports(path: Path) -> list[str]:
    """The cmaplib modules ``path`` imports, anywhere in it (relative and absolute)."""
    package = _module_name(path).split(".")[:-1] if path.name != "__init__.py" else _module_name(path).split(".")
    if path.parent == PACKAGE:
        package = []
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            elif node.module and node.module.startswith("cmaplib"):
                target = node.module.removeprefix("cmaplib").lstrip(".")
            else:
                continue
            names = [target] if node.module or not target == "" else []
            if not node.module:  # from . import a, b: the modules a and b
                names = [".".join(filter(None, [target, alias.name])) for alias in node.names]
            found.extend(n for n in names if n)
        elif isinstance(node, ast.Import):
            found.extend(a.name.removeprefix("cmaplib.") for a in node.names if a.name.startswith("cmaplib."))
    return found


def test_every_module_has_a_layer():
    layers = _layers()
    missing = [_module_name(p) for p in PACKAGE.rglob("*.py") if _layer_or_none(_module_name(p), layers) is None]
    assert not missing, f"not placed in ARCHITECTURE.md: {missing}"


def _layer_or_none(name, layers):
    try:
        return _layer(name, layers)
    except KeyError:
        return None


def test_no_import_runs_upwards():
    layers = _layers()
    upward = []
    for path in PACKAGE.rglob("*.py"):
        here = _module_name(path)
        for target in _imports(path):
            if _layer_or_none(target, layers) is not None and _layer(target, layers) > _layer(here, layers):
                upward.append(f"{here} (layer {_layer(here, layers)}) imports {target} "
                              f"(layer {_layer(target, layers)})")
    assert not upward, "\n".join(upward)


def test_the_import_reader_sees_relative_and_function_level_imports():
    # a check of the checker: sim/explore.py imports the identifier two levels up, quality3d the car
    assert "identify" in _imports(PACKAGE / "sim" / "explore.py")
    assert "sim.car" in _imports(PACKAGE / "quality3d.py")
    assert "model" in _imports(PACKAGE / "verdicts.py")  # inside a function
    assert _layer("sim.explore", _layers()) == 4 and _layer("primitives.kernels", _layers()) == 1
