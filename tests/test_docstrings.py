"""Every public function, method and class of flexmech has a numpydoc docstring.

The sources are parsed with ``ast`` (nothing is imported, so no kernel is compiled). A
public name is one that does not start with "_". Each public function, method and class
needs a docstring; a public function or method of two or more arguments (besides
``self``/``cls``) needs a ``Parameters`` section in it as well. Exempt from the
``Parameters`` rule, by construction only: functions nested inside other functions
(helpers, which need a one-line docstring), and ``main`` and ``Parser.error`` of
``cli.py``. The test runs once per source file, so that a failure names its file.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "flexmech"
FILES = sorted(SRC.rglob("*.py"))

#: (file relative to src/flexmech, name) allowed a short docstring without Parameters.
SHORT_DOCSTRING_ALLOWED = {("cli.py", "main"), ("cli.py", "error")}

#: A numpydoc section header: the title, then a line of dashes under it.
PARAMETERS = re.compile(r"^\s*Parameters\s*\n\s*-{3,}\s*$", re.MULTILINE)


def _arguments(node: ast.FunctionDef | ast.AsyncFunctionDef, in_class: bool) -> list[str]:
    """The names of the arguments of ``node``, without ``self``/``cls`` of a method."""
    a = node.args
    names = [x.arg for x in (*a.posonlyargs, *a.args, *a.kwonlyargs)]
    names += [x.arg for x in (a.vararg, a.kwarg) if x is not None]
    if in_class and names and names[0] in ("self", "cls"):
        names = names[1:]
    return names


def offenders(path: Path) -> list[str]:
    """Every public definition of ``path`` that breaks the rules, as 'line: name: why'.

    Parameters
    ----------
    path : Path
        A Python source file.

    Returns
    -------
    list of str
        One line per offender, empty if the file complies.
    """
    relative = path.relative_to(SRC).as_posix()
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = []

    def visit(node: ast.AST, scope: list[str], in_class: bool, nested: bool) -> None:
        """Check the definitions directly under ``node``, then recurse into them."""
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                name = ".".join([*scope, child.name])
                if not child.name.startswith("_"):
                    doc = ast.get_docstring(child)
                    if not doc:
                        found.append(f"{relative}:{child.lineno}: {name}: no docstring")
                    elif (
                        not isinstance(child, ast.ClassDef)
                        and not nested
                        and (relative, child.name) not in SHORT_DOCSTRING_ALLOWED
                        and len(_arguments(child, in_class)) >= 2
                        and not PARAMETERS.search(doc)
                    ):
                        found.append(
                            f"{relative}:{child.lineno}: {name}: "
                            f"{len(_arguments(child, in_class))} arguments, no Parameters section"
                        )
                is_class = isinstance(child, ast.ClassDef)
                visit(child, [*scope, child.name], is_class, nested or not is_class)
            else:
                visit(child, scope, in_class, nested)

    visit(tree, [], False, False)
    return found


@pytest.mark.parametrize("path", FILES, ids=[p.relative_to(SRC).as_posix() for p in FILES])
def test_public_definitions_have_numpydoc_docstrings(path):
    bad = offenders(path)
    assert not bad, "public definitions without a complete docstring:\n" + "\n".join(bad)


def test_the_check_finds_offenders(tmp_path, monkeypatch):
    """The check itself: a missing docstring and a missing Parameters section are found."""
    monkeypatch.setattr(f"{__name__}.SRC", tmp_path)
    source = tmp_path / "example.py"
    source.write_text(
        "def bare(a):\n"
        "    return a\n\n"
        "def two(a, b):\n"
        '    """Summary only."""\n\n'
        "class K:\n"
        '    """A class."""\n\n'
        "    def method(self, a):\n"
        '        """One argument besides self: a summary is enough."""\n\n'
        "    def _private(self):\n"
        "        pass\n\n"
        "def outer(a, b):\n"
        '    """Outer.\n\n    Parameters\n    ----------\n'
        '    a, b : int\n        Numbers.\n    """\n\n'
        "    def helper(x, y):\n"
        '        """A nested helper: one line is enough."""\n\n'
        "    def undocumented():\n"
        "        pass\n"
    )
    assert [line.split(": ", 1)[1] for line in offenders(source)] == [
        "bare: no docstring",
        "two: 2 arguments, no Parameters section",
        "outer.undocumented: no docstring",
    ]
