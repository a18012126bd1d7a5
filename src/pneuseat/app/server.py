"""The design page's local web server (Python's ``http.server``: no dependency beyond the standard library).

It serves the page's three files from the installed package (a fixed whitelist, read with importlib.resources)
and answers four JSON requests: ``GET /api/info`` (the shipped sets, controllers, input classes, limits),
``POST /api/controls`` (the sliders of a set or an upload), ``POST /api/compute`` (:func:`.compute.compute`) and
``POST /api/overlay`` (the changed values as a TOML overlay). A bad request gets HTTP 400 and ``{"error": one line,
"field": what it belongs to}``.

The server is a door: it binds 127.0.0.1 unless told otherwise; reads no file but the page's own (an upload is text
in the request, at most MAX_UPLOAD_BYTES, whose base must be a shipped set); evaluates no user text as code; bounds
the work one request may start (:mod:`.limits`); answers only requests whose Host header names it (a web page
elsewhere cannot reach it through DNS rebinding) and JSON POSTs only (a cross-site form cannot send one without
the browser asking first, which this server never allows).
"""

from __future__ import annotations

import json
import threading
from collections.abc import Mapping
from functools import partial
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from typing import Any

from ..control import STRATEGIES
from ..excitation.spectra import INPUT_CLASSES
from ..jsonio import dumps
from ..params import ParameterSet, shipped_sets
from ..params.io import overlay_toml
from . import limits
from .compute import compute
from .controls import sliders
from .request import RequestError, apply_changes, base_set, parse_request
from .session import Latest

DEFAULT_HOST, DEFAULT_PORT = "127.0.0.1", 8050

#: The only files served: URL path -> (file in the package's static/ folder, content type).
STATIC = {
    "/": ("index.html", "text/html; charset=utf-8"),
    "/index.html": ("index.html", "text/html; charset=utf-8"),
    "/static/app.js": ("app.js", "text/javascript; charset=utf-8"),
    "/static/app.css": ("app.css", "text/css; charset=utf-8"),
}

#: Headers of every answer: no caching, no content sniffing, scripts and styles from this server only.
SECURITY_HEADERS = {
    "Cache-Control": "no-store",
    "X-Content-Type-Options": "nosniff",
    "Content-Security-Policy": "default-src 'self'; img-src 'self' data:; frame-ancestors 'none'",
    "Referrer-Policy": "no-referrer",
}

#: The source of the values the page changed, in the overlay it saves.
OVERLAY_SOURCE = "set on the design page (pneuseat app)"


def static_file(name: str) -> bytes:
    """One of the page's files, from the installed package."""
    return resources.files(__package__).joinpath("static", name).read_bytes()


class App:
    """What one server knows: the sets it offers besides the shipped ones (``--params FILE``), the set the page
    opens with, and the newest request of each page (:class:`.session.Latest`)."""

    def __init__(self, default_set: str = "paper", extra_sets: Mapping[str, ParameterSet] | None = None):
        self.extra_sets = dict(extra_sets or {})
        self.default_set = default_set
        self.latest = Latest()
        # one computation at a time: the sine dwells already use every core (numba's prange), and numba's fallback
        # threading layer (workqueue) must not be entered from two threads at once; a newer request waits only
        # until the older one, cancelled, reaches its next checkpoint
        self._work = threading.Lock()

    def info(self) -> dict[str, Any]:
        return {
            "sets": [*shipped_sets(), *self.extra_sets],
            "default_set": self.default_set,
            "controllers": list(STRATEGIES),
            "input_classes": list(INPUT_CLASSES),
            "limits": {
                "max_freqs": limits.MAX_FREQS,
                "default_freqs": limits.DEFAULT_FREQS,
                "min_seat_s": limits.MIN_SEAT_S,
                "max_seat_s": limits.MAX_SEAT_S,
                "default_seat_s": limits.DEFAULT_SEAT_S,
                "max_controllers": limits.MAX_CONTROLLERS,
                "max_upload_bytes": limits.MAX_UPLOAD_BYTES,
            },
        }

    def controls(self, body: Any) -> dict[str, Any]:
        body = _object(body)
        _only(body, ("set", "upload"))
        base = base_set(body, self.extra_sets)
        return {"set": base.name, "sliders": [s.as_dict() for s in sliders(base)]}

    def compute(self, body: Any) -> dict[str, Any]:
        request = parse_request(body, self.extra_sets)
        cancelled = self.latest.start(request.client, request.seq)
        with self._work:
            if cancelled():
                return {"cancelled": True, "seq": request.seq}
            return compute(request, cancelled)

    def overlay(self, body: Any) -> dict[str, Any]:
        body = _object(body)
        _only(body, ("set", "upload", "values"))
        base = base_set(body, self.extra_sets)
        _, changes = apply_changes(base, body.get("values", {}))
        header = [f"Values changed on pneuseat's design page (pneuseat app), over the parameter set {base.name!r}."]
        text = overlay_toml(base, changes, header, OVERLAY_SOURCE)
        return {"filename": f"{base.name}-changes.toml", "text": text}


