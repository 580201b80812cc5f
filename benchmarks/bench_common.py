"""Shared bits of the benchmark scripts (run them as `python benchmarks/NAME.py`)."""

from __future__ import annotations

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def shared_dir() -> Path:
    """The shared data (public SLAM logs, course worlds): MAZEBOT_SHARED, else ../shared."""
    env = os.environ.get("MAZEBOT_SHARED")
    return Path(env) if env else ROOT.parent / "shared"


def parse_seeds(text: str) -> list[int]:
    """'1-20', '1,4,7' or a mix ('1-3,9') → the list of seeds ('' → none); the parser of
    `mazebot bench`, with ValueError for argparse."""
    from mazebot.bench.worlds import parse_seeds as bench_seeds
    from mazebot.errors import ConfigError

    if not text.strip():
        return []
    try:
        return bench_seeds(text)
    except ConfigError as err:
        raise ValueError(str(err)) from None
