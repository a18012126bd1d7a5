"""The bad options of ``pneuseat app`` as rows of docs/errors.md: :func:`rows` is given the row type and helpers of
``errors_rows.py``, which appends what it returns to its ROWS. Each is refused before the server starts (a row
that started it would never end). The bounds of one request to the running server (frequencies, SEAT duration,
controllers, upload size, an upload's base) answer HTTP 400 with the same kind of line: tests/app/test_server.py
holds them, docs/app.md lists them."""

from __future__ import annotations

APP = ("app", "--no-browser", "--port", "0")


def rows(Row, plus, C) -> list:
    def _app(what, extra, needle, files=None):
        return Row(C, f"app: {what}", plus(APP, *extra), needle, files or {}, out=None)

    return [
        _app("a port above 65535", ("--port", "70000"), "--port"),
        _app("a negative port", ("--port", "-1"), "--port"),
        _app("an empty host", ("--host", ""), "--host"),
        _app("an unknown parameter set", ("--params", "nosuch"), "nosuch"),
        _app(
            "a parameter file with a bad value",
            ("--params", "bad.toml"),
            "seat.mass",
            {"bad.toml": "[seat]\nmass = -3.0\n"},
        ),
    ]
