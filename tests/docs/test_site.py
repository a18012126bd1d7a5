"""The documentation site's sources hold together (the build itself is CI's step: ``python docs/build.py``).

Every public name of ``pneuseat`` has a place in the API reference, every page of docs/ is reachable from the
landing page's table of contents, the getting-started page gives the README's quick start as it is, and every
example opens with the title the gallery needs.
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest

import pneuseat

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"


def _api_names(text: str) -> list[str]:
    """The names docs/api.rst documents: the entries of its autosummary tables and its ``.. data::`` directives."""
    names = re.findall(r"^\.\. data:: (\S+)$", text, re.MULTILINE)
    for body in re.findall(r"^\.\. autosummary::\n((?:[ \t]+.*\n|\n)*)", text, re.MULTILINE):
        names += [ln.strip() for ln in body.splitlines() if ln.strip() and not ln.strip().startswith(":")]
    return names


def _toctree_entries(text: str) -> list[str]:
    """The documents listed by the MyST toctrees of a Markdown page (options and blank lines left out)."""
    entries = []
    for body in re.findall(r"^```\{toctree\}\n(.*?)^```", text, re.MULTILINE | re.DOTALL):
        entries += [ln.strip() for ln in body.splitlines() if ln.strip() and not ln.startswith(":")]
    return entries


def test_api_parsing_finds_both_forms():
    text = ".. autosummary::\n   :toctree: g\n\n   simulate\n   Result\n\nText\n\n.. data:: SIGNALS\n\n   About.\n"
    assert sorted(_api_names(text)) == ["Result", "SIGNALS", "simulate"]


def test_every_public_name_is_in_the_api_reference_once():
    names = _api_names((DOCS / "api.rst").read_text(encoding="utf-8"))
    duplicates = sorted({n for n in names if names.count(n) > 1})
    assert not duplicates, f"docs/api.rst lists these names more than once: {duplicates}"
    missing = sorted(set(pneuseat.__all__) - set(names))
    assert not missing, f"docs/api.rst does not document these names of pneuseat.__all__: {missing}"
    extra = sorted(set(names) - set(pneuseat.__all__))
    assert not extra, f"docs/api.rst documents names that are not in pneuseat.__all__: {extra}"


def _reachable(root: str = "index") -> set[str]:
    """The documents reachable from ``root`` through the toctrees of the Markdown pages."""
    seen, todo = set(), [root]
    while todo:
        doc = todo.pop()
        if doc in seen:
            continue
        seen.add(doc)
        page = DOCS / f"{doc}.md"
        if page.exists():
            todo += _toctree_entries(page.read_text(encoding="utf-8"))
    return seen


def test_every_page_is_in_the_table_of_contents():
    reachable = _reachable()
    pages = sorted(p.stem for p in DOCS.glob("*.md")) + ["api"]
    missing = [p for p in pages if p not in reachable]
    assert not missing, f"pages that no toctree reaches from docs/index.md (the site would not show them): {missing}"
    assert "auto_examples/index" in reachable, "the gallery is not in the table of contents"


def test_getting_started_gives_the_readme_quick_start_verbatim():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    quick = readme.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    commands = re.findall(r"```bash\n(.*?)\n```", quick, re.DOTALL)
    assert len(commands) == 2, "the README's quick start is two commands"
    page = (DOCS / "getting-started.md").read_text(encoding="utf-8")
    for cmd in commands:
        assert f"```bash\n{cmd}\n```" in page, f"docs/getting-started.md does not give the README's {cmd!r}"


def test_getting_started_python_version_is_the_package_requirement():
    requires = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]["requires-python"]
    version = re.fullmatch(r">=\s*(\d+\.\d+)", requires)
    assert version, f"requires-python {requires!r} is not of the form >=X.Y"
    assert f"Python {version[1]} or newer" in (DOCS / "getting-started.md").read_text(encoding="utf-8")


def test_getting_started_python_blocks_compile():
    page = (DOCS / "getting-started.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", page, re.DOTALL)
    assert blocks
    for i, code in enumerate(blocks):
        compile(code, f"getting-started.md, python block {i + 1}", "exec")


@pytest.mark.parametrize("path", sorted((ROOT / "examples").glob("*.py")), ids=lambda p: p.stem)
def test_example_opens_with_a_gallery_title(path):
    """sphinx-gallery takes an example's title from its docstring's first two lines: the title, then "=" under
    all of it (a shorter underline is a docutils warning, which fails the build)."""
    text = path.read_text(encoding="utf-8")
    assert text.startswith('"""'), f"{path.name} does not start with its docstring"
    title, underline = text[3:].split("\n")[:2]
    assert title.strip() and underline == "=" * len(title), (
        f'{path.name}: the docstring must open with a title line and a line of "=" of its length'
    )
