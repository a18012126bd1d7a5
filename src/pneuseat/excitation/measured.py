"""A measured floor acceleration read from a CSV file.

Two layouts, both comma-separated, in SI units (seconds, m/s^2); lines starting with ``#`` are comments, blank lines
are skipped:

* time and acceleration: a header row ``t,acc`` (or ``t [s],acc [m/s^2]``), then one ``t,acc`` pair a line. Time
  must increase strictly; a non-uniform time base is resampled linearly onto a uniform one at its median step.
* uniform rate: a comment line ``# rate = 1000 Hz`` (or ``kHz``) before the header row ``acc``, then one
  acceleration a line; sample i is at t = i / rate.

The acceleration column may carry only the unit m/s^2 (``acc [m/s^2]``, ``acc (m/s2)``, ``acc_m/s^2``); any other
unit (``acc_g``, ``acc [g]``, ``acc [mm/s^2]``) is refused rather than guessed. Every malformed file raises
:class:`~pneuseat.errors.InputError` naming the file and the line. Files are read in chunks; one of more than
``MAX_SAMPLES`` samples is refused.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..validate import csv_cell
from . import Tabulated

MAX_SAMPLES = 100_000_000
CHUNK_ROWS = 1_000_000

_RATE = re.compile(r"^#\s*rate\s*[=:]\s*(?P<value>\S+?)\s*(?P<unit>[A-Za-z]*)\s*$", re.IGNORECASE)
_COLUMN = re.compile(r"^(?P<base>[A-Za-z]+)\s*(?:[\[(](?P<u1>[^\])]*)[\])]|_(?P<u2>.+))?$")
_TIME_NAMES = {"t", "time"}
_ACC_NAMES = {"acc", "accel", "acceleration", "a"}
_ACC_UNITS = {"m/s^2", "m/s2", "m/s/s", "ms^-2", "ms-2", "m*s^-2", "ms2", "mps2", "m_s2", "m_s^2"}
_TIME_UNITS = {"s", "sec"}


def read_floor_csv(path, *, max_samples: int = MAX_SAMPLES) -> Tabulated:
    """The floor acceleration of a CSV file (layouts in the module docstring) as a uniform :class:`Tabulated`.

    Examples
    --------
    >>> import pathlib
    >>> import tempfile
    >>> import pneuseat as ps
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = pathlib.Path(folder, "floor.csv")
    ...     _ = path.write_text("# rate = 100 Hz\\nacc [m/s^2]\\n0.0\\n0.5\\n1.0\\n0.5\\n0.0\\n")
    ...     floor = ps.read_floor_csv(path)
    >>> floor.t.tolist(), floor.acc.tolist()  # s (sample i at i / rate), m/s^2
    ([0.0, 0.01, 0.02, 0.03, 0.04], [0.0, 0.5, 1.0, 0.5, 0.0])
    """
    p = Path(path)
    where = p.name
    if not p.is_file():
        raise InputError(f"{where}: no such file ({p})")
    rate, header_line, columns = _read_header(p)
    data = _read_numbers(p, header_line, columns, max_samples)
    if data.shape[0] == 0:
        raise InputError(f"{where}: no data rows after the header on line {header_line}")
    if rate is not None:
        acc = data[:, 0]
        if acc.size < 2:
            raise InputError(f"{where}: only {acc.size} sample after the header on line {header_line}; need 2")
        t = np.arange(acc.size) / rate
    else:
        it, ia = columns.index("t"), columns.index("acc")
        t, acc = data[:, it], data[:, ia]
        if acc.size < 2:
            raise InputError(f"{where}: only {acc.size} sample after the header on line {header_line}; need 2")
        dt = np.diff(t)
        bad = np.flatnonzero(~(dt > 0))
        if bad.size:
            i = int(bad[0]) + 1
            line = _line_of_row(p, header_line, i)
            raise InputError(
                f"{where}, line {line}: time {float(t[i]):.9g} s does not increase (previous "
                f"{float(t[i - 1]):.9g} s); time must increase strictly"
            )
        t, acc = _uniform(t, acc)
    return Tabulated(t, acc, name=f"measured floor {where}", interpolation="linear")


def _read_header(p: Path) -> tuple[float | None, int, list[str]]:
    """(rate or None, 1-based line number of the header row, column roles) from the file's first lines."""
    where = p.name
    rate = None
    with open(p, encoding="utf-8-sig", errors="replace", newline="") as fh:
        for lineno, raw in enumerate(fh, start=1):
            line = raw.strip()
            if not line:
                continue
            if line.startswith("#"):
                m = _RATE.match(line)
                if m:
                    rate = _parse_rate(m, where, lineno)
                elif re.match(r"^#\s*rate\b", line, re.IGNORECASE):
                    raise InputError(
                        f"{where}, line {lineno}: cannot read the rate {line!r}; write e.g. '# rate = 1000 Hz'"
                    )
                continue
            return rate, lineno, _parse_columns(line, where, lineno, rate)
    raise InputError(f"{where}: the file is empty (no header row; expected 't,acc', or '# rate = ... Hz' and 'acc')")


