"""The bad inputs of docs/errors.md: one row each (the input, the command that meets it, the word its message must
name), the files the rows need, and the floor files of the size tests.

The rows are run by ``test_errors_table.py`` (which also renders docs/errors.md from them) and some are reused by
``test_errors_robust.py`` and ``test_floor_csv_bounds.py``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from errors_rows_app import rows as app_rows
from errors_rows_fit import rows as fit_rows
from errors_rows_measured import rows as measured_rows

from pneuseat.params import load_params

DOC = Path(__file__).resolve().parents[2] / "docs" / "errors.md"
HUGE_ROWS = 2_000_000
#: test_floor_csv_bounds.py: the peak memory of a run on a HUGE_ROWS-row floor file exceeds that of a run on a
#: SMALL_ROWS-row file (the same command otherwise) by at most HUGE_GROWTH_MB (the rows as float64: 32 MB)
SMALL_ROWS = 20_000
HUGE_GROWTH_MB = 400

SIM = ("simulate", "--duration", "1", "--on-at", "0.5", "--no-plots", "--out", "out")
TRANS = ("transmissibility", "--points", "3", "--out", "out")
EVAL = ("evaluate", "--duration", "10", "--controllers", "passive", "--out", "out")
DAMP = ("damping", "--points", "5", "--controllers", "passive")
SWEEP = ("sweep", "study.toml", "--out", "out", "--workers", "1")


def plus(base: tuple[str, ...], *extra: str) -> tuple[str, ...]:
    """``base`` with the options of ``extra`` set: an option already in ``base`` gets the new value in place (so the
    command line shows each option once), a new one is appended; an option not followed by a value is a flag."""
    args = list(base)
    i = 0
    while i < len(extra):
        opt = extra[i]
        has_value = i + 1 < len(extra) and not extra[i + 1].startswith("--")
        if opt in args and has_value:
            args[args.index(opt) + 1] = extra[i + 1]
        else:
            args += [opt, extra[i + 1]] if has_value else [opt]
        i += 2 if has_value else 1
    return tuple(args)


def huge_csv(path: Path, rows: int = HUGE_ROWS, bad_last: bool = False) -> None:
    """A measured floor of ``rows`` samples at 1 kHz (34 MB for 2e6), optionally with a NaN in its last row."""
    t = np.arange(rows) / 1000.0
    a = np.sin(2 * np.pi * 1.5 * t)
    if bad_last:
        a[-1] = np.nan
    with open(path, "w") as fh:
        fh.write("t,acc\n")
        fh.write("\n".join(f"{x:.3f},{y:.5f}" for x, y in zip(t.tolist(), a.tolist())))
        fh.write("\n")


def sine_csv(seconds: float, rate: float = 100.0) -> str:
    t = np.arange(int(seconds * rate) + 1) / rate
    return "t,acc\n" + "".join(f"{x:.4f},{np.sin(2 * np.pi * 2 * x):.5f}\n" for x in t)


STUDY_SINE = "[[excitations]]\nsine = 2.0\nduration = 10\n"
#: The shipped valve's supply-port areas, m^2 (a row makes them 10,000 times wider than any valve's)
PAPER_SUPPLY_AREA = tuple(load_params("paper").valve.supply_area)
#: The shipped valve's supply-port conductances and voltage points, and a [valve] section selecting ISO 6358
PAPER_SUPPLY_C = tuple(load_params("paper").valve.supply_conductance)
PAPER_VOLTAGE = tuple(load_params("paper").valve.voltage)
ISO = '[valve]\nmodel = "iso6358"\n'


@dataclass(frozen=True)
class Row:
    group: str  # the doc's section
    what: str  # the bad input, in words
    args: tuple[str, ...]  # after `pneuseat`
    needle: str  # what the message must name
    files: dict = field(default_factory=dict)  # name -> text, bytes, or a function(path) writing the file
    out: str | None = "out"  # the --out folder that must get no new file

    @property
    def slug(self) -> str:
        return re.sub(r"[^a-z0-9]+", "-", f"{self.group} {self.what}".lower()).strip("-")[:80]


P, C, CSV, S = "parameter file", "command line", "floor CSV (evaluate --floor-csv)", "study file (pneuseat sweep)"


def _param(what, text, needle, name="set.toml", **kw):
    files = {name: text} if text is not None else {}
    return Row(P, what, plus(SIM, "--params", name), needle, files, **kw)


def _csv(what, text, needle, name, extra=()):
    files = {name: text} if text is not None else {}
    return Row(CSV, what, plus(EVAL, *extra, "--floor-csv", name), needle, files)


def _study(what, text, needle, **kw):
    files = {"study.toml": text} if text is not None else {}
    files.update(kw.pop("files", {}))
    return Row(S, what, kw.pop("args", SWEEP), needle, files, **kw)


ROWS: list[Row] = [
    # --- parameter files ----------------------------------------------------------------------------------------
    _param("unknown key", "[seat]\nmas = 80.0\n", "seat.mas"),
    _param("unknown section", "[seet]\nmass = 80.0\n", "[seet]"),
    _param("a section given as a single value", "seat = 80.0\n", "[seat]"),
    _param("wrong type: text for a number", '[seat]\nmass = "heavy"\n', "seat.mass"),
    _param("wrong type: true/false for a number", "[seat]\nmass = true\n", "seat.mass"),
    _param("wrong type: a list for a number", "[seat]\nmass = [80.0, 90.0]\n", "seat.mass"),
    _param(
        "unit comment contradicts the schema (`# unit | source` form)",
        "[seat]\nmass = 80000.0  # g | weighed\n",
        "seat.mass",
    ),
    _param(
        "unit comment contradicts the schema (bare unit)",
        "[cylinder]\ndead_volume = 300.0  # cm^3\n",
        "cylinder.dead_volume",
    ),
    _param("a dimensionless value marked %", "[cylinder]\nride_position = 50  # %\n", "cylinder.ride_position"),
    _param("out of range", "[seat]\nmass = 600.0\n", "seat.mass"),
    _param("negative mass", "[seat]\nmass = -80.0\n", "seat.mass"),
    _param("an absurd gain", "[pid]\nkp = 1e300\n", "pid.kp"),
    _param("an absurd supply pressure", "[supply]\npressure = 1e300\n", "supply.pressure"),
    _param("a temperature a seat's air cannot have", "[supply]\ntemperature = 5000.0\n", "supply.temperature"),
    _param(
        "a valve port wider than any valve's",
        "[valve]\nsupply_area = [" + ", ".join(f"{1e4 * a:g}" for a in PAPER_SUPPLY_AREA) + "]\n",
        "valve.supply_area",
    ),
    _param("a derivative filter faster than any controller", "[pid]\nderivative_filter = 1e-12\n", "derivative_filter"),
    _param("NaN", "[seat]\nmass = nan\n", "seat.mass"),
    _param("infinite", "[cylinder]\nviscous = inf\n", "cylinder.viscous"),
    _param(
        "geometry: min_length below the half link (oblique cylinder)",
        "[cylinder]\nmin_length = 0.25\n",
        "cylinder.min_length",
    ),
    _param("geometry: min_length does not allow the stroke", "[cylinder]\nstroke = 0.5\n", "cylinder.stroke"),
    _param("geometry: stroke longer than the scissor link", "[cylinder]\nstroke = 0.7\n", "cylinder.stroke"),
    _param("geometry: bumpers take the stroke", "[cylinder]\nbumper_length = 0.02\n", "cylinder.bumper_length"),
    _param("ride height inside an end-stop bumper", "[cylinder]\nride_position = 0.05\n", "cylinder.ride_position"),
    _param("supply below the atmosphere", "[supply]\npressure = 9.0e4\n", "supply.pressure"),
    _param("a supply that cannot hold the seat", "[supply]\npressure = 1.5e5\n", "supply.pressure"),
    _param("a spring that lifts the seat alone", "[seat]\nmass = 20.0\n", "spring.stiffness"),
    _param("valve tables of unequal length", "[valve]\nvoltage = [0.0, 10.0]\n", "valve.voltage"),
    _param("not valid TOML", "[seat\nmass = 80.0\n", "set.toml"),
    _param("not a text file", b"\x89PNG\r\n\x1a\n\x00\x00\xff\xfe", "set.toml"),
    _param("missing file", None, "absent.toml", name="absent.toml"),
    _param("base names no set", 'base = "nothing"\n[seat]\nmass = 80.0\n', "base"),
    _param("base names the file itself", 'base = "set.toml"\n', "base"),
    _param("sensor noise on a continuous controller", "[control]\nnoise_pressure = 100.0\n", "control.noise_pressure"),
    _param("unknown valve dynamics", '[control]\nvalve_dynamics = "third-order"\n', "control.valve_dynamics"),
    _param("levelling mode not on/off", '[levelling]\nmode = "yes"\n', "levelling.mode"),
    _param(
        "self-tuning forgetting factor above 1", "[selftuning]\nforgetting_mass = 1.5\n", "selftuning.forgetting_mass"
    ),
    Row(
        P,
        "params show of a bad file",
        ("params", "show", "set.toml"),
        "seat.mas",
        {"set.toml": "[seat]\nmas = 1\n"},
        out=None,
    ),
    # --- command line -------------------------------------------------------------------------------------------
    Row(C, "negative duration", plus(SIM, "--duration", "-1"), "--duration"),
    Row(C, "zero duration", plus(SIM, "--duration", "0"), "--duration"),
    Row(C, "a run too long to keep in memory", plus(SIM, "--duration", "1e9"), "--duration"),
    Row(C, "unknown controller", plus(SIM, "--controller", "hinf"), "--controller"),
    Row(C, "frequency 0", plus(SIM, "--freq", "0"), "--freq"),
    Row(C, "negative frequency", plus(SIM, "--freq", "-2"), "--freq"),
    Row(C, "NaN frequency", plus(SIM, "--freq", "nan"), "--freq"),
    Row(C, "a frequency that is not a number", plus(SIM, "--freq", "abc"), "--freq"),
    Row(C, "a frequency the samples cannot show", plus(SIM, "--freq", "600"), "--freq"),
    Row(C, "negative amplitude", plus(SIM, "--accel-amp", "-1"), "--accel-amp"),
    Row(
        C,
        "conflicting options: both amplitudes",
        plus(SIM, "--accel-amp", "1", "--disp-amp", "0.005"),
        "--accel-amp",
    ),
    Row(C, "switch-on after the end of the run", plus(SIM, "--on-at", "5"), "--on-at"),
    Row(C, "negative switch-on time", plus(SIM, "--on-at", "-1"), "--on-at"),
    Row(C, "--rtol out of range (too loose)", plus(SIM, "--rtol", "0.5"), "--rtol"),
    Row(C, "--rtol out of range (zero)", plus(SIM, "--rtol", "0"), "--rtol"),
    Row(C, "conflicting options: --accurate and --rtol", plus(SIM, "--accurate", "--rtol", "1e-7"), "--accurate"),
    Row(C, "output rate 0", plus(SIM, "--output-rate", "0"), "--output-rate"),
    Row(C, "a missing --out", ("simulate", "--duration", "1"), "--out", out=None),
    Row(
        C,
        "--out is a file",
        ("simulate", "--duration", "1", "--on-at", "0.5", "--out", "taken.txt"),
        "--out",
        {"taken.txt": "not a folder\n"},
        out=None,
    ),
    Row(C, "unknown option", plus(SIM, "--speed", "3"), "--speed"),
    Row(C, "unknown command", ("simulat", "--duration", "1"), "simulat", out=None),
    Row(C, "--set of an unknown parameter", plus(SIM, "--set", "seat.mas=80"), "seat.mas"),
    Row(C, "--set out of range", plus(SIM, "--set", "seat.mass=-3"), "seat.mass"),
    Row(C, "--set without a value", plus(SIM, "--set", "seat.mass"), "--set"),
    Row(C, "--set of text that is no value", plus(SIM, "--set", "seat.mass=[80"), "--set"),
    Row(C, "--set naming a parameter twice", SIM + ("--set", "seat.mass=80", "--set", "seat.mass=90"), "twice"),
    Row(C, "--set breaking a cross-field check", plus(SIM, "--set", "supply.pressure=1e5"), "supply.pressure"),
    Row(C, "transmissibility: frequency 0", plus(TRANS, "--fmin", "0"), "--fmin"),
    Row(C, "transmissibility: --fmin above --fmax", plus(TRANS, "--fmin", "5", "--fmax", "2"), "--fmax"),
    Row(C, "transmissibility: too few points", plus(TRANS, "--points", "2"), "--points"),
    Row(C, "transmissibility: too many points", plus(TRANS, "--points", "5000"), "--points"),
    Row(C, "transmissibility: unknown method", plus(TRANS, "--method", "cubic"), "--method"),
    Row(
        C,
        "transmissibility: unknown controller in the list",
        plus(TRANS, "--controllers", "passive,hinf"),
        "--controllers",
    ),
    Row(C, "transmissibility: empty controller list", plus(TRANS, "--controllers", ","), "--controllers"),
    Row(C, "transmissibility: a negative amplitude in the list", plus(TRANS, "--accel-amp", "1,-3"), "--accel-amp"),
    Row(C, "transmissibility: a missing --out", ("transmissibility", "--points", "3"), "--out", out=None),
    Row(C, "evaluate: no input", EVAL, "--input"),
    Row(C, "evaluate: unknown input class", plus(EVAL, "--input", "EM99"), "--input"),
    Row(C, "evaluate: run shorter than 10 s", plus(EVAL, "--input", "EM3", "--duration", "5"), "--duration"),
    Row(C, "evaluate: run longer than 8 h", plus(EVAL, "--input", "EM3", "--duration", "1e6"), "--duration"),
    Row(C, "evaluate: unknown road class", plus(EVAL, "--road", "Z", "--speed-kmh", "10"), "--road"),
    Row(C, "evaluate: --road without --speed-kmh", plus(EVAL, "--road", "C"), "--speed-kmh"),
    Row(C, "evaluate: speed 0", plus(EVAL, "--road", "C", "--speed-kmh", "0"), "--speed-kmh"),
    Row(C, "evaluate: negative seed", plus(EVAL, "--input", "EM3", "--seed", "-1"), "--seed"),
    Row(C, "evaluate: unknown operator model", plus(EVAL, "--input", "EM3", "--operator", "robot"), "--operator"),
    Row(
        C,
        "evaluate: a controller twice",
        plus(EVAL, "--input", "EM3", "--controllers", "pid,pid"),
        "--controllers",
    ),
    Row(C, "evaluate: a road input faster than 200 km/h", plus(EVAL, "--input", "road:C@300kmh"), "--input"),
    Row(C, "damping: unknown load", plus(DAMP, "--load", "giant"), "--load", out=None),
    Row(C, "damping: too few points", plus(DAMP, "--points", "3"), "--points", out=None),
    Row(
        C,
        "damping: stroke fraction above 1",
        plus(DAMP, "--stroke-fraction", "1.5"),
        "--stroke-fraction",
        out=None,
    ),
    Row(C, "study: too few points", ("study", "--out", "out", "--points", "2"), "--points"),
    Row(C, "tune: a negative seed", ("tune", "--seeds", "1,-2", "--out", "out"), "--seeds"),
    Row(C, "stability: unknown valve-kink rule", ("stability", "--kink", "cubic"), "--kink", out=None),
    Row(
        C,
        "stability: a parameter the linearisation does not see",
        ("stability", "--controller", "selftuning", "--gains", "natural_frequency,sample_period", "--out", "out"),
        "selftuning.sample_period",
    ),
    Row(
        C,
        "stability: a gain of another controller",
        ("stability", "--controller", "skyhook", "--gains", "damping,pid.kp", "--out", "out"),
        "pid.kp",
    ),
    Row(
        P,
        "stability: an LQR design without a solution",
        ("stability", "--controller", "lqr", "--params", "set.toml", "--out", "out"),
        "command_weight",
        {"set.toml": "[lqr]\ncommand_weight = 1e-300\n"},
    ),
    Row(C, "study: --out is a file", ("study", "--out", "taken.txt"), "--out", {"taken.txt": "x\n"}, out=None),
    Row(C, "sweep: no worker", plus(SWEEP, "--workers", "0"), "--workers", {"study.toml": STUDY_SINE}),
    Row(C, "sweep-report: --top 0", ("sweep-report", "out", "--top", "0"), "--top"),
    Row(C, "sweep-report: not a sweep folder", ("sweep-report", "out"), "out", {"out/notes.txt": "x\n"}),
    # --- floor CSV ----------------------------------------------------------------------------------------------
    _csv("empty file", "", "empty.csv", "empty.csv"),
    _csv("header only", "t,acc\n", "header.csv", "header.csv"),
    _csv("one column and no rate", "acc\n0.1\n0.2\n", "onecol.csv", "onecol.csv"),
    _csv("text in a number column", "t,acc\n0,0.1\n0.01,abc\n0.02,0.3\n", "text.csv", "text.csv"),
    _csv("non-monotonic time", "t,acc\n0,0.1\n0.02,0.2\n0.01,0.3\n", "nonmono.csv", "nonmono.csv"),
    _csv("repeated time", "t,acc\n0,0.1\n0.01,0.2\n0.01,0.3\n", "repeat.csv", "repeat.csv"),
    _csv("NaN", "t,acc\n0,0.1\n0.01,nan\n0.02,0.3\n", "nan.csv", "nan.csv"),
    _csv("infinite value", "t,acc\n0,0.1\n0.01,inf\n0.02,0.3\n", "inf.csv", "inf.csv"),
    _csv("acceleration in g", "t,acc [g]\n0,0.1\n0.01,0.2\n", "g.csv", "g.csv"),
    _csv("semicolon-separated", "t;acc\n0;0.1\n0.01;0.2\n", "semi.csv", "semi.csv"),
    _csv("no header row", "0,0.1\n0.01,0.2\n", "nohdr.csv", "nohdr.csv"),
    _csv("a row with three values", "t,acc\n0,0.1\n0.01,0.2,0.3\n", "extra.csv", "extra.csv"),
    _csv("a rate without a unit", "# rate = 1000\nacc\n0.1\n0.2\n", "rate.csv", "rate.csv"),
    _csv("missing file", None, "absent.csv", "absent.csv"),
    _csv("a file shorter than --duration", sine_csv(20.0), "short.csv", "short.csv", extra=("--duration", "60")),
    _csv(
        f"a huge file ({HUGE_ROWS:.0e} rows) with a NaN in its last row",
        lambda p: huge_csv(p, bad_last=True),
        "huge.csv",
        "huge.csv",
    ),
    # --- study files --------------------------------------------------------------------------------------------
    _study("unknown key", 'controlers = ["pid"]\n' + STUDY_SINE, "controlers"),
    _study("unknown parameter in [vary]", STUDY_SINE + '[vary]\n"seat.mas" = [80.0, 90.0]\n', "seat.mas"),
    _study("a [vary] value out of range", STUDY_SINE + '[vary]\n"seat.mass" = [80.0, 600.0]\n', "seat.mass"),
    _study(
        "a [vary] range reaching out of range",
        STUDY_SINE + '[sampling]\nmethod = "lhs"\nn = 4\n[vary]\n"seat.mass" = { min = 60.0, max = 600.0 }\n',
        "seat.mass",
    ),
    _study("bad metric", 'metrics = ["comfortness"]\n' + STUDY_SINE, "comfortness"),
    _study("unknown controller", 'controllers = ["hinf"]\n' + STUDY_SINE, "hinf"),
    _study("bad sampling method", STUDY_SINE + '[sampling]\nmethod = "sobol"\n', "sampling.method"),
    _study(
        "sampling without n",
        STUDY_SINE + '[sampling]\nmethod = "lhs"\n[vary]\n"seat.mass" = { min = 60.0, max = 100.0 }\n',
        "sampling.n",
    ),
    _study(
        "a range on a grid without steps",
        STUDY_SINE + '[vary]\n"seat.mass" = { min = 60.0, max = 100.0 }\n',
        "seat.mass",
    ),
    _study("unknown input class", '[[excitations]]\ninput = "EM99"\n', "EM99"),
    _study("both an input and a sine", '[[excitations]]\ninput = "EM3"\nsine = 2.0\n', "excitations[0]"),
    _study("run shorter than 10 s", "[[excitations]]\nsine = 2.0\nduration = 5\n", "duration"),
    _study("run longer than 8 h", '[[excitations]]\ninput = "EM3"\nduration = 1e6\n', "duration"),
    _study(
        "a CSV input with a NaN",
        '[[excitations]]\ninput = "nan.csv"\nduration = 10\n',
        "nan.csv",
        files={"nan.csv": "t,acc\n0,0.1\n0.01,nan\n0.02,0.3\n"},
    ),
    _study("not valid TOML", "[[excitations]\nsine = 2.0\n", "study.toml"),
    _study("missing file", None, "absent.toml", args=("sweep", "absent.toml", "--out", "out")),
    _study(
        "--out holds another study's results",
        STUDY_SINE,
        "--out",
        files={"out/sweep.json": '{"fingerprint": "0000000000000000"}'},
    ),
    _study(
        "sampling.n of 0",
        STUDY_SINE + '[sampling]\nmethod = "lhs"\nn = 0\n[vary]\n"seat.mass" = { min = 60.0, max = 90.0 }\n',
        "sampling.n",
    ),
    _study(
        "sampling.n not an integer",
        STUDY_SINE + '[sampling]\nmethod = "lhs"\nn = 4.5\n[vary]\n"seat.mass" = { min = 60.0, max = 90.0 }\n',
        "sampling.n",
    ),
    _study("a grid of one step", STUDY_SINE + '[vary]\n"seat.mass" = { min = 60.0, max = 90.0, steps = 1 }\n', "steps"),
    _study("a controller named twice", 'controllers = ["pid", "pid"]\n' + STUDY_SINE, "controllers"),
    _study("a negative seed", "[[excitations]]\nsine = 2.0\nduration = 10\nseed = -1\n", "seed"),
    _study("a sine of 0 Hz", "[[excitations]]\nsine = 0.0\nduration = 10\n", "sine"),
    _study("text for a number", '[[excitations]]\nsine = 2.0\nduration = "long"\n', "duration"),
    # --- supply (issue 15, item 4: tank, compressor, regulator) -------------------------------------------------
    _param("a supply tank of no volume", "[supply]\ntank_volume = 0.0\n", "supply.tank_volume"),
    _param("a supply tank of negative volume", "[supply]\ntank_volume = -0.01\n", "supply.tank_volume"),
    _param(
        "compressor cut-in not below cut-out",
        "[supply]\ncut_in = 7.0e5\ncut_out = 6.0e5\n",
        "supply.cut_in",
    ),
    _param("compressor cut-out above 100 bar", "[supply]\ncut_out = 2.0e7\n", "supply.cut_out"),
    _param("a regulator below the atmosphere", "[supply]\nregulator_pressure = 9.0e4\n", "supply.regulator_pressure"),
    _param(
        "a regulator that cannot hold the seat", "[supply]\nregulator_pressure = 1.5e5\n", "supply.regulator_pressure"
    ),
    # --- the ISO 6358 valve (valve.model = "iso6358") -------------------------------------------------------------
    _param("ISO 6358 critical ratio b outside (0, 1)", ISO + "critical_ratio = 1.2\n", "valve.critical_ratio"),
    _param("ISO 6358 subsonic index m outside (0, 1]", ISO + "subsonic_index = 0.0\n", "valve.subsonic_index"),
    _param(
        "a negative sonic conductance",
        ISO + "supply_conductance = [" + ", ".join(f"{c:g}" for c in PAPER_SUPPLY_C[:-1]) + ", -1e-8]\n",
        "valve.supply_conductance",
    ),
    _param(
        "a conductance table of the wrong length", ISO + "exhaust_conductance = [2e-8, 0.0]\n", "exhaust_conductance"
    ),
    _param(
        "valve voltages not increasing",
        "[valve]\nvoltage = ["
        + ", ".join(f"{u:g}" for u in PAPER_VOLTAGE[:3] + PAPER_VOLTAGE[3:5][::-1] + PAPER_VOLTAGE[5:])
        + "]\n",
        "valve.voltage",
    ),
    _param("unknown conductance unit", ISO + 'conductance_unit = "l/min"\n', "valve.conductance_unit"),
    _param("a dead band wider than the command range", ISO + "dead_band = 10.0\n", "valve.dead_band"),
    _param("a dead band on the area valve", "[valve]\ndead_band = 0.5\n", "valve.dead_band"),
    # --- the hydraulic damper ([damper], issue 15) ------------------------------------------------------------
    _param(
        "damper: a blow-off below zero velocity",
        '[damper]\nmodel = "table"\nrebound_blowoff_velocity = -0.1\n',
        "damper.rebound_blowoff_velocity",
    ),
    _param(
        "damper: a blow-off at zero velocity",
        '[damper]\nmodel = "table"\ncompression_blowoff_velocity = 0.0\n',
        "damper.compression_blowoff_velocity",
    ),
    _param(
        "damper: a force table that decreases",
        '[damper]\nmodel = "table"\nrebound_force = [0.0, 120.0, 100.0, 380.0, 600.0]\n',
        "damper.rebound_force",
    ),
    _param(
        "damper: a negative force in a table",
        '[damper]\nmodel = "table"\ncompression_force = [0.0, -60.0, 110.0, 190.0, 300.0]\n',
        "damper.compression_force",
    ),
    _param(
        "damper: velocities that do not increase",
        '[damper]\nmodel = "table"\ncompression_velocity = [0.0, 0.1, 0.05, 0.2, 0.4]\n',
        "damper.compression_velocity",
    ),
    _param(
        "damper: a table not starting at 0 m/s",
        '[damper]\nmodel = "table"\nrebound_velocity = [0.01, 0.05, 0.1, 0.2, 0.4]\n',
        "damper.rebound_velocity",
    ),
    _param(
        "damper: tables of unequal length",
        '[damper]\nmodel = "table"\nrebound_velocity = [0.0, 0.1, 0.4]\n',
        "damper.rebound_velocity",
    ),
    _param(
        "damper: a negative coefficient", '[damper]\nmodel = "linear"\ncoefficient = -1500.0\n', "damper.coefficient"
    ),
    # --- the hose between valve and chamber ([line], issue 15) ---
    _param("a hose of zero diameter", "[line]\nlength = 2.0\ninner_diameter = 0.0\n", "line.inner_diameter"),
    _param("a hose of negative length", "[line]\nlength = -1.0\n", "line.length"),
    _param("a hose of no segments", "[line]\nlength = 2.0\nsegments = 0\n", "line.segments"),
    _param("a hose of too many segments", "[line]\nlength = 2.0\nsegments = 33\n", "line.segments"),
    # the auxiliary reservoir (issue 15 item 3)
    _param("a reservoir of negative volume", "[reservoir]\nvolume = -0.001\n", "reservoir.volume"),
    _param(
        "a reservoir without an orifice",
        "[reservoir]\nvolume = 0.001\norifice_diameter = 0.0\n",
        "reservoir.orifice_diameter",
    ),
    _param(
        "a reservoir orifice of negative diameter",
        "[reservoir]\nvolume = 0.001\norifice_diameter = -0.004\n",
        "reservoir.orifice_diameter",
    ),
    _param(
        "a reservoir that evens out with the chamber in nanoseconds",
        "[reservoir]\nvolume = 1e-9\n",
        "reservoir.volume",
    ),
    # --- the air spring ([actuator], physics/air_spring.py) -----------------------------------------------------
    _param(
        "air spring heights not increasing",
        "[actuator]\nheight = [0.10, 0.16, 0.13]\neffective_area = [5e-3, 5e-3, 5e-3]\nvolume = [3e-4, 6e-4, 9e-4]\n",
        "actuator.height",
    ),
    _param(
        "an air spring's effective area of zero",
        "[actuator]\nheight = [0.10, 0.16, 0.22]\neffective_area = [5e-3, 0.0, 5e-3]\nvolume = [3e-4, 6e-4, 9e-4]\n",
        "actuator.effective_area",
    ),
    _param(
        "an air spring's negative volume",
        "[actuator]\nheight = [0.10, 0.16, 0.22]\neffective_area = [5e-3, 5e-3, 5e-3]\nvolume = [-3e-4, 6e-4, 9e-4]\n",
        "actuator.volume",
    ),
    _param(
        "an air spring's volume falling as it extends",
        "[actuator]\nheight = [0.10, 0.16, 0.22]\neffective_area = [5e-3, 5e-3, 5e-3]\nvolume = [3e-4, 9e-4, 6e-4]\n",
        "actuator.volume",
    ),
    _param(
        "air spring tables of unequal length",
        "[actuator]\nheight = [0.10, 0.16, 0.22]\neffective_area = [5e-3, 5e-3]\nvolume = [3e-4, 6e-4, 9e-4]\n",
        "actuator.effective_area",
    ),
    _param(
        "air spring tables that do not cover the stroke",
        '[actuator]\nkind = "air_spring"\n',
        "actuator.height",
    ),
]

# issue 16: simulate's floor options, evaluate --measured and its seat records, the damping test's reduced mass
ROWS += measured_rows(Row, plus, SIM, EVAL, DAMP, C)  # noqa: E305
ROWS += fit_rows(Row, plus, C)
ROWS += app_rows(Row, plus, C)  # issue 17: pneuseat app's options
