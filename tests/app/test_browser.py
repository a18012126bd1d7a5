"""The design page in a real browser (headless Chromium through Playwright): load it, move sliders and see the
numbers move the way the physics says, upload a bad file and see the command line's message, save the overlay and
load it with the command line, reload a shared link, and time a slider change.

Independent facts: a larger dead volume makes the air spring softer (its stiffness ~ p A^2 kappa / V), and a
heavier seat on the same spring lowers the passive seat's resonance (f ~ sqrt(k / m)).
"""

from __future__ import annotations

import subprocess
import sys
import time

import pytest
from app_helpers import cli_env

#: Sliders the page must show (issue 17).
REQUIRED = ("seat.mass", "cylinder.dead_volume", "cylinder.viscous", "pid.kp", "pid.ki")
METRICS = ("resonance_hz", "peak_transmissibility", "isolation_above_hz", "seat_value")
#: A loose functional bound on one change (the speed target is measured by benchmarks/app_row.py).
LOOSE_S = 10.0


@pytest.fixture
def page(browser, app_url):
    # bypass_csp: Playwright evaluates its own test expressions, which the page's policy (no eval) would refuse
    context = browser.new_context(accept_downloads=True, bypass_csp=True)
    pg = context.new_page()
    pg.goto(app_url)
    wait_ready(pg, 0)
    yield pg
    context.close()


def wait_ready(pg, after: int) -> None:
    """Until the page has drawn an answer (or shown an error) newer than sequence number ``after``."""
    pg.wait_for_function(
        f"document.body.dataset.state !== 'busy' && Number(document.body.dataset.seq || 0) > {after}",
        timeout=60_000,
    )


def metric(pg, name: str) -> float:
    return float(pg.get_attribute(f'[data-metric="{name}"]', "data-value"))


def seq(pg) -> int:
    return int(pg.evaluate("document.body.dataset.seq"))


def move(pg, name: str, position: float) -> float:
    """Set the slider ``name`` to ``position`` (0..1 of its travel) and wait for the new figures; returns seconds."""
    before = seq(pg)
    started = time.perf_counter()
    pg.eval_on_selector(
        f'input[type=range][name="{name}"]',
        "(el, f) => { el.value = Number(el.min) + f * (Number(el.max) - Number(el.min));"
        " el.dispatchEvent(new Event('input', {bubbles: true})); }",
        position,
    )
    wait_ready(pg, before)
    return time.perf_counter() - started


def test_every_required_slider_shows_value_unit_and_provenance(page):
    for name in REQUIRED:
        box = page.locator(f'.slider[data-name="{name}"]')
        assert box.locator(f'input[type=range][name="{name}"]').count() == 1
        assert box.locator("input.value").input_value() != ""
        assert box.locator(".unit").inner_text().strip() != ""
        assert box.locator(".prov").inner_text().strip() != ""
    for c in ("passive", "pid"):
        for m in METRICS:
            assert page.locator(f'[data-metric="{m}.{c}"]').count() == 1


def test_a_softer_air_spring_and_a_heavier_seat_lower_the_resonance(page):
    move(page, "cylinder.dead_volume", 0.2)
    stiff = metric(page, "resonance_hz.passive")
    seconds = move(page, "cylinder.dead_volume", 0.9)
    soft = metric(page, "resonance_hz.passive")
    print(f"slider change to updated numbers in the browser: {seconds:.2f} s")
    assert seconds < LOOSE_S
    assert soft < stiff
    move(page, "seat.mass", 0.1)
    light = metric(page, "resonance_hz.passive")
    move(page, "seat.mass", 0.9)
    assert metric(page, "resonance_hz.passive") < light


def test_a_bad_upload_shows_the_cli_message_and_the_page_still_works(page, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[seat]\nmass = -3.0\n")
    cli = subprocess.run(
        [sys.executable, "-m", "pneuseat", "params", "show", "bad.toml"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=cli_env(),
    )
    assert cli.returncode == 2
    expected = cli.stderr.strip().removeprefix("error: ")
    page.set_input_files("#upload", str(bad))
    page.wait_for_function("document.querySelector('#upload-error').textContent !== ''")
    assert page.inner_text("#upload-error").strip() == expected
    before = metric(page, "resonance_hz.passive")
    move(page, "cylinder.dead_volume", 0.95)
    assert metric(page, "resonance_hz.passive") != before  # the page still computes


def test_a_bad_typed_value_shows_the_message_beside_its_field(page):
    before = seq(page)
    page.fill('input[name="seat.mass.value"]', "-3")
    page.dispatch_event('input[name="seat.mass.value"]', "change")
    wait_ready(page, before)
    message = page.inner_text('.error[data-error-for="seat.mass"]')
    assert "seat.mass = -3" in message and "greater than 0" in message
    assert page.locator('[data-metric="seat_value.pid"]').count() == 1  # the last good figures stay


def test_save_downloads_an_overlay_the_cli_loads(page, tmp_path):
    move(page, "seat.mass", 0.75)
    value = float(page.input_value('input[name="seat.mass.value"]'))
    with page.expect_download() as info:
        page.click("#save")
    path = tmp_path / info.value.suggested_filename
    info.value.save_as(path)
    cli = subprocess.run(
        [sys.executable, "-m", "pneuseat", "params", "show", str(path), "--json"],
        capture_output=True,
        text=True,
        env=cli_env(),
    )
    assert cli.returncode == 0, cli.stderr
    import json

    rows = {r["name"]: r for r in json.loads(cli.stdout)}
    assert rows["seat.mass"]["value"] == pytest.approx(value)
    assert "pneuseat app" in rows["seat.mass"]["provenance"]


def test_share_puts_the_values_in_the_url_and_it_reloads_them(page, browser):
    move(page, "cylinder.dead_volume", 0.8)
    value = page.input_value('input[name="cylinder.dead_volume.value"]')
    page.click("#share")
    url = page.url
    assert "cylinder.dead_volume=" in url
    other = browser.new_page(bypass_csp=True)
    other.goto(url)
    wait_ready(other, 0)
    assert other.input_value('input[name="cylinder.dead_volume.value"]') == value
    assert metric(other, "resonance_hz.passive") == pytest.approx(metric(page, "resonance_hz.passive"))
    other.close()


def test_the_page_works_under_its_own_content_security_policy(browser, app_url):
    """Without bypass_csp: the page's own scripts and styles only, nothing refused, the figures drawn."""
    context = browser.new_context()
    pg = context.new_page()
    refused: list[str] = []
    pg.on("console", lambda msg: refused.append(msg.text) if msg.type == "error" else None)
    pg.goto(app_url)
    pg.wait_for_selector('body[data-state="ready"]', timeout=60_000)
    assert pg.locator("#plot-trans svg path").count() >= 2
    assert refused == []
    context.close()
