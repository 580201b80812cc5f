"""The command line reads as one tool: `--version`, `-h` everywhere, every option's default in
its help, the strategies from the registry (so a new one shows up by itself)."""

from __future__ import annotations

import os
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

import pytest

from mazebot.plugins import DEFAULT_STRATEGY, strategy_names

COMMANDS = ["run", "bench", "bound", "slam", "monitor", "world random", "world import",
            "world show", "ros explore", "ros sim", "ros files"]  # fmt: skip


def mazebot(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "COLUMNS": "250", "NO_COLOR": "1"}  # no wrapping inside the table
    return subprocess.run(
        [sys.executable, "-m", "mazebot", *args], cwd=cwd, capture_output=True, text=True,
        timeout=120, env=env,
    )  # fmt: skip


def test_version_and_short_help(tmp_path: Path) -> None:
    p = mazebot("--version", cwd=tmp_path)
    assert p.returncode == 0 and p.stdout.strip() == f"mazebot {version('mazebot')}"
    p = mazebot("-h", cwd=tmp_path)
    assert p.returncode == 0
    for cmd in ("run", "slam", "monitor", "world", "ros"):
        assert f"│ {cmd} " in p.stdout


@pytest.fixture(scope="module")
def helps() -> dict[str, str]:
    """Every command's `-h`, in-process through the same typer app (start-up paid once)."""
    from typer.testing import CliRunner

    from mazebot.cli import _register, app

    _register()
    runner = CliRunner()
    out = {}
    for command in COMMANDS:
        r = runner.invoke(app, [*command.split(), "-h"], env={"COLUMNS": "250", "NO_COLOR": "1"})
        assert r.exit_code == 0, r.output
        out[command] = r.output
    return out


@pytest.mark.parametrize("command", COMMANDS)
def test_every_option_shows_its_default(helps: dict[str, str], command: str) -> None:
    rows = [r for r in helps[command].splitlines() if r.lstrip("│ *").startswith("--")]
    assert rows
    for row in rows:
        if "--help" not in row:
            assert "[default:" in row or "[required]" in row, row


def test_strategies_listed_from_the_registry(helps: dict[str, str]) -> None:
    for command in ("run", "ros explore"):
        (row,) = [r for r in helps[command].splitlines() if "--strategy" in r]
        assert " | ".join(strategy_names()) in row and "frontier" in row
        assert f"[default: ({DEFAULT_STRATEGY})]" in row
    (row,) = [r for r in helps["ros explore"].splitlines() if "--mapper" in r]
    assert "[default: (slam)]" in row
    # bench takes lists: every name, and the same defaults as run
    (row,) = [r for r in helps["bench"].splitlines() if "--strategies" in r]
    assert " | ".join(strategy_names()) in row and f"[default: ({DEFAULT_STRATEGY})]" in row
    (row,) = [r for r in helps["bench"].splitlines() if "--mappers" in r]
    assert "[default: (slam)]" in row
