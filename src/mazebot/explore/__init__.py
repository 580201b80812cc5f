"""Exploration strategies behind one small interface (see `mazebot.explore.base`); the table of
built-in strategies is `mazebot.plugins`."""

from mazebot.explore.base import Observation, Strategy, StrategyOutput

__all__ = ["Observation", "Strategy", "StrategyOutput"]
