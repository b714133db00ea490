"""The package's layers import one way, and no module imports itself round a circle.

The layers are those of docs/architecture.md: core -> models -> link -> sims -> service ->
tools -> cli. A module may import from its own package, from any package of an earlier
layer, and, inside a layer, only along the few edges declared in :data:`WITHIN_LAYER`. Every
``import`` statement counts, also those inside functions and under ``TYPE_CHECKING``: a
deferred import still makes the lower layer depend on the upper one.

The walk reads the source with :mod:`ast` (nothing is imported), so the test also sees
modules that need optional extras.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import seacue

ROOT = Path(seacue.__file__).parent

#: Package (the first component under ``seacue``; a top-level module is its own name) -> layer.
LAYERS: dict[str, int] = {
    **dict.fromkeys(
        [
            "__init__",
            "_moved",
            "arrays",
            "compiled",
            "config",
            "errors",
            "filters",
            "frames",
            "motion",
            "wire",
        ],
        0,
    ),
    **dict.fromkeys(["ship", "vestibular", "cueing", "platform"], 1),
    "link": 2,
    **dict.fromkeys(["rigsim", "imu"], 3),
    "service": 4,
    "tools": 5,
    **dict.fromkeys(["cli", "__main__"], 6),
}
LAYER_NAMES = ("core", "models", "link", "sims", "service", "tools", "face")

#: Edges allowed between packages of one layer (importer -> imported); all others are not.
WITHIN_LAYER: set[tuple[str, str]] = {
    ("cueing", "vestibular"),  # an optimal or MPC washout builds on the perception models
}
#: Modules allowed one more package of their layer: the MPC washout constrains the actuator
#: lengths through the rig's inverse kinematics; the other washouts know nothing of the rig.
WITHIN_LAYER_MODULES: set[tuple[str, str]] = {("seacue.cueing.mpc", "platform")}


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(ROOT.rglob("*.py")):
        parts = ["seacue", *path.relative_to(ROOT).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _package(module: str) -> str:
    parts = module.split(".")
    if len(parts) == 1:
        return "__init__"
    return parts[1]


def _imports(module: str, path: Path) -> list[tuple[int, str]]:
    """(line, imported seacue module) for every import statement in ``path``."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    is_pkg = path.name == "__init__.py"
    found: list[tuple[int, str]] = []
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = module.split(".") if is_pkg else module.split(".")[:-1]
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            names = [target] + [f"{target}.{a.name}" for a in node.names]
        for name in names:
            if name in MODULES and name != module:
                found.append((node.lineno, name))
    return found


GRAPH = {m: _imports(m, p) for m, p in MODULES.items()}


def test_every_package_has_a_layer() -> None:
    missing = sorted({_package(m) for m in MODULES} - set(LAYERS))
    assert not missing, f"packages without a layer in tests/test_layers.py: {missing}"


def _allowed(src: str, dst: str) -> bool:
    a, b = _package(src), _package(dst)
    if a == b:
        return True
    la, lb = LAYERS[a], LAYERS[b]
    if la == lb and la in (0, len(LAYER_NAMES) - 1):
        return True  # the core modules build on one another (cycles are checked apart)
    if la == lb and (src, b) in WITHIN_LAYER_MODULES:
        return True
    return lb < la or (la == lb and (a, b) in WITHIN_LAYER)


def test_imports_follow_the_layers() -> None:
    wrong = [
        f"{MODULES[m].relative_to(ROOT.parent)}:{line} imports {dst} "
        f"({LAYER_NAMES[LAYERS[_package(m)]]} -> {LAYER_NAMES[LAYERS[_package(dst)]]})"
        for m, deps in GRAPH.items()
        for line, dst in deps
        if not _allowed(m, dst)
    ]
    assert not wrong, "imports against the layer order:\n" + "\n".join(sorted(wrong))


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one member (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_import_cycles() -> None:
    cycles = _cycles({m: {d for _, d in deps} for m, deps in GRAPH.items()})
    assert not cycles, "modules that import each other round a circle: " + "; ".join(
        " <-> ".join(c) for c in cycles
    )


@pytest.mark.parametrize(
    ("graph", "expected"),
    [
        ({"a": {"b"}, "b": {"a"}, "c": set()}, [["a", "b"]]),
        ({"a": {"b"}, "b": {"c"}, "c": {"a"}}, [["a", "b", "c"]]),
        ({"a": {"b"}, "b": set()}, []),
    ],
)
def test_cycle_finder_finds_cycles(graph: dict[str, set[str]], expected: list[list[str]]) -> None:
    # The cycle check is only as good as its finder: it must see a two- and a three-module
    # circle and nothing in a tree.
    assert _cycles(graph) == expected


def test_layer_rule_rejects_an_upward_import() -> None:
    # A model importing the service, and a washout importing the mechanism, are both refused.
    assert not _allowed("seacue.cueing.classical", "seacue.service.runner")
    assert not _allowed("seacue.cueing.classical", "seacue.platform.kinematics")
    assert _allowed("seacue.service.runner", "seacue.cueing.classical")
    assert _allowed("seacue.cueing.classical", "seacue.vestibular.models")
    assert _allowed("seacue.cueing.mpc", "seacue.platform.kinematics")
    assert not _allowed("seacue.vestibular.models", "seacue.cueing.classical")
    assert not _allowed("seacue.imu.readers", "seacue.rigsim.native")
