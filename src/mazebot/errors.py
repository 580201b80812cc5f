"""Typed errors of mazebot.

Every error a user can cause (a bad world file, bag, config or request) is a `MazebotError`
whose message is one line naming the file, the field and the fix. The CLI prints that line and
exits with code 2; nothing else reaches the user as a traceback.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class MazebotError(Exception):
    """A user-facing error: ``str(err)`` is the single line shown to the user."""

    exit_code = 2


class WorldError(MazebotError):
    """A world file (YAML or Gazebo SDF) is malformed."""


class ConfigError(MazebotError):
    """A configuration file or option is malformed."""


class BagError(MazebotError):
    """A recorded log (ROS bag, CARMEN log) cannot be read."""


class RunError(MazebotError):
    """A run directory or recording is missing or malformed."""


def did_you_mean(name: str, valid: Iterable[str]) -> str:
    """Return `` (did you mean 'x'?)`` for the closest valid name, or ``''``."""
    close = difflib.get_close_matches(name, list(valid), n=1, cutoff=0.5)
    return f" (did you mean '{close[0]}'?)" if close else ""
