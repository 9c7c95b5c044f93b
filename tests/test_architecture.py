"""The package's layout: stages in one direction, public faces between them, no import cycles.

Data flows down :data:`LAYERS`: a package may import the packages listed before it, never
one after it (the viewer and the command line are unreachable from the core); across
packages only the public face (``review_app.<package>``, names in its ``__all__``) is used.
"""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

MAX_LINES = 650
PACKAGE = Path(__file__).resolve().parent.parent / "review_app"

#: Today's violations, left from the flat layout (issue 13). Fix one, remove its entry; never add one.
KNOWN_LARGE: set[str] = set()
KNOWN_REACHES: set[str] = set()
KNOWN_CYCLES: set[str] = set()
KNOWN_UPWARD: set[str] = set()

#: The stages, lowest first. Top-level modules (errors, paths, clock, ...) are the foundation.
LAYERS = (
    "robot",
    "world",
    "episode",
    "importers",
    "simulate",
    "memory",
    "narrate",
    "spatial",
    "ask",
    "voice",
    "share",
    "viewer",
    "cli",
)


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _imports(name: str, path: Path) -> list[tuple[str, list[str], int]]:
    """(imported module, imported names, line) for every review_app import, relative ones resolved."""
    tree = ast.parse(path.read_text(), str(path))
    is_pkg = path.name == "__init__.py"
    base = name.split(".") if is_pkg else name.split(".")[:-1]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("review_app"):
                    found.append((alias.name, [], node.lineno))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                up = base[: len(base) - (node.level - 1)]
                module = ".".join(up + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            if module.startswith("review_app"):
                names = [a.name for a in node.names]
                # `from review_app.pkg import submodule` imports a module
                subs = [n for n in names if f"{module}.{n}" in MODULES]
                for n in subs:
                    found.append((f"{module}.{n}", [], node.lineno))
                rest = [n for n in names if n not in subs]
                if rest or not subs:
                    found.append((module, rest, node.lineno))
    return found


def _package(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in LAYERS else None


def _rank(module: str) -> int:
    pkg = _package(module)
    return -1 if pkg is None else LAYERS.index(pkg)


def test_every_stage_is_a_package_with_a_public_face():
    for name in LAYERS:
        init = PACKAGE / name / "__init__.py"
        assert init.is_file(), f"review_app/{name}/ has no __init__.py"
        module = importlib.import_module(f"review_app.{name}")
        assert getattr(module, "__all__", None), f"review_app.{name} declares no __all__"


def test_data_flows_one_way_down_the_stages():
    upward = []
    for name, path in MODULES.items():
        for target, _, _line in _imports(name, path):
            if _rank(target) > _rank(name) and _package(target) != _package(name):
                upward.append(f"{path.relative_to(PACKAGE.parent)} imports {target}")
    _check_known("imports against the flow of the stages", set(upward), KNOWN_UPWARD)


def test_across_packages_only_the_public_face_is_used():
    reaches = []
    for name, path in MODULES.items():
        own = _package(name)
        for target, names, _line in _imports(name, path):
            pkg = _package(target)
            where = f"{path.relative_to(PACKAGE.parent)}"
            private = [n for n in names if n.startswith("_")]
            if private or any(part.startswith("_") and part != "__init__" for part in target.split(".")):
                if pkg != own or pkg is None:
                    reaches.append(f"{where} imports private {target} {private}")
                continue
            if pkg is None or pkg == own:
                continue
            if target != f"review_app.{pkg}":
                reaches.append(f"{where} imports {target} (use review_app.{pkg})")
                continue
            face = importlib.import_module(target)
            missing = [n for n in names if n not in face.__all__]
            if missing:
                reaches.append(f"{where} imports {missing} that review_app.{pkg}.__all__ does not list")
    _check_known("reaches past a package's public face", set(reaches), KNOWN_REACHES)


def test_no_import_cycles():
    graph = {
        name: {t for t, _, _ in _imports(name, path) if t in MODULES and t != name}
        for name, path in MODULES.items()
    }
    # A package's __init__ importing its own modules is its face, not a cycle.
    for name in graph:
        graph[name] = {t for t in graph[name] if not name.startswith(t + ".")}
    state: dict[str, int] = {}
    stack: list[str] = []
    cycles = []

    def visit(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                cycles.append(" -> ".join(stack[stack.index(nxt) :] + [nxt]))
            elif nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node)
    _check_known("import cycles", set(cycles), KNOWN_CYCLES)


def test_no_module_is_a_grab_bag():
    large = {
        str(path.relative_to(PACKAGE.parent))
        for path in MODULES.values()
        if path.read_text().count("\n") > MAX_LINES
    }
    _check_known(f"modules over {MAX_LINES} lines (split them by concept)", large, KNOWN_LARGE)


def _check_known(what: str, found: set[str], known: set[str]) -> None:
    new, stale = sorted(found - known), sorted(known - found)
    assert not new, f"{what}:\n" + "\n".join(new)
    assert not stale, "fixed, so remove from the test's KNOWN_ list:\n" + "\n".join(stale)
