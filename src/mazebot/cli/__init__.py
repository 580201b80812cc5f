"""The `mazebot` command line (typer): run, bench, slam, world, monitor, bound.

A thin adapter: it parses options, calls the core and writes outputs. Every error a user can
cause — a `MazebotError` or a usage error (unknown option, bad value) — is printed as one line
`mazebot: error: ...` on stderr with exit code 2; no traceback and no box reaches the user.
`-h`/`--help` everywhere, `--version` at the top.
"""

from __future__ import annotations

import sys

import typer

from mazebot import __version__
from mazebot.errors import MazebotError

app = typer.Typer(
    name="mazebot",
    help="A TurtleBot 2 that explores an unknown maze and maps it on its own.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _register() -> None:
    from mazebot.cli import bench, bound, monitor, ros, run, slam, world

    for mod in (run, bench, world, slam, monitor, ros, bound):
        mod.register(app)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"mazebot {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """mazebot: explore an unknown maze with a TurtleBot 2 and map it (simulated, offline, live)."""


# click's exceptions, from wherever this typer takes click (typer >= 0.22 vendors its own copy)
_ClickException = next(c for c in typer.BadParameter.__mro__ if c.__name__ == "ClickException")
_NoArgsIsHelp = getattr(sys.modules[_ClickException.__module__], "NoArgsIsHelpError", None)


def _usage_line(err: Exception) -> str:
    """A click usage error as the one-line `mazebot: error:` style of every other error."""
    msg = " ".join(err.format_message().split()).rstrip(".")
    ctx = getattr(err, "ctx", None)
    hint = f"; see '{ctx.command_path} --help'" if ctx is not None else ""
    return f"mazebot: error: {msg}{hint}\n"


def main() -> None:
    _register()
    try:
        code = app(
            prog_name="mazebot", standalone_mode=False
        )  # errors come here, printed in one style below
    except MazebotError as err:
        sys.stderr.write(f"mazebot: error: {err}\n")  # one line, never wrapped
        sys.exit(err.exit_code)
    except _ClickException as err:
        if _NoArgsIsHelp is not None and isinstance(err, _NoArgsIsHelp):
            err.show()  # `mazebot` or a group alone: its help
            sys.exit(0)
        sys.stderr.write(_usage_line(err))
        sys.exit(err.exit_code)
    except (KeyboardInterrupt, typer.Abort):
        sys.exit(130)
    sys.exit(code if isinstance(code, int) else 0)
