"""Build the documentation site into docs/_build/html (every warning is an error).

    python docs/build.py                 # everything: the web app's screenshot, the gallery's runs, the site
    python docs/build.py --no-gallery    # quick: the gallery's pages without running the examples

Steps: the pages listed in the toctrees of docs/*.md must exist; ``docs/screenshot_app.py`` (when it exists)
writes ``docs/_generated/app.png``; then ``sphinx-build -W --keep-going -E -b html docs docs/_build/html``, which
fails on any warning: a broken link or cross-reference, a public name or public method without a docstring
(numpydoc's GL08), a docstring whose markup breaks, an example that fails. Exit code: 0 when the site is built,
1 otherwise. Outputs (not committed): docs/_build/, docs/_generated/, docs/auto_examples/, docs/api/generated/.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
_TOCTREE = re.compile(r"```\{toctree\}\n(.*?)```", re.DOTALL)


def toctree_entries(page: Path) -> list[str]:
    """The documents the MyST toctrees of ``page`` list (options and blank lines left out)."""
    entries = []
    for body in _TOCTREE.findall(page.read_text(encoding="utf-8")):
        entries += [line.strip() for line in body.splitlines() if line.strip() and not line.startswith(":")]
    return entries


def missing_pages(docs: Path = DOCS) -> list[tuple[str, str]]:
    """(page, entry) for each toctree entry of a docs/*.md page with no source file (the generated gallery
    excepted)."""
    return [
        (page.name, e)
        for page in sorted(docs.glob("*.md"))
        for e in toctree_entries(page)
        if not e.startswith("auto_examples/") and not any((docs / f"{e}{ext}").exists() for ext in (".md", ".rst"))
    ]


def main(argv: list[str] | None = None) -> int:
    """Run the steps; return the exit code."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--no-gallery", action="store_true", help="do not run the examples (quick local builds)")
    parser.add_argument("--out", default=str(DOCS / "_build" / "html"), help="output folder (docs/_build/html)")
    args = parser.parse_args(argv)

    missing = missing_pages()
    if missing:
        for page, e in missing:
            print(f"error: docs/{page} lists the page {e!r}, but docs/{e}.md does not exist", file=sys.stderr)
        return 1

    start = time.perf_counter()
    screenshot = DOCS / "screenshot_app.py"
    if screenshot.exists():
        out = DOCS / "_generated" / "app.png"
        out.parent.mkdir(parents=True, exist_ok=True)
        print(f"+ python docs/screenshot_app.py {out.relative_to(ROOT)}", flush=True)
        if subprocess.run([sys.executable, str(screenshot), str(out)], cwd=ROOT).returncode != 0:
            print("error: docs/screenshot_app.py failed", file=sys.stderr)
            return 1

    env = dict(os.environ, PNEUSEAT_DOCS_PLOT_GALLERY="0" if args.no_gallery else "1")
    # -E: a fresh environment every time, so that a page whose warning failed the last build is read (and fails)
    # again; the gallery keeps its own cache (an example runs again only when its file changed)
    cmd = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-E", "-b", "html", str(DOCS), args.out]
    print("+ sphinx-build -W --keep-going -E -b html docs", os.path.relpath(args.out, ROOT), flush=True)
    code = subprocess.run(cmd, cwd=ROOT, env=env).returncode
    print(f"docs/build.py: {'built' if code == 0 else 'FAILED'} in {time.perf_counter() - start:.0f} s", flush=True)
    if code == 0:
        print(f"open {Path(args.out, 'index.html').resolve().as_uri()}")
    return 0 if code == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
