"""The design page's server without a browser: the bounds of one request, the upload limit, the refusal of an
upload's ``base`` that is no shipped set, the static whitelist, cancellation and the 127.0.0.1 default."""

from __future__ import annotations

import threading

import pytest
from app_helpers import call
from typer.testing import CliRunner

from pneuseat.app import limits
from pneuseat.app.server import DEFAULT_HOST, App
from pneuseat.cli import app as cli_app


def _refused(live, path, body, needle):
    url, _ = live
    status, answer = call(url + path, body)
    assert status == 400, answer
    assert needle in answer["error"] and "\n" not in answer["error"]
    return answer


@pytest.mark.parametrize(
    "body,needle,field",
    [
        ({"points": limits.MAX_FREQS + 1}, f"between {limits.MIN_FREQS} and {limits.MAX_FREQS}", "points"),
        ({"points": 2}, "points = 2", "points"),
        ({"seat_duration": limits.MAX_SEAT_S + 1}, "seat_duration", "seat_duration"),
        ({"seat_duration": 5.0}, "seat_duration = 5 s", "seat_duration"),
        ({"controllers": ["passive"] * 7}, "more than the 6 allowed", "controllers"),
        ({"controllers": ["hinf"]}, "unknown controller 'hinf'", "controllers"),
        ({"controllers": ["command"]}, "unknown controller 'command'", "controllers"),
        ({"input_class": "EM99"}, "unknown input class 'EM99'", "input_class"),
        ({"frobnicate": 1}, "unknown field 'frobnicate'", "frobnicate"),
        ({"values": {"seat.mass": "__import__('os')"}}, "seat.mass", "seat.mass"),
        ({"set": "/etc/passwd"}, "unknown parameter set '/etc/passwd'", "set"),
    ],
)
def test_request_bounds(live, body, needle, field):
    assert _refused(live, "/api/compute", body, needle)["field"] == field


def test_a_bad_value_reads_as_the_cli_set_option_prints_it(live):
    answer = _refused(live, "/api/compute", {"values": {"seat.mass": -3}}, "seat.mass")
    result = CliRunner().invoke(cli_app, ["params", "show", "--set", "seat.mass=-3"])
    assert result.exit_code == 2
    assert answer["error"] == result.output.strip().removeprefix("error: ")


def test_upload_limit(live):
    text = "# " + "x" * limits.MAX_UPLOAD_BYTES + "\n"
    _refused(live, "/api/controls", {"upload": {"name": "big.toml", "text": text}}, "big.toml")
    url, _ = live
    status, _ = call(url + "/api/controls", raw=b"{" + b" " * (limits.MAX_BODY_BYTES + 10) + b"}")
    assert status == 413


@pytest.mark.parametrize("base", ["/etc/passwd", "../paper.toml", "other.toml"])
def test_an_upload_may_only_name_a_shipped_base(live, base):
    answer = _refused(live, "/api/controls", {"upload": {"name": "u.toml", "text": f'base = "{base}"\n'}}, "base")
    assert answer["field"] == "upload" and "shipped" in answer["error"]


def test_an_upload_over_a_shipped_base_is_used(live):
    url, _ = live
    text = 'base = "air-spring-seat"\n[seat]\nmass = 95.0\n'
    status, answer = call(url + "/api/controls", {"upload": {"name": "mine.toml", "text": text}})
    assert status == 200
    mass = next(s for s in answer["sliders"] if s["name"] == "seat.mass")
    assert mass["value"] == 95.0 and mass["provenance"] == "user file mine.toml"
    names = {s["name"] for s in answer["sliders"]}
    assert {"reservoir.volume", "line.length", "actuator.extra_volume"} <= names  # the hardware this set has


@pytest.mark.parametrize("path", ["/../../etc/passwd", "/static/../server.py", "/static/app.py", "/etc/passwd"])
def test_only_the_whitelisted_files_are_served(live, path):
    url, _ = live
    status, _ = call(url + path)
    assert status == 404


def test_the_page_files_are_served_with_a_strict_policy(live):
    url, _ = live
    for path in ("/", "/static/app.js", "/static/app.css"):
        status, body = call(url + path)
        assert status == 200 and isinstance(body, bytes) and body
    import urllib.request

    with urllib.request.urlopen(url + "/") as resp:
        assert "default-src 'self'" in resp.headers["Content-Security-Policy"]
        page = resp.read()
    assert b"http://" not in page and b"https://" not in page  # nothing from a CDN


def test_a_foreign_host_header_and_a_form_post_are_refused(live):
    url, _ = live
    status, _ = call(url + "/api/info", headers={"Host": "evil.example:80"})
    assert status == 403
    status, _ = call(url + "/api/compute", raw=b"a=1", headers={"Content-Type": "application/x-www-form-urlencoded"})
    assert status == 415


def test_a_newer_request_cancels_the_older():
    app = App()
    first: dict = {}
    long = {"client": "tab", "seq": 1, "controllers": ["passive", "pid", "pdd2", "skyhook", "lqr"], "points": 100}
    worker = threading.Thread(target=lambda: first.update(app.compute(long)))
    worker.start()
    second = app.compute({"client": "tab", "seq": 2, "controllers": ["passive"], "points": 3, "seat_duration": 10})
    worker.join()
    assert first == {"cancelled": True, "seq": 1}
    assert "metrics" in second
    assert app.compute({"client": "tab", "seq": 1}) == {"cancelled": True, "seq": 1}  # an old one arriving late
    assert "metrics" in app.compute({"client": "other", "seq": 1, "points": 3, "seat_duration": 10})


def test_the_server_binds_127_0_0_1_by_default():
    import inspect

    from pneuseat.cli.app import serve

    assert DEFAULT_HOST == "127.0.0.1"
    assert inspect.signature(serve.__wrapped__).parameters["host"].default.default == "127.0.0.1"


def test_the_linearised_curve_on_request_follows_the_floor_at_low_frequency(live):
    """Far below the resonance the seat moves with the floor: the transmissibility tends to 1."""
    url, _ = live
    body = {"controllers": ["passive"], "linear": True, "points": 3, "seat_duration": 10}
    status, answer = call(url + "/api/compute", body)
    assert status == 200
    lin = answer["controllers"]["passive"]["linear"]["alpha"]
    assert answer["freqs_hz"][0] == limits.F_LOW_HZ
    assert 0.95 < lin[0] < 1.3


def test_ctrl_c_stops_the_server_cleanly():
    import re
    import signal

    from app_helpers import start_app

    proc, _, line = start_app()
    assert re.search(r"http://127\.0\.0\.1:\d+/", line), line
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err
    assert "stopped" in err and "Traceback" not in err


def test_a_params_file_given_to_the_command_is_offered_by_name(tmp_path):
    from pneuseat.params import load_params

    path = tmp_path / "mine.toml"
    path.write_text("[seat]\nmass = 95.0\n")
    app = App(default_set=str(path), extra_sets={str(path): load_params(path)})
    assert str(path) in app.info()["sets"]
    mass = next(s for s in app.controls({"set": str(path)})["sliders"] if s["name"] == "seat.mass")
    assert mass["value"] == 95.0
