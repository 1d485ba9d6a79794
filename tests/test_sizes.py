"""linkforge's modules stay small enough to read in one sitting: no module of linkforge/ over 450 lines and no
function (a method and a nested function count alike) over 80 lines, from its `def` to its last line, read with ast."""

from __future__ import annotations

import ast
from pathlib import Path

from tests.conftest import ROOT

PKG = ROOT / "linkforge"
MAX_MODULE_LINES = 450
MAX_FUNCTION_LINES = 80



def oversized(pkg: Path = PKG, root: Path = ROOT) -> dict[str, int]:
    """Every module over MAX_MODULE_LINES and every function over MAX_FUNCTION_LINES under `pkg`, with its length."""
    out = {}
    for path in sorted(pkg.rglob("*.py")):
        rel = path.relative_to(root).as_posix()
        text = path.read_text()
        if (n := len(text.splitlines())) > MAX_MODULE_LINES:
            out[rel] = n
        for node in ast.walk(ast.parse(text, str(path))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                if (n := node.end_lineno - node.lineno + 1) > MAX_FUNCTION_LINES:
                    out[f"{rel}:{node.name}"] = n
    return out


def test_the_walk_finds_a_long_module_and_a_long_nested_function(tmp_path):
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    body = "\n".join(f"            x{i} = {i}" for i in range(MAX_FUNCTION_LINES))
    (pkg / "a.py").write_text(f"class C:\n    def m(self):\n        def inner():\n{body}\n        return inner\n")
    (pkg / "b.py").write_text("x = 1\n" * (MAX_MODULE_LINES + 1))
    (pkg / "ok.py").write_text("def f():\n" + "    y = 1\n" * (MAX_FUNCTION_LINES - 1))
    found = oversized(pkg, tmp_path)
    assert found == {"pkg/a.py:m": MAX_FUNCTION_LINES + 3, "pkg/a.py:inner": MAX_FUNCTION_LINES + 1,
                     "pkg/b.py": MAX_MODULE_LINES + 1}


def test_no_module_over_450_lines_and_no_function_over_80():
    found = oversized()
    assert not found, "too long (split by what each part is about):\n" + "\n".join(
        f"{k}: {n} lines" for k, n in found.items())

