"""The bounds of one request to the design page's server, as named constants.

A request beyond them is refused with one line naming the input, its value and what is allowed (HTTP 400), before
any work: one request can start at most MAX_CONTROLLERS x (MAX_FREQS sine dwells + one SEAT run of at most
MAX_SEAT_S + one TIME_RESPONSE_S time response).
"""

from __future__ import annotations

#: Frequencies of a transmissibility curve (the page asks for DEFAULT_FREQS, geometric from F_LOW_HZ to F_HIGH_HZ).
MIN_FREQS, MAX_FREQS, DEFAULT_FREQS = 3, 100, 40
F_LOW_HZ, F_HIGH_HZ = 0.5, 10.0

#: Duration of the SEAT run on the chosen input class, s (ISO 7096 uses 180 s; the page asks for DEFAULT_SEAT_S).
MIN_SEAT_S, MAX_SEAT_S, DEFAULT_SEAT_S = 10.0, 180.0, 60.0

#: Controllers compared in one request (the six strategies; ``command`` needs a recorded command).
MAX_CONTROLLERS = 6

#: The Fig 4 time response: a SINE_HZ sine of the set's excitation.accel_amp for TIME_RESPONSE_S seconds with the
#: controller switched on at ON_AT_S, decimated to at most TIME_POINTS samples for the page.
SINE_HZ, TIME_RESPONSE_S, ON_AT_S, TIME_POINTS = 2.0, 20.0, 5.0, 1000

#: An uploaded parameter file, bytes of UTF-8 (the shipped sets are about 30 kB).
MAX_UPLOAD_BYTES = 64 * 1024

#: A request body, bytes: an upload travels with every request that uses it, plus the changed values.
MAX_BODY_BYTES = MAX_UPLOAD_BYTES + 16 * 1024

#: Changed values in one request (every slider and more, far fewer than the set's parameters).
MAX_CHANGES = 64

#: Sequence numbers and client ids: bounded integers and short text.
MAX_CLIENT_ID = 64
