"""`mazebot world` (stub; its owner fills it in)."""

from __future__ import annotations

import typer


def register(app: typer.Typer) -> None:
    """Add the `world` command(s) to the top-level app."""
