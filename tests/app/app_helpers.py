"""What the design page's tests share besides fixtures (a module of its own: ``from conftest import`` would find
whichever tests/*/conftest.py is first on the path when the whole suite runs)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import urllib.error
import urllib.request
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "src"


def call(url: str, body=None, raw: bytes | None = None, headers: dict | None = None) -> tuple[int, dict | bytes]:
    """GET (body None) or POST JSON; returns (status, decoded JSON or raw bytes)."""
    data = raw if raw is not None else (None if body is None else json.dumps(body).encode())
    hdrs = {"Content-Type": "application/json"} if data is not None else {}
    hdrs.update(headers or {})
    req = urllib.request.Request(url, data=data, headers=hdrs, method="POST" if data is not None else "GET")
    try:
        with urllib.request.urlopen(req, timeout=60) as resp:
            status, payload = resp.status, resp.read()
    except urllib.error.HTTPError as err:
        status, payload = err.code, err.read()
    try:
        return status, json.loads(payload)
    except ValueError:
        return status, payload


def cli_env() -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(SRC) + os.pathsep + env.get("PYTHONPATH", "")
    env.pop("PNEUSEAT_DEBUG", None)
    return env


def start_app() -> tuple[subprocess.Popen, str | None, str]:
    """``python -m pneuseat app --no-browser --port 0`` started: (the process, the URL it printed on its first
    stderr line or None, that line)."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "pneuseat", "app", "--no-browser", "--port", "0"],
        stderr=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        text=True,
        env=cli_env(),
    )
    assert proc.stderr is not None
    line = proc.stderr.readline()
    m = re.search(r"(http://\S+/)", line)
    return proc, (m.group(1) if m else None), line
