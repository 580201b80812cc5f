"""Exploration strategies behind one small interface (see `mazebot.explore.base`)."""

from mazebot.explore.base import (
    Observation,
    Strategy,
    StrategyOutput,
    best_strategy,
    make_strategy,
    register_strategy,
    strategy_names,
)

__all__ = [
    "Observation",
    "Strategy",
    "StrategyOutput",
    "best_strategy",
    "make_strategy",
    "register_strategy",
    "strategy_names",
]
