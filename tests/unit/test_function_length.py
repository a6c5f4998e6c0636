"""No function body in ``solver``, ``analysis`` or ``workflow`` runs past 100 lines (its
docstring aside): a longer one does several things, and each gets its own well-named
function. Read from the source (``ast``), nested functions and methods included.
"""

from __future__ import annotations

import ast
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
FOLDERS = ("solver", "analysis", "workflow")
MAX_BODY_LINES = 100


def body_lines(function: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    """Lines from the first statement after the docstring to the body's last line."""
    body = function.body
    if (len(body) > 1 and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
            and isinstance(body[0].value.value, str)):
        body = body[1:]
    return body[-1].end_lineno - body[0].lineno + 1


def test_body_lines_leaves_out_the_docstring():
    source = 'def f():\n    """Doc\n    string."""\n    a = 1\n\n    return a\n'
    assert body_lines(ast.parse(source).body[0]) == 3


def _long_functions() -> list[str]:
    found = []
    for folder in FOLDERS:
        for path in sorted((REPO / folder).rglob("*.py")):
            name = path.relative_to(REPO).as_posix()
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=name)):
                if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    lines = body_lines(node)
                    if lines > MAX_BODY_LINES:
                        found.append(f"{name}:{node.lineno} {node.name}: {lines} lines")
    return found


def test_no_function_body_runs_past_100_lines():
    found = _long_functions()
    assert not found, f"function bodies over {MAX_BODY_LINES} lines (split them):\n" + "\n".join(found)
