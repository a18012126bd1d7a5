"""The design page's answer, without a browser
===========================================

The design page's answer for one slider position, computed without a browser.

The page itself runs in the browser: start it with

    pneuseat app                      # opens http://127.0.0.1:8050/ in your browser
    pneuseat app --params air-spring-seat --port 8051 --no-browser

(docs/app.md). Every change on the page asks the server for one answer of ``pneuseat.app.compute.compute``; this
script makes the same request the page sends when the ``cylinder.dead_volume`` slider is moved up (a softer air
spring) and prints the key numbers beside those of the set as shipped.

python examples/design_app.py
"""

from pneuseat.app.compute import compute
from pneuseat.app.request import parse_request
from pneuseat.params import load_params

KEYS = ("resonance_hz", "peak_transmissibility", "isolation_above_hz", "seat_value")


def main(show_plot=True, out_dir=None):
    """Compute two answers (the shipped set, and twice its dead volume) and print their key numbers; the page is
    the plot, so ``show_plot`` and ``out_dir`` change nothing here. Returns the two answers."""
    body = {"set": "paper", "controllers": ["passive", "pid"], "input_class": "EM3", "seat_duration": 60.0}
    volume = load_params("paper").cylinder.dead_volume
    shipped = compute(parse_request(body))
    softer = compute(parse_request({**body, "values": {"cylinder.dead_volume": 2 * volume}}))
    print(f"cylinder.dead_volume {volume:g} m^3 -> {2 * volume:g} m^3 (a softer air spring):")
    for c in body["controllers"]:
        for key in KEYS:
            a, b = shipped["metrics"][f"{key}.{c}"], softer["metrics"][f"{key}.{c}"]
            print(f"  {c:8s} {key:22s} {a:8.3f} -> {b:8.3f}")
    return shipped, softer


if __name__ == "__main__":
    main()
