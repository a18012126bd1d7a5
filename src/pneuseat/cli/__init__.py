"""The ``pneuseat`` command: it parses arguments and calls the public API, nothing more.

Output discipline: results go to stdout (a rich table, or JSON with ``--json``, or raw TOML), progress and status
go to stderr. A bad input prints one line ``error: <message>`` on stderr and exits with code 2; an unexpected
failure prints one line and exits with 1 (set ``PNEUSEAT_DEBUG=1`` for the traceback). Usage errors (a missing
or unknown option, a value that is not a number) are one line ``error: ...`` too (:func:`main`). Every bad input
is refused before any work is done, and a command writes its files into a hidden staging folder inside ``--out``
that is renamed into place only when the run is complete: a failed run leaves no file that looks like a result.
docs/errors.md lists the bad inputs and their messages (tests/integration/test_errors_table.py checks them).

One module per group of commands: :mod:`.run` (simulate, transmissibility, study), :mod:`.bench` (evaluate,
compare, damping), :mod:`.design` (tune, stability), :mod:`.fit` (fit), :mod:`.sweep` (sweep, sweep-report),
:mod:`.params` (params show / export), :mod:`.app` (the design page); :mod:`.common` holds what they share
(the option checks on :mod:`pneuseat.validate`, the output staging, JSON output through :mod:`pneuseat.jsonio`,
the consoles, the progress bar and :func:`~.common.guarded`).
This module makes the ``app``, registers the commands and is the entry point (:func:`main`).
"""

from __future__ import annotations

import sys
from typing import NoReturn

import typer

import pneuseat as ps

from . import app as appcmd
from . import bench, design, params, run, sweep
from . import fit as fitting
from .common import EXIT_FAILURE, quiet_stdout

app = typer.Typer(
    help="Simulate an active pneumatic seat suspension (paper eqs 1-13).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
params_app = typer.Typer(help="Show or export a parameter set.", no_args_is_help=True)
app.add_typer(params_app, name="params")


def _version(value: bool):
    if value:
        print(f"pneuseat {ps.__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
):
    """Simulate an active pneumatic seat suspension (paper eqs 1-13)."""


# The commands, in the order of the help: one module per group (run, bench, design, sweep, params).
app.command("simulate")(run.simulate)
app.command("transmissibility")(run.transmissibility)
app.command("evaluate")(bench.evaluate)
app.command("compare")(bench.compare)
app.command("damping")(bench.damping)
app.command("study")(run.study)
app.command("tune")(design.tune)
app.command("fit")(fitting.fit)
app.command("stability")(design.stability)
app.command("sweep")(sweep.sweep)
app.command("sweep-report")(sweep.sweep_report)
app.command("app")(appcmd.serve)
params_app.command("show")(params.show)
params_app.command("export")(params.export)


def _usage_error(err: typer.TyperException) -> int:
    """Print typer's error (a missing or unknown option, a value of the wrong type) as one line ``error: ...`` on
    stderr, with the command's help hint for a usage error; returns its exit code (2 for a usage error)."""
    message = " ".join(err.format_message().split())
    if not message:  # a group called without a command (no_args_is_help): typer has printed its help
        return err.exit_code
    if hasattr(err, "ctx"):  # usage errors carry the context of the command they belong to
        where = err.ctx.command_path if err.ctx is not None else "pneuseat"
        print(f"error: {message} (see '{where} --help')", file=sys.stderr)
    else:
        print(f"error: {message}", file=sys.stderr)
    return err.exit_code


def main(argv: list[str] | None = None) -> NoReturn:
    """Console-script entry point. Usage errors (a missing or unknown option, a value of the wrong type) are one line
    ``error: ...`` on stderr and exit 2, like every other bad input; ``pneuseat CMD --help`` shows the options.

    A reader that closes stdout early (``pneuseat evaluate --help | head -1``) ends the command quietly with exit
    code 1, as Python's documentation recommends for SIGPIPE: stdout is pointed at devnull so that nothing more is
    written to the closed pipe, and no traceback is printed.
    """
    try:
        code = app(args=argv, prog_name="pneuseat", standalone_mode=False)
        sys.stdout.flush()  # a closed pipe shows here, not in the interpreter's own flush at exit
    except BrokenPipeError:
        quiet_stdout()
        sys.exit(EXIT_FAILURE)
    except typer.TyperException as err:
        sys.exit(_usage_error(err))
    except typer.Abort:
        print("error: aborted", file=sys.stderr)
        sys.exit(EXIT_FAILURE)
    sys.exit(code if isinstance(code, int) else 0)
