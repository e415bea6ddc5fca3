"""The README's Python example, as printed: every name it uses is imported or assigned in it (it
used networkx without importing it). Checked by reading it, not running it: the runs take seconds."""
import ast
import builtins
import textwrap
from pathlib import Path

README = Path(__file__).resolve().parents[2] / "README.md"


def readme_python_example() -> str:
    lines = README.read_text().splitlines()
    start = lines.index("    import vipro, numpy as np, networkx")
    block = []
    for line in lines[start:]:
        if not line.startswith("    "):
            break
        block.append(line)
    return textwrap.dedent("\n".join(block))


def test_the_readme_python_example_names_only_what_it_imports_or_assigns():
    tree = ast.parse(readme_python_example())
    defined = set(dir(builtins))
    for node in ast.walk(tree):
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            defined |= {(a.asname or a.name).split(".")[0] for a in node.names}
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            defined.add(node.id)
        elif isinstance(node, ast.arg):
            defined.add(node.arg)
    used = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)}
    assert used - defined == set()
    assert "networkx" in used and "vipro" in used  # the block read is the example
