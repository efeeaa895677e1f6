"""The layout is the architecture: lower layers never import higher ones, and no cycles."""

import ast
from pathlib import Path

import frameplan

PACKAGE = Path(frameplan.__file__).parent
#: Higher number = higher layer. A module may import only its own layer or lower ones.
LAYERS = {"errors": 0, "paths": 0, "types": 0, "registry": 0,
          "knowledge": 1, "nlp": 2, "planning": 3, "eval": 4,
          "api": 5, "cli": 6, "server": 6, "__init__": 0, "__main__": 6}


def _layer(module: str) -> int:
    return LAYERS[module.split(".")[1] if "." in module else "__init__"]


def _imports() -> dict[str, set[str]]:
    graph: dict[str, set[str]] = {}
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        module = ".".join(rel.parts).removesuffix(".__init__")
        targets = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                targets.add(node.module)
            elif isinstance(node, ast.Import):
                targets.update(alias.name for alias in node.names)
        graph[module] = {t for t in targets if t == "frameplan" or t.startswith("frameplan.")}
    return graph


def test_lower_layers_never_import_higher_ones():
    bad = [(m, t) for m, ts in _imports().items() for t in ts
           if t != "frameplan" and _layer(t) > _layer(m)]
    assert bad == []


def test_no_import_cycles_between_modules():
    graph = _imports()
    state: dict[str, int] = {}

    def visit(node: str, stack: list[str]) -> None:
        state[node] = 1
        for nxt in graph.get(node, ()):
            if nxt not in graph or nxt == node:
                continue
            assert state.get(nxt) != 1, f"import cycle: {' -> '.join([*stack, node, nxt])}"
            if nxt not in state:
                visit(nxt, [*stack, node])
        state[node] = 2

    for module in graph:
        if module not in state:
            visit(module, [])