def _object(body: Any) -> Mapping:
    if not isinstance(body, Mapping):
        raise RequestError("request: the body must be a JSON object", "request")
    return body


def _only(body: Mapping, fields: tuple[str, ...]) -> None:
    for key in body:
        if key not in fields:
            raise RequestError(f"request: unknown field {key!r}; valid fields: {', '.join(fields)}", key)


class Handler(BaseHTTPRequestHandler):
    """One request: a whitelisted file, or one of the JSON requests of :class:`App`."""

    server_version = "pneuseat-app"
    app: App  # set by make_server through functools.partial

    def __init__(self, *args, app: App, allowed_hosts: frozenset[str] | None, **kwargs):
        self.app = app
        self.allowed_hosts = allowed_hosts
        super().__init__(*args, **kwargs)

    def log_message(self, format, *args):  # noqa: A002  (the base class's name)
        pass  # no line per request on the terminal

    def _send(self, status: int, body: bytes, content_type: str) -> None:
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        for key, value in SECURITY_HEADERS.items():
            self.send_header(key, value)
        self.end_headers()
        self.wfile.write(body)

    def _json(self, status: int, value: Any) -> None:
        self._send(status, dumps(value, indent=None).encode("utf-8"), "application/json")

    def _error(self, status: int, message: str, field: str = "") -> None:
        self._json(status, {"error": message, "field": field})

    def _host_ok(self) -> bool:
        if self.allowed_hosts is None:
            return True
        return (self.headers.get("Host") or "").lower() in self.allowed_hosts

    def do_GET(self):  # noqa: N802  (http.server's name)
        if not self._host_ok():
            return self._error(HTTPStatus.FORBIDDEN, "request: unknown Host header")
        path = self.path.split("?", 1)[0]
        if path == "/api/info":
            return self._json(HTTPStatus.OK, self.app.info())
        if path not in STATIC:
            return self._error(HTTPStatus.NOT_FOUND, f"not found: {path[:100]!r}")
        name, content_type = STATIC[path]
        self._send(HTTPStatus.OK, static_file(name), content_type)

    def do_POST(self):  # noqa: N802
        if not self._host_ok():
            return self._error(HTTPStatus.FORBIDDEN, "request: unknown Host header")
        routes = {
            "/api/compute": self.app.compute,
            "/api/controls": self.app.controls,
            "/api/overlay": self.app.overlay,
        }
        route = routes.get(self.path)
        if route is None:
            return self._error(HTTPStatus.NOT_FOUND, f"not found: {self.path[:100]!r}")
        if (self.headers.get("Content-Type") or "").split(";")[0].strip() != "application/json":
            return self._error(HTTPStatus.UNSUPPORTED_MEDIA_TYPE, "request: the body must be application/json")
        try:
            length = int(self.headers.get("Content-Length") or "-1")
        except ValueError:
            length = -1
        if not 0 <= length <= limits.MAX_BODY_BYTES:
            self.close_connection = True
            return self._error(
                HTTPStatus.REQUEST_ENTITY_TOO_LARGE if length > 0 else HTTPStatus.LENGTH_REQUIRED,
                f"request: a body of {length} bytes; at most {limits.MAX_BODY_BYTES} bytes are read "
                f"(an upload may have {limits.MAX_UPLOAD_BYTES})",
                "upload",
            )
        try:
            body = json.loads(self.rfile.read(length).decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as err:
            return self._error(HTTPStatus.BAD_REQUEST, f"request: not JSON: {err}")
        try:
            answer = route(body)
        except RequestError as err:
            return self._error(HTTPStatus.BAD_REQUEST, " ".join(str(err).splitlines()), err.field)
        except ValueError as err:  # a run the set cannot make (a PneuseatError of the library): one line
            return self._error(HTTPStatus.BAD_REQUEST, " ".join(str(err).splitlines()), "values")
        self._json(HTTPStatus.OK, answer)


def allowed_hosts(host: str, port: int) -> frozenset[str] | None:
    """The Host headers the server answers: its own names on ``port``; None (any) when it listens on every
    interface (``--host 0.0.0.0``: the user chose to let colleagues in by any name)."""
    if host in ("0.0.0.0", "::", ""):
        return None
    names = {host.lower(), "localhost", "127.0.0.1", "[::1]"}
    return frozenset(f"{n}:{port}" for n in names)


def make_server(app: App, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT) -> ThreadingHTTPServer:
    """A server for ``app`` bound to ``host``:``port`` (port 0: a free one; ``server.server_address`` tells)."""
    server = ThreadingHTTPServer((host, port), partial(Handler, app=app, allowed_hosts=None))
    server.daemon_threads = True
    bound = server.server_address[1]
    server.RequestHandlerClass = partial(Handler, app=app, allowed_hosts=allowed_hosts(host, int(bound)))
    return server
