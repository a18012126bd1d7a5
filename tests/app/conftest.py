"""The design page's server for the tests: in-process on a free port (server-side tests), or ``python -m pneuseat app
--no-browser --port 0`` in a subprocess (browser tests), and headless Chromium through Playwright."""

from __future__ import annotations

import os
import shutil
import threading

import pytest
from app_helpers import start_app

from pneuseat.app.server import App, make_server


@pytest.fixture(scope="module")
def live():
    """An in-process server on a free port of 127.0.0.1: yields (base URL, App)."""
    app = App()
    server = make_server(app, "127.0.0.1", 0)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}", app
    server.shutdown()
    server.server_close()


@pytest.fixture(scope="module")
def app_url():
    """``python -m pneuseat app --no-browser --port 0`` in a subprocess: yields the URL it prints."""
    proc, url, line = start_app()
    if url is None:
        proc.kill()
        pytest.fail(f"pneuseat app printed no URL: {line!r}")
    yield url
    proc.terminate()
    proc.wait(timeout=10)


@pytest.fixture(scope="module")
def browser():
    """Headless Chromium (the system's); skipped when it or Playwright is missing, unless CI=true."""
    required = os.environ.get("CI") == "true"
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        if required:
            pytest.fail("CI=true: playwright is not installed (pip install playwright)")
        pytest.skip("playwright is not installed (pip install playwright)")
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        if required:
            pytest.fail("CI=true: no chromium on PATH for the browser tests")
        pytest.skip("no chromium on PATH (apt-get install chromium)")
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=exe, headless=True)
        yield b
        b.close()
