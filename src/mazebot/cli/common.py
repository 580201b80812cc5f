"""What several commands share: the --out check and the progress bar of a long job.

`check_out_dir` refuses, before anything runs or is written, an --out that is a file or holds
files of an earlier run (unless --force), and creates the directory; `progress_bar` is the bar
of `bench` and `slam` (label, bar, done/total, the command's own detail, elapsed, ETA).
"""

from __future__ import annotations

from pathlib import Path

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

from mazebot.errors import ConfigError


def check_out_dir(out: Path, force: bool, earlier: str = "run") -> None:
    """Refuse an --out that is a file or already holds an earlier `earlier` (unless `force`);
    create the directory. One-line errors (exit 2), raised before any work starts."""
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out: {out} is a file; give a directory (a new one is created)")
    if out.is_dir() and any(out.iterdir()) and not force:
        raise ConfigError(
            f"--out: {out} already holds files (an earlier {earlier}?); give a new directory, "
            "or pass --force to overwrite"
        )
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise ConfigError(
            f"--out: cannot create {out} ({err.strerror or err}); give a writable directory"
        ) from None


def progress_bar(label: str, detail: str, console: Console, quiet: bool) -> Progress:
    """A rich progress bar: `label` and `detail` are rich templates over the task's fields."""
    return Progress(
        TextColumn(label), BarColumn(), MofNCompleteColumn(), TextColumn(detail),
        TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(), console=console,
        disable=quiet,
    )  # fmt: skip
