"""``pneuseat app``: the design page in the browser (:mod:`pneuseat.app`, docs/app.md)."""

from __future__ import annotations

import threading
import webbrowser

import typer

import pneuseat as ps
from pneuseat import validate
from pneuseat.app.compute import compute
from pneuseat.app.request import parse_request
from pneuseat.app.server import DEFAULT_HOST, DEFAULT_PORT, App, make_server

from .common import guarded, load_set, status


def _warm(app: App) -> None:
    """One answer computed at start, so that the first change on the page finds the compiled kernel ready."""
    try:
        compute(parse_request({"set": app.default_set, "client": "warm-up"}, app.extra_sets))
    except Exception:  # noqa: BLE001  (the page reports its own errors; a warm-up only saves time)
        pass


@guarded
def serve(
    params: str = typer.Option("paper", "--params", help="The set the page opens with: a shipped name or a TOML file."),
    port: int = typer.Option(DEFAULT_PORT, "--port", help="Port to listen on (0: a free one)."),
    host: str = typer.Option(
        DEFAULT_HOST, "--host", help="Address to listen on; 127.0.0.1 (this machine only) unless you say otherwise."
    ),
    no_browser: bool = typer.Option(False, "--no-browser", help="Do not open the page in the browser."),
):
    """Serve the design page: sliders for the parameters that shape the ride, the figures they give."""
    validate.integer("--port", port, 0, 65535)
    if not host.strip():
        raise ps.InputError("--host is empty; give an address to listen on, e.g. 127.0.0.1")
    loaded = load_set(params)
    extra = {} if params in ps.shipped_sets() else {params: loaded}
    app = App(default_set=params, extra_sets=extra)
    try:
        server = make_server(app, host, port)
    except OSError as err:
        raise ps.InputError(f"--port {port}: cannot listen on {host}:{port}: {err.strerror or err}") from None
    bound = server.server_address[1]
    shown = f"[{host}]" if ":" in host else host
    url = f"http://{'127.0.0.1' if host in ('0.0.0.0', '::') else shown}:{bound}/"
    try:  # Ctrl-C from here on stops the server cleanly, whenever it comes
        status.print(f"pneuseat app: the design page is at {url} (Ctrl-C stops it)", soft_wrap=True)
        threading.Thread(target=_warm, args=(app,), daemon=True).start()
        if not no_browser:
            webbrowser.open(url)
        server.serve_forever()
    except KeyboardInterrupt:
        status.print("pneuseat app: stopped")
    finally:
        server.server_close()