def _parse_rate(m: re.Match, where: str, lineno: int) -> float:
    try:
        value = float(m.group("value"))
    except ValueError:
        raise InputError(f"{where}, line {lineno}: the rate {m.group('value')!r} is not a number") from None
    unit = m.group("unit").lower()
    if unit not in ("hz", "khz"):
        raise InputError(
            f"{where}, line {lineno}: the rate's unit is unclear ({m.group('unit') or 'none'!s}); "
            "write it in Hz, e.g. '# rate = 1000 Hz'"
        )
    value *= 1000.0 if unit == "khz" else 1.0
    if not (math.isfinite(value) and value > 0):
        raise InputError(f"{where}, line {lineno}: the rate {value!r} Hz must be a positive number")
    return value


def _parse_columns(line: str, where: str, lineno: int, rate: float | None) -> list[str]:
    if re.fullmatch(r"[\s0-9eE.+\-,;\t]+", line) and any(ch.isdigit() for ch in line):
        raise InputError(
            f"{where}, line {lineno}: missing header row; the first line must name the columns "
            "'t,acc' (or 'acc' after a '# rate = ... Hz' line)"
        )
    if ";" in line or "\t" in line:
        raise InputError(f"{where}, line {lineno}: columns must be separated by commas; header {line!r}")
    roles = []
    for cell in (c.strip() for c in line.split(",")):
        roles.append(_column_role(cell, where, lineno))
    if rate is not None:
        if roles != ["acc"]:
            raise InputError(
                f"{where}, line {lineno}: with a '# rate = ... Hz' line the header must be the single "
                f"column 'acc'; got {line!r} (give either a rate or a time column, not both)"
            )
        return roles
    if roles == ["acc"]:
        raise InputError(
            f"{where}, line {lineno}: one column only ('acc') and no '# rate = ... Hz' line before it; "
            "give a time column ('t,acc') or the sampling rate"
        )
    if sorted(roles) != ["acc", "t"]:
        missing = [r for r in ("t", "acc") if r not in roles]
        raise InputError(
            f"{where}, line {lineno}: header {line!r} must name exactly the columns t (s) and acc "
            f"(m/s^2)" + (f"; missing: {', '.join(missing)}" if missing else "; duplicated column")
        )
    return roles


def _column_role(cell: str, where: str, lineno: int) -> str:
    m = _COLUMN.match(cell)
    base = m.group("base").lower() if m else ""
    if base not in _TIME_NAMES | _ACC_NAMES:
        raise InputError(f"{where}, line {lineno}: unknown column {cell!r}; expected t (s) and acc (m/s^2)")
    unit = (m.group("u1") if m.group("u1") is not None else m.group("u2")) if m else None
    if base in _TIME_NAMES:
        if unit is not None and _norm_unit(unit) not in _TIME_UNITS:
            raise InputError(f"{where}, line {lineno}: column {cell!r}: time must be in seconds (t or t [s])")
        return "t"
    if unit is not None and _norm_unit(unit) not in _ACC_UNITS:
        raise InputError(
            f"{where}, line {lineno}: column {cell!r}: units unclear or not m/s^2; the acceleration "
            "must be in m/s^2 (header acc or acc [m/s^2]); convert g with 1 g = 9.80665 m/s^2"
        )
    return "acc"


