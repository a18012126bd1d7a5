"""The screenshot of the design page for docs/app.md: ``python docs/screenshot_app.py OUT.png``.

Starts ``python -m pneuseat app --no-browser --port 0``, loads the page in headless Chromium (Playwright, a test and
docs dependency only; the system's chromium), waits until the figures are drawn and saves the PNG. The docs build
writes it to docs/_generated/app.png (gitignored).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python docs/screenshot_app.py OUT.png", file=sys.stderr)
        return 2
    out = Path(args[0])
    from playwright.sync_api import sync_playwright

    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        print("error: no chromium on PATH (apt-get install chromium)", file=sys.stderr)
        return 1
    proc = subprocess.Popen(
        [sys.executable, "-m", "pneuseat", "app", "--no-browser", "--port", "0"],
        stderr=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        text=True,
    )
    try:
        assert proc.stderr is not None
        line = proc.stderr.readline()
        m = re.search(r"(http://\S+/)", line)
        if not m:
            print(f"error: pneuseat app printed no address: {line!r}", file=sys.stderr)
            return 1
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=exe, headless=True)
            page = browser.new_page(viewport={"width": 1400, "height": 1000}, bypass_csp=True)
            page.goto(m.group(1))
            page.wait_for_function("document.body.dataset.state === 'ready'", timeout=120_000)
            out.parent.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(out), full_page=True)
            browser.close()
    finally:
        proc.terminate()
        proc.wait(timeout=10)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
