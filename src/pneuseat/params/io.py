"""Loading, overlaying, exporting and describing parameter sets.

A parameter set is a TOML file. The shipped ones live in ``sets/`` and are named by their stem (``"paper"``). A user
file may override any subset of a base set; it names its base with a top-level ``base = "paper"`` (the default).
"""

from __future__ import annotations

import copy
import math
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, cast

from pydantic import BaseModel, ValidationError
from pydantic.fields import FieldInfo

from ..errors import ParameterError
from .schema import ParamTree

_LINE = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*=.*#\s*([^|#]*?)\s*\|\s*(.*?)\s*$")
_SECTION = re.compile(r"^\s*\[([A-Za-z_][A-Za-z0-9_.]*)\]\s*$")


def shipped_sets() -> list[str]:
    """Names of the parameter sets shipped with pneuseat.

    Examples
    --------
    >>> import pneuseat as ps
    >>> ps.shipped_sets()  # each loads by name: ps.load_params("air-spring-seat")
    ['air-spring-seat', 'paper']
    """
    return sorted(
        p.name[:-5] for p in resources.files(__package__).joinpath("sets").iterdir() if p.name.endswith(".toml")
    )


@dataclass(frozen=True)
class ParameterSet:
    """A validated parameter set with the unit and provenance of every value.

    ``tree`` is the validated :class:`ParamTree`; attribute access is forwarded to it, so ``params.seat.mass``
    works. ``provenance`` maps each dotted name to its source text; ``base`` is the shipped set the values
    derive from (a file's ``base = ...`` chain ends at one).
    """

    name: str
    tree: ParamTree
    provenance: dict[str, str] = field(default_factory=dict)
    base: str = "paper"

    def __getattr__(self, item):
        if item.startswith("_"):
            raise AttributeError(item)
        return getattr(self.tree, item)

    def names(self) -> list[str]:
        """All dotted parameter names, in file order."""
        return [f"{sec}.{key}" for sec, model in self.tree for key in type(model).model_fields]

    def get(self, dotted: str) -> Any:
        """The value of the parameter ``dotted`` (``"seat.mass"``), in SI units.

        Examples
        --------
        >>> import pneuseat as ps
        >>> params = ps.load_params("paper")
        >>> params.get("cylinder.area"), params.unit("cylinder.area")  # the paper's 0.1 m bore: pi (0.05 m)^2
        (0.007854, 'm^2')
        """
        sec, key = _split(dotted, self.names())
        return getattr(getattr(self.tree, sec), key)

    def unit(self, dotted: str) -> str:
        """The SI unit of the parameter ``dotted``."""
        sec, key = _split(dotted, self.names())
        fld = type(getattr(self.tree, sec)).model_fields[key]
        return unit_of(fld)

    def description(self, dotted: str) -> str:
        """What the parameter ``dotted`` is (the schema's description)."""
        sec, key = _split(dotted, self.names())
        return type(getattr(self.tree, sec)).model_fields[key].description or ""

    def replace(self, overrides: Mapping[str, Any] | None = None, source: str = "override", **kw) -> ParameterSet:
        """A new set with some values changed: ``params.replace({"seat.mass": 80.0})``.

        Examples
        --------
        >>> import pneuseat as ps
        >>> paper = ps.load_params("paper")
        >>> heavy = paper.replace(seat__mass=120.0)  # in a keyword, "__" stands for the dot of "seat.mass"
        >>> heavy.get("seat.mass"), paper.get("seat.mass"), heavy.provenance["seat.mass"]  # kg; paper unchanged
        (120.0, 100.0, 'override')
        """
        changes = dict(overrides or {})
        changes.update({k.replace("__", "."): v for k, v in kw.items()})
        data = self.tree.model_dump()
        names = self.names()
        for dotted, value in changes.items():
            sec, key = _split(dotted, names)
            data[sec][key] = value
        tree = _validate(data, source)
        prov = dict(self.provenance)
        prov.update({k: source for k in changes})
        return ParameterSet(self.name, tree, prov, self.base)

    def departures(self, factor: float = 1e3) -> list[tuple[str, float, float]]:
        """(name, value, shipped value) of every number whose magnitude differs from the ``base`` set's by more
        than ``factor`` either way (or whose sign differs), the farthest first: where to look when a run fails
        for no other reason."""
        ref = load_params(self.base)
        out = []
        for name in self.names():
            v, r = self.get(name), ref.get(name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not isinstance(r, (int, float)):
                continue
            if not (math.isfinite(v) and math.isfinite(r)) or v == r or r == 0.0:
                continue
            ratio = abs(v / r) if v != 0.0 else math.inf
            if v * r < 0 or ratio > factor or ratio < 1.0 / factor:
                out.append((name, float(v), float(r), abs(math.log(ratio)) if 0 < ratio < math.inf else math.inf))
        return [(n, v, r) for n, v, r, _ in sorted(out, key=lambda t: -t[3])]

    def rows(self) -> list[tuple[str, Any, str, str]]:
        """(name, value, unit, provenance) for every parameter."""
        return [(n, self.get(n), self.unit(n), self.provenance.get(n, "")) for n in self.names()]

    def to_toml(self) -> str:
        """The whole set as TOML, one parameter a line with its unit and provenance as a comment."""
        out = [
            f"# pneuseat parameter set exported from {self.name!r}.",
            '# Edit any value; a file may also hold only the values it changes (base = "paper" by default).',
            "# value  # SI unit | provenance",
            "",
        ]
        current = None
        for name, value, unit, prov in self.rows():
            sec, key = name.split(".", 1)
            if sec != current:
                if current is not None:
                    out.append("")
                out.append(f"[{sec}]")
                current = sec
            out.append(f"{key} = {toml_value(value)}  # {unit} | {prov}")
        return "\n".join(out) + "\n"


def _split(dotted: str, names: list[str]) -> tuple[str, str]:
    if dotted not in names:
        sec = dotted.split(".", 1)[0]
        near = [n for n in names if n.startswith(sec + ".")] or names
        raise ParameterError(f"unknown parameter {dotted!r}; valid names: {', '.join(near)}")
    sec, key = dotted.split(".", 1)
    return sec, key


def toml_value(v: Any) -> str:
    """``v`` written as a TOML value (floats by their shortest exact repr, infinities as inf)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, float):
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    return str(v)


def _read_toml(text: str, where: str) -> dict:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ParameterError(f"{where}: not valid TOML: {e}") from None


def _provenance_from_comments(text: str) -> dict[str, str]:
    prov, section = {}, None
    for line in text.splitlines():
        m = _SECTION.match(line)
        if m:
            section = m.group(1)
            continue
        m = _LINE.match(line)
        if m and section:
            prov[f"{section}.{m.group(1)}"] = m.group(3)
    return prov


def units_from_comments(text: str) -> dict[str, str]:
    """Dotted name -> the unit written in a set file's comment (for the schema-agreement test)."""
    units, section = {}, None
    for line in text.splitlines():
        m = _SECTION.match(line)
        if m:
            section = m.group(1)
            continue
        m = _LINE.match(line)
        if m and section:
            units[f"{section}.{m.group(1)}"] = m.group(2)
    return units


#: Unit spellings a comment may name besides the schema's own: a comment that names one of these (or a schema unit)
#: for a parameter whose schema unit differs is refused (values are read in the schema's SI unit, never converted).
_OTHER_UNITS = set(
    "g mg t lb lbs mm cm km in ft mm^2 cm^2 in^2 mm^3 cm^3 in^3 l ml bar mbar hpa kpa mpa psi atm barg "
    "bara degc °c c degf °f ms min h khz rpm rad/s n kn n/mm kn/m n/cm ns/mm kns/m w kw j kj % deg ° rad "
    "mm/s mm/s^2 mv a ma j/(kgk) w/(m^2k) 1".split()
)


def _norm_unit(u: str) -> str:
    u = u.strip().replace("²", "^2").replace("³", "^3").replace("**", "^").replace("·", "").replace("*", "")
    u = u.replace(" ", "").replace("^", "")
    return {"sec": "s", "secs": "s", "1": "-"}.get(u.lower(), u)


def unit_of(fld: FieldInfo, default: str = "-") -> str:
    """The SI unit a schema field declares in its metadata (``default`` when it declares none)."""
    extra = fld.json_schema_extra
    return str(extra.get("unit", default)) if isinstance(extra, dict) else default


def _section(sec: str) -> type[BaseModel] | None:
    """The schema model of section ``sec`` (None: no such section)."""
    field = ParamTree.model_fields.get(sec)
    return None if field is None else cast("type[BaseModel]", field.annotation)


def _schema_units() -> dict[str, str]:
    out = {}
    for sec in ParamTree.model_fields:
        model = _section(sec)
        assert model is not None
        for key, fld in model.model_fields.items():
            out[f"{sec}.{key}"] = unit_of(fld)
    return out


_UNIT_COMMENT = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*=\s*([^#]*?)\s*#\s*(.*?)\s*$")


def check_unit_comments(text: str, where: str) -> None:
    """Refuse a value whose comment names a unit other than the schema's (``mass = 80000  # g``).

    The comment's unit is the text before ``|`` (the export format ``# unit | provenance``) or the whole comment.
    Only a recognisable unit is compared (a schema unit or a common other one: g, mm, bar, kPa, degC, %, ...);
    any other comment is free text and ignored. Spellings that differ only in spaces, ``*``, ``^`` or ``·`` agree.
    """
    units = _schema_units()
    known = {_norm_unit(u).lower() for u in units.values()} | {_norm_unit(u).lower() for u in _OTHER_UNITS}
    section = None
    for lineno, line in enumerate(text.splitlines(), start=1):
        m = _SECTION.match(line)
        if m:
            section = m.group(1)
            continue
        m = _UNIT_COMMENT.match(line)
        if not (m and section and f"{section}.{m.group(1)}" in units):
            continue
        dotted, value, comment = f"{section}.{m.group(1)}", m.group(2), m.group(3)
        written = comment.split("|", 1)[0].strip()
        if not written or _norm_unit(written).lower() not in known:
            continue
        want = units[dotted]
        if _norm_unit(written).lower() != _norm_unit(want).lower():
            is_in, write = ("dimensionless", "as a plain number") if want == "-" else (f"in {want}", f"in {want}")
            raise ParameterError(
                f"{where}, line {lineno}: {dotted} = {value} is marked {written!r} in its comment, "
                f"but {dotted} is {is_in} (values are read in SI units, never converted): "
                f"write the value {write} and the comment '# {want}'"
            )


def _refuse_bools(data: dict, where: str) -> None:
    """A true/false where a number belongs (pydantic would read it as 1.0 / 0.0) is refused."""
    for sec, vals in data.items():
        model = _section(sec)
        if model is None or not isinstance(vals, dict):
            continue
        for key, v in vals.items():
            fld = model.model_fields.get(key)
            if fld is None or not (isinstance(v, bool) or isinstance(v, list) and any(isinstance(x, bool) for x in v)):
                continue
            unit = unit_of(fld)
            unit = f" (unit {unit})" if unit != "-" else ""
            shown = toml_value(v)
            raise ParameterError(
                f"{where}: {sec}.{key} = {shown} is not allowed: a number is needed, not true/false{unit}"
            )


def _validate(data: dict, where: str) -> ParamTree:
    _refuse_bools(data, where)
    try:
        return ParamTree.model_validate(data)
    except ValidationError as e:
        raise ParameterError(_explain(e, data, where)) from None


def check_value(base: ParameterSet, dotted: str, value: Any, where: str) -> None:
    """Refuse ``value`` for the parameter ``dotted`` when its type or range is wrong on its own (a
    :class:`ParameterError` in the loader's words, after ``where``); the cross-field checks, which other values
    changed with it may satisfy, are not applied. For values listed ahead of a run (a sweep's ``[vary]``)."""
    sec, key = _split(dotted, base.names())
    data = base.tree.model_dump()
    data[sec][key] = value
    try:
        ParamTree.model_validate(data)
    except ValidationError as e:
        if e.errors()[0]["type"] != "value_error":  # value_error: a cross-field check (check_consistency)
            raise ParameterError(_explain(e, data, where)) from None


def _explain(e: ValidationError, data: dict, where: str) -> str:
    err = e.errors()[0]
    loc = ".".join(str(x) for x in err["loc"])
    kind = err["type"]
    if kind == "extra_forbidden":
        sec = str(err["loc"][0])
        fields = ParamTree.model_fields
        if len(err["loc"]) == 1:
            return f"{where}: unknown section [{sec}]; valid sections: {', '.join(fields)}"
        model = _section(sec)
        valid = ", ".join(f"{sec}.{k}" for k in (model.model_fields if model is not None else {}))
        return f"{where}: unknown parameter {loc!r}; valid in [{sec}]: {valid}"
    if kind == "missing":
        return f"{where}: parameter {loc!r} is missing"
    value = err.get("input")
    msg = err["msg"]
    if kind == "value_error":
        return f"{where}: {msg.removeprefix('Value error, ')}"
    unit = ""
    if len(err["loc"]) >= 2:
        sec, key = str(err["loc"][0]), str(err["loc"][1])
        model = _section(sec)
        if model is not None and key in model.model_fields:
            unit = unit_of(model.model_fields[key], "")
    unit = f" (unit {unit})" if unit and unit != "-" else ""
    return f"{where}: {loc} = {value!r} is not allowed: {msg.lower()}{unit}"


def _deep_merge(base: dict, over: dict, where: str) -> dict:
    out = copy.deepcopy(base)
    for sec, vals in over.items():
        if not isinstance(vals, dict):
            if sec in base:
                raise ParameterError(f"{where}: [{sec}] must be a section of parameters, not a single value {vals!r}")
            out[sec] = vals  # unknown top-level key: reported by validation
            continue
        out.setdefault(sec, {})
        if not isinstance(out[sec], dict):
            out[sec] = {}
        out[sec].update(vals)
    return out


def as_params(params: ParameterSet | str | Path | None = None) -> ParameterSet:
    """``params`` as a :class:`ParameterSet`: a set as it is, a shipped name or a TOML file's path loaded, None the
    shipped ``"paper"`` set."""
    if isinstance(params, ParameterSet):
        return params
    if params is None:
        return load_params("paper")
    return load_params(params)


def load_params(source: str | Path = "paper", overrides: Mapping[str, Any] | None = None) -> ParameterSet:
    """Load a parameter set: a shipped name (``"paper"``) or the path of a TOML file.

    A file overrides any subset of its base set (``base = "<name or path>"`` at the top, ``"paper"`` by default).
    ``overrides`` maps dotted names to values applied last.

    Examples
    --------
    >>> import pneuseat as ps
    >>> params = ps.load_params("paper", {"seat.mass": 80.0})
    >>> params.seat.mass, params.unit("seat.mass")  # attribute access reads the validated tree
    (80.0, 'kg')
    >>> print(params.provenance["cylinder.area"])  # where each value comes from
    paper sec 2 (printed 7.854*10^3 m^2, a typo): a 0.1 m bore
    """
    name = str(source)
    if name in shipped_sets():
        text = resources.files(__package__).joinpath("sets", f"{name}.toml").read_text()
        data = _read_toml(text, f"parameter set {name!r}")
        tree = _validate(data, f"parameter set {name!r}")
        ps = ParameterSet(name, tree, _provenance_from_comments(text), name)
    else:
        path = Path(name)
        if not path.is_file():
            raise ParameterError(
                f"parameter set {name!r} is neither a shipped set ({', '.join(shipped_sets())}) "
                "nor an existing TOML file"
            )
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise ParameterError(f"{path}: not a text file (a parameter file is UTF-8 TOML)") from None
        ps = params_from_text(text, str(path), path.name, self_path=path)
    if overrides:
        ps = ps.replace(overrides)
    return ps


def params_from_text(
    text: str, where: str, file_name: str, *, self_path: Path | None = None, shipped_base_only: bool = False
) -> ParameterSet:
    """The parameter set a TOML file's ``text`` holds, over its ``base`` (the file part of :func:`load_params`).

    ``where`` starts every message (the path as the user gave it), ``file_name`` names the file in the provenance
    (``user file NAME``) and, by its stem, the set. ``self_path``: the file's own path (a base naming it is
    refused). ``shipped_base_only``: the base must be a shipped set (text that did not come from a file the user
    named, e.g. an upload to ``pneuseat app``: its base must not read another file).
    """
    data = _read_toml(text, where)
    check_unit_comments(text, where)
    base_name = data.pop("base", "paper")
    if not isinstance(base_name, str) or (self_path is not None and Path(base_name).resolve() == self_path.resolve()):
        raise ParameterError(f"{where}: base = {base_name!r} must name another parameter set")
    if shipped_base_only and base_name not in shipped_sets():
        raise ParameterError(
            f"{where}: base = {base_name!r} must name a shipped parameter set ({', '.join(shipped_sets())}): "
            "an uploaded file cannot name another file"
        )
    try:
        base = load_params(base_name)
    except ParameterError as err:
        raise ParameterError(f"{where}: base = {base_name!r}: {err}") from None
    merged = _deep_merge(base.tree.model_dump(), data, where)
    tree = _validate(merged, where)
    prov = dict(base.provenance)
    file_prov = _provenance_from_comments(text)
    for sec, vals in data.items():
        if isinstance(vals, dict):
            for key in vals:
                dotted = f"{sec}.{key}"
                if base.get(dotted) != getattr(getattr(tree, sec), key) or dotted in file_prov:
                    prov[dotted] = file_prov.get(dotted) or f"user file {file_name}"
    return ParameterSet(Path(file_name).stem, tree, prov, base.base)


def overlay_toml(base: ParameterSet, values: Mapping[str, Any], header: list[str], source: str) -> str:
    """A parameter overlay holding ``values`` (tuned gains, fitted parameters), plus every value in which ``base``
    differs from the shipped set it is written over (so loading the overlay gives exactly ``base`` with
    ``values``); ``header`` lines become comments, ``source`` the provenance of ``values``."""
    shipped = base.name if base.name in shipped_sets() else "paper"
    ref = load_params(shipped)
    merged: dict[str, Any] = {n: base.get(n) for n in base.names() if base.get(n) != ref.get(n)}
    merged.update(values)
    out = [f"# {line}" for line in header]
    out += [
        "# Load it with load_params(path) or --params PATH: it overlays the base set named below.",
        "",
        f"base = {toml_value(shipped)}",
    ]
    current = None
    for name in [n for n in base.names() if n in merged]:
        sec, key = name.split(".", 1)
        if sec != current:
            out += ["", f"[{sec}]"]
            current = sec
        prov = source if name in values else (base.provenance.get(name) or f"from the parameter set {base.name!r}")
        prov = prov.replace("\n", " ")
        out.append(f"{key} = {toml_value(merged[name])}  # {base.unit(name)} | {prov}")
    return "\n".join(out) + "\n"