def _norm_unit(u: str) -> str:
    return u.strip().lower().replace(" ", "").replace("²", "^2").replace("**", "^")


def _read_numbers(p: Path, header_line: int, columns: list[str], max_samples: int) -> np.ndarray:
    """The data rows as an (n, ncol) float array, read in chunks; on any bad cell, the exact line is found."""
    import pandas as pd

    ncol = len(columns)
    chunks, total = [], 0
    try:
        # one spare column: a row with too many values shows up in it instead of shifting into an index
        with pd.read_csv(
            p,
            header=None,
            skiprows=header_line,
            names=list(range(ncol + 1)),
            index_col=False,
            comment="#",
            skip_blank_lines=True,
            dtype=np.float64,
            chunksize=CHUNK_ROWS,
            engine="c",
            encoding="utf-8",
            encoding_errors="replace",
            skipinitialspace=True,
        ) as reader:
            for chunk in reader:
                arr = chunk.to_numpy(dtype=np.float64)
                if not (np.all(np.isfinite(arr[:, :ncol])) and np.all(np.isnan(arr[:, ncol]))):
                    _find_bad_line(p, header_line, columns)  # raises with the line
                    raise InputError(f"{p.name}: a non-finite value in the data")  # pragma: no cover
                arr = arr[:, :ncol]
                total += arr.shape[0]
                if total > max_samples:
                    raise InputError(
                        f"{p.name}: more than {max_samples:.3g} samples (stopped reading near data "
                        f"row {total}); split or decimate the file"
                    )
                chunks.append(arr)
    except (ValueError, pd.errors.ParserError) as e:
        if isinstance(e, InputError):
            raise
        _find_bad_line(p, header_line, columns)
        raise InputError(f"{p.name}: cannot read the data: {e}") from None
    if not chunks:
        return np.zeros((0, ncol))
    return np.concatenate(chunks)


def _find_bad_line(p: Path, header_line: int, columns: list[str]) -> None:
    """Scan the data lines for the first malformed one and raise an InputError naming it (only on the error path)."""
    ncol, names = len(columns), ",".join(columns)
    for lineno, line in _data_lines(p, header_line):
        cells = [c.strip() for c in line.split("#", 1)[0].split(",")]
        if len(cells) != ncol:
            raise InputError(
                f"{p.name}, line {lineno}: {len(cells)} value{'s' if len(cells) != 1 else ''} "
                f"{line!r}, expected {ncol} ({names})"
            )
        for name, cell in zip(columns, cells):
            csv_cell(f"{p.name}, line {lineno}", name, cell, line)


def _line_of_row(p: Path, header_line: int, row: int) -> int:
    """1-based file line of the 0-based data row ``row``."""
    for k, (lineno, _) in enumerate(_data_lines(p, header_line)):
        if k == row:
            return lineno
    return -1


def _data_lines(p: Path, header_line: int):
    """(1-based line number, stripped text) of every data line after the header: blank and comment lines skipped."""
    with open(p, encoding="utf-8-sig", errors="replace", newline="") as fh:
        for lineno, raw in enumerate(fh, start=1):
            if lineno <= header_line:
                continue
            line = raw.strip()
            if line and not line.startswith("#"):
                yield lineno, line


def _uniform(t: np.ndarray, acc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A uniform time base: kept when the steps agree to 1e-6 of the median step, else linear resampling onto it."""
    dt = np.diff(t)
    h = float(np.median(dt))
    if np.max(np.abs(dt - h)) <= 1e-6 * h:
        return t[0] + h * np.arange(t.size), acc
    n = int(math.floor((t[-1] - t[0]) / h + 1e-9)) + 1
    tu = t[0] + h * np.arange(n)
    return tu, np.interp(tu, t, acc)


__all__ = ["read_floor_csv", "MAX_SAMPLES"]
