"""docs/python.md: its worked example runs and writes what the vorotet program writes, and its
table of functions gives the module's keyword defaults."""
import ast
import contextlib
import io
import os
import re

import pytest

import vorotet
from conftest import DATA, DOCS

DOC = (DOCS / "python.md").read_text()


def example():
    marker = "<!-- example: run by python/tests/test_docs.py -->\n```python\n"
    assert marker in DOC, "the worked example's marker is missing from docs/python.md"
    start = DOC.index(marker) + len(marker)
    return DOC[start : DOC.index("```\n", start)]


def test_the_worked_example_runs_and_writes_the_cli_bytes(cli, tmp_path):
    os.symlink(DATA, tmp_path / "data")  # the example runs from the repository root
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        with contextlib.redirect_stdout(out):
            exec(compile(example(), "docs/python.md", "exec"), {})
    finally:
        os.chdir(cwd)
    assert re.match(r"l_bracket: offset at 0\.1077 \(L = 5\.385\): \d+ triangles", out.getvalue())
    cli("offset", DATA / "l_bracket.off", "--distance", "2%", "-o", tmp_path / "cli.off")
    assert (tmp_path / "l_bracket_offset.off").read_bytes() == (tmp_path / "cli.off").read_bytes()


def keyword_defaults(text):
    """{name: value} of the `name=value` items of a signature text."""
    out = {}
    for item in re.findall(r"(\w+)\s*(?::\s*[\w.]+)?\s*=\s*([^,()]+|\([^)]*\))", text):
        out[item[0]] = ast.literal_eval(item[1].strip())
    return out


@pytest.mark.parametrize("name", ["load", "info", "nearest", "distance_field", "offset",
                                  "voronoi", "equidistant"])
def test_the_table_gives_the_module_defaults(name):
    row = re.search(r"^\| `" + name + r"\((.*?)\)`", DOC, re.M)
    assert row, name
    documented = keyword_defaults(row.group(1))
    lines = getattr(vorotet, name).__doc__.split("\n")  # "1. name(...)" when overloaded
    first = next(l for l in lines if re.match(r"(1\. )?" + name + r"\((?!\*args)", l))
    actual = keyword_defaults(first)
    assert documented and documented.items() <= actual.items(), (documented, actual)
