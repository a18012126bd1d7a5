"""Pins of docs/app.md: every number the page's guide states is a setting of pneuseat.app (its limits, the
sliders' spans, the default port and host), held to the code."""

from __future__ import annotations

import measured

PAGE = "docs/app.md"


@measured.pin("app_settings", PAGE)
def settings() -> list[str]:
    """The limits, spans, defaults and figures' settings docs/app.md states."""
    from pneuseat.app import controls, limits
    from pneuseat.app.request import RequestError, parse_request
    from pneuseat.app.server import DEFAULT_HOST, DEFAULT_PORT
    from pneuseat.control import STRATEGIES

    g = "{:g}".format
    assert len(STRATEGIES) == 6, "docs/app.md says six strategies"
    try:
        parse_request({"values": {"seat.mass": -3}})
    except RequestError as err:
        message = str(err)
    else:
        raise AssertionError("seat.mass = -3 was not refused")
    return [
        f"`{message}`",
        f"http://{DEFAULT_HOST}:{DEFAULT_PORT}/",
        f"listens on {DEFAULT_HOST}",
        f"divided and multiplied by {g(controls.LOG_SPAN)} (log scale) or ±{g(100 * controls.LINEAR_SPAN)} %",
        f"Any of the six strategies ({', '.join(STRATEGIES)})",
        f"sine dwells at {limits.DEFAULT_FREQS} frequencies geometric from {g(limits.F_LOW_HZ)} to "
        f"{g(limits.F_HIGH_HZ)} Hz",
        f"a {g(limits.SINE_HZ)} Hz sine with the controller switched on at {g(limits.ON_AT_S)} s, "
        f"{g(limits.TIME_RESPONSE_S)} s long",
        f"a {g(limits.DEFAULT_SEAT_S)} s run on the chosen class",
        f"at most {limits.MAX_UPLOAD_BYTES // 1024} kB",
        f"at most {limits.MAX_FREQS} frequencies, a SEAT run of {g(limits.MIN_SEAT_S)} to {g(limits.MAX_SEAT_S)} s, "
        f"at most {limits.MAX_CONTROLLERS} controllers",
    ]
