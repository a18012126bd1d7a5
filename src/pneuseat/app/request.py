"""One request of the design page, checked: its parameter set with the page's changes, the controllers, the input
class and the bounds of the work (:mod:`.limits`). Nothing in it is evaluated as code: the values are JSON numbers,
or text read as one TOML value (as ``--set NAME=VALUE`` reads it), applied with :meth:`ParameterSet.replace`, so a
bad value gets the command line's message.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .. import validate
from ..control import STRATEGIES
from ..errors import PneuseatError
from ..excitation.spectra import INPUT_CLASSES
from ..params import ParameterSet, load_params, shipped_sets
from ..params.io import params_from_text
from . import limits

#: Where the page's changes come from, in messages and provenance: the command line's ``--set``, so that a bad value
#: reads on the page as ``pneuseat ... --set NAME=VALUE`` prints it.
SOURCE = "--set"

#: The fields of a request, and of its upload.
FIELDS = ("client", "seq", "set", "upload", "values", "controllers", "input_class", "linear", "points", "seat_duration")
UPLOAD_FIELDS = ("name", "text")


class RequestError(PneuseatError):
    """A refused request: one line, and the page's field it belongs to (a dotted name, ``upload``, ``set``, ...)."""

    def __init__(self, message: str, field: str = ""):
        super().__init__(message)
        self.field = field


@dataclass(frozen=True)
class Request:
    """A checked request. ``base`` the set before the page's changes, ``params`` after them."""

    client: str
    seq: int
    base: ParameterSet
    params: ParameterSet
    changes: dict[str, Any]
    controllers: tuple[str, ...]
    input_class: str
    linear: bool
    points: int
    seat_duration: float


def _check_fields(body: Mapping, fields: tuple[str, ...], where: str) -> None:
    for key in body:
        if key not in fields:
            raise RequestError(f"{where}: unknown field {key!r}; valid fields: {', '.join(fields)}", key)


def read_upload(upload: Any) -> ParameterSet:
    """An uploaded parameter file {name, text}: at most MAX_UPLOAD_BYTES, its base a shipped set, checked as
    ``--params FILE`` checks a file (the same messages, ``FILE`` its name)."""
    if not isinstance(upload, Mapping):
        raise RequestError("upload must be an object {name, text}", "upload")
    _check_fields(upload, UPLOAD_FIELDS, "upload")
    name, text = upload.get("name"), upload.get("text")
    if not isinstance(name, str) or not name.strip() or len(name) > 255:
        raise RequestError(f"upload: name = {name!r} must be a file name of 1 to 255 characters", "upload")
    name = name.replace("\\", "/").rsplit("/", 1)[-1]  # the file's name only, never a path
    if not isinstance(text, str):
        raise RequestError(f"{name}: not a text file (a parameter file is UTF-8 TOML)", "upload")
    size = len(text.encode("utf-8"))
    if size > limits.MAX_UPLOAD_BYTES:
        raise RequestError(
            f"{name}: {size} bytes is more than the {limits.MAX_UPLOAD_BYTES} bytes an upload may have", "upload"
        )
    try:
        return params_from_text(text, name, name, shipped_base_only=True)
    except PneuseatError as err:
        raise RequestError(str(err), "upload") from None


