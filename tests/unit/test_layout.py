"""The packages' layering: no import cycle among the modules of ``solver`` and
``analysis``, no import hidden inside a function, ``solver`` never imports ``analysis``, and
the generic analysis (``dynamics``, ``response``, ``stability``) never imports the wing.

The imports are read from the source (``ast``), not executed, so a cycle that Python would
resolve by luck of import order still fails here, and so does one hidden inside a function.
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PACKAGES = ("solver", "analysis")

#: The function-level imports allowed, by (module, imported module), each with its reason.
#: Only an optional or heavy dependency, loaded where it is needed so that the commands
#: which never need it do not pay for it, belongs here.
ALLOWED_FUNCTION_IMPORTS = {
    ("analysis.figures.style", "matplotlib"): "heavy: only the commands that draw load it",
    ("analysis.figures.style", "matplotlib.pyplot"): "heavy: only the commands that draw load it",
    ("analysis.figures.basins", "matplotlib.patches"): "heavy: only the commands that draw load it",
    ("analysis.response.summary", "dask"): "optional: only --parallel summaries use it",
}

#: Subpackages of ``analysis`` that are generic: they see a system through the
#: ``analysis.dynamics`` protocols only.
GENERIC = ("analysis.dynamics", "analysis.response", "analysis.stability")
#: What a generic module may import of the project: the protocols' package and its peers,
#: the settings, ``solver.io`` (reading and writing run files), ``solver.hermite`` (the
#: one Hermite section crossing) and ``solver.damping`` (the one fit of a record's slowest
#: modes), pure numerics shared with the solver's early stop, and ``solver.settling`` (what
#: a run stopped early records, which the classification reads).
GENERIC_MAY_IMPORT = GENERIC + ("analysis.settings", "solver.io", "solver.hermite", "solver.damping", "solver.settling")


def _modules() -> dict[str, Path]:
    found = {}
    for package in PACKAGES:
        for path in sorted((REPO / package).rglob("*.py")):
            parts = list(path.relative_to(REPO).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            found[".".join(parts)] = path
    return found


MODULES = _modules()


def _is_package(name: str) -> bool:
    return MODULES[name].name == "__init__.py"


def _resolve(module: str, node: ast.ImportFrom) -> str:
    """The absolute name of ``from <node.module> import ...`` written in ``module``."""
    if not node.level:
        return node.module or ""
    base = module.split(".")
    if not _is_package(module):
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


@functools.cache
def _imports(module: str) -> list[tuple[str, bool, int]]:
    """``(imported module, inside a function, line)`` for every import in ``module``; ``from
    P import name`` counts as importing ``P.name`` where that is a module, else ``P``."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    in_function: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            in_function.update(id(sub) for sub in ast.walk(node) if sub is not node)
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                found.append((alias.name, id(node) in in_function, node.lineno))
        elif isinstance(node, ast.ImportFrom) and not _metadata_only(node):
            source = _resolve(module, node)
            for alias in node.names:
                sub = f"{source}.{alias.name}"
                found.append((sub if sub in MODULES else source, id(node) in in_function, node.lineno))
    return found


def _graph() -> dict[str, set[str]]:
    return {m: {target for target, _, _ in _imports(m) if target in MODULES and target != m} for m in MODULES}


def _metadata_only(node: ast.ImportFrom) -> bool:
    """``from . import __version__``: a package's metadata, set before its ``__init__``
    imports anything, so reading it is no dependency on the package's modules."""
    return all(alias.name.startswith("__") and alias.name.endswith("__") for alias in node.names)


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return components


def test_the_checks_see_the_packages():
    # a glob that found nothing would pass every test below
    assert {"analysis.cli.main", "analysis.wing.stability", "analysis.dynamics.protocols", "solver.coupled"} <= set(MODULES)
    assert "analysis.dynamics.protocols" in _graph()["analysis.response.chaos"]


def test_no_import_cycle():
    assert _cycles(_graph()) == []


def test_the_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_function_level_imports():
    found = {(m, target): line for m in MODULES for target, inside, line in _imports(m) if inside}
    unexpected = sorted(f"{MODULES[m].relative_to(REPO)}:{line} imports {t}" for (m, t), line in found.items()
                        if (m, t) not in ALLOWED_FUNCTION_IMPORTS)
    assert unexpected == [], "imports inside functions (move them to the top; a loop they dodge is a layering bug)"


def test_the_allowed_function_imports_are_commented():
    # the brief: an optional heavy dependency imported lazily says so in a comment
    for (module, target), reason in ALLOWED_FUNCTION_IMPORTS.items():
        assert reason
        lines = MODULES[module].read_text(encoding="utf-8").splitlines()
        hits = [i for target_, inside, i in _imports(module) if inside and target_ == target]
        assert hits, f"{module} no longer imports {target} in a function: drop it from the list"
        for i in hits:
            context = " ".join(lines[max(0, i - 12):i])  # the import's own lines or its function's head
            assert "#" in context, f"{module}:{i}: the lazy import of {target} needs a comment saying why"


def test_solver_never_imports_analysis():
    offending = sorted(f"{m} imports {t}" for m in MODULES if m.startswith("solver")
                       for t, _, _ in _imports(m) if t.split(".")[0] == "analysis")
    assert offending == []


@pytest.mark.parametrize("module", sorted(m for m in MODULES if m.startswith(GENERIC)))
def test_generic_modules_import_only_the_protocols(module):
    project = [t for t, _, _ in _imports(module) if t.split(".")[0] in PACKAGES]
    foreign = [t for t in project if not any(t == g or t.startswith(g + ".") for g in GENERIC_MAY_IMPORT)]
    assert foreign == [], f"{module} (generic) imports {foreign}; the wing's side belongs in analysis.wing"


#: The layers of ``analysis``, lowest first: a module imports only from its own layer or below
#: (``analysis/__init__.py`` lists the same order).
LAYERS = (
    ("analysis.settings", "analysis.dynamics"),
    ("analysis.response", "analysis.stability"),
    ("analysis.wing",),
    ("analysis.paper", "analysis.figures"),
    ("analysis.cli",),
    ("analysis.__main__",),
)


def _layer(module: str) -> int | None:
    for rank, packages in enumerate(LAYERS):
        if any(module == p or module.startswith(p + ".") for p in packages):
            return rank
    return None


@pytest.mark.parametrize("module", sorted(m for m in MODULES if _layer(m) is not None))
def test_analysis_layers_run_one_way(module):
    rank = _layer(module)
    upward = sorted({t for t, _, _ in _imports(module) if (_layer(t) or -1) > rank})
    assert upward == [], f"{module} imports {upward} from a higher layer"
