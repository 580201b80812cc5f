"""The `mazebot` command line (typer): run, bench, slam, world, monitor.

A thin adapter: it parses options, calls the core and writes outputs. Every `MazebotError` is
printed as one line on stderr with exit code 2; no traceback reaches the user.
"""

from __future__ import annotations

import sys

import typer

from mazebot.errors import MazebotError

app = typer.Typer(
    name="mazebot",
    help="A TurtleBot 2 that explores an unknown maze and maps it on its own.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _register() -> None:
    from mazebot.cli import bench, monitor, ros, run, slam, world

    for mod in (run, bench, world, slam, monitor, ros):
        mod.register(app)


@app.callback()
def _root() -> None:
    """mazebot: explore an unknown maze with a TurtleBot 2 and map it (simulated, offline, live)."""


def main() -> None:
    _register()
    try:
        app()  # click's standalone mode: usage errors exit 2 with a one-line message
    except MazebotError as err:
        sys.stderr.write(f"mazebot: error: {err}\n")  # one line, never wrapped
        sys.exit(err.exit_code)
    except KeyboardInterrupt:
        sys.exit(130)