def read_value(name: str, value: Any) -> Any:
    """A changed value: a JSON number, or text read as one TOML value (``80``, ``1e-3``; a bare word stays text)."""
    if isinstance(value, bool) or isinstance(value, (int, float)):
        return value
    if not isinstance(value, str) or len(value) > 200:
        raise RequestError(f"{name} = {value!r} must be a number", name)
    try:
        return tomllib.loads(f"v = {value.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        return value.strip()


def _field_of(message: str, changes: Mapping[str, Any]) -> str:
    """The changed value a message names (the page shows the message beside it)."""
    named = [n for n in changes if n in message]
    return max(named, key=len) if named else "values"


def apply_changes(base: ParameterSet, values: Any) -> tuple[ParameterSet, dict[str, Any]]:
    """``base`` with the page's changed values (checked as ``--set`` checks them)."""
    if not isinstance(values, Mapping):
        raise RequestError("values must be an object {dotted name: value}", "values")
    if len(values) > limits.MAX_CHANGES:
        raise RequestError(f"values: {len(values)} changes is more than the {limits.MAX_CHANGES} allowed", "values")
    changes = {str(k): read_value(str(k), v) for k, v in values.items()}
    if not changes:
        return base, changes
    try:
        return base.replace(changes, source=SOURCE), changes
    except PneuseatError as err:
        raise RequestError(str(err), _field_of(str(err), changes)) from None


def base_set(body: Mapping, extra_sets: Mapping[str, ParameterSet]) -> ParameterSet:
    """The request's set before its changes: an upload, one of the server's ``extra_sets`` or a shipped set."""
    if body.get("upload") is not None:
        return read_upload(body["upload"])
    name = body.get("set", "paper")
    if isinstance(name, str) and name in extra_sets:
        return extra_sets[name]
    choices = [*shipped_sets(), *extra_sets]
    if not isinstance(name, str) or name not in shipped_sets():
        raise RequestError(f"set: unknown parameter set {name!r}; choose one of: {', '.join(choices)}", "set")
    return load_params(name)


def _checked(field: str, check, *args):
    try:
        return check(*args)
    except PneuseatError as err:
        raise RequestError(str(err), field) from None


def parse_request(body: Any, extra_sets: Mapping[str, ParameterSet] | None = None) -> Request:
    """The checked :class:`Request` of a JSON ``body``; a :class:`RequestError` names what is wrong."""
    if not isinstance(body, Mapping):
        raise RequestError("request: the body must be a JSON object", "request")
    _check_fields(body, FIELDS, "request")
    client = body.get("client", "")
    if not isinstance(client, str) or len(client) > limits.MAX_CLIENT_ID:
        raise RequestError(f"client = {client!r} must be text of at most {limits.MAX_CLIENT_ID} characters", "client")
    seq = _checked("seq", validate.integer, "seq", body.get("seq", 0), 0, 2**53)
    base = base_set(body, extra_sets or {})
    params, changes = apply_changes(base, body.get("values", {}))
    controllers = body.get("controllers", ["passive", "pid"])
    if isinstance(controllers, list) and len(controllers) > limits.MAX_CONTROLLERS:
        raise RequestError(
            f"controllers: {len(controllers)} controllers is more than the {limits.MAX_CONTROLLERS} allowed",
            "controllers",
        )
    names = _checked("controllers", validate.names, "controllers", controllers, STRATEGIES, "controller")
    input_class = _checked(
        "input_class", validate.one_of, "input_class", body.get("input_class", "EM3"), INPUT_CLASSES, "input class"
    )
    linear = body.get("linear", False)
    if not isinstance(linear, bool):
        raise RequestError(f"linear = {linear!r} must be true or false", "linear")
    points = _checked(
        "points",
        validate.integer,
        "points",
        body.get("points", limits.DEFAULT_FREQS),
        limits.MIN_FREQS,
        limits.MAX_FREQS,
    )
    duration = body.get("seat_duration", limits.DEFAULT_SEAT_S)
    duration = _checked(
        "seat_duration", validate.in_range, "seat_duration", duration, limits.MIN_SEAT_S, limits.MAX_SEAT_S, "s"
    )
    return Request(client, seq, base, params, changes, tuple(names), input_class, linear, points, duration)


def frequencies(points: int) -> list[float]:
    """``points`` frequencies, geometric from F_LOW_HZ to F_HIGH_HZ, Hz."""
    ratio = math.log(limits.F_HIGH_HZ / limits.F_LOW_HZ) / (points - 1)
    return [limits.F_LOW_HZ * math.exp(i * ratio) for i in range(points)]
