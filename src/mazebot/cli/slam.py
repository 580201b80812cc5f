"""`mazebot slam` (stub; its owner fills it in)."""

from __future__ import annotations

import typer


def register(app: typer.Typer) -> None:
    """Add the `slam` command(s) to the top-level app."""
