"""Worlds: the contest maze model, world files, Gazebo SDF import, random mazes, rasters.

The model is imported eagerly (the simulator needs only it); the file, SDF, generator and
picture functions load on first use, so `import mazebot.world` stays light.
"""

from __future__ import annotations

from typing import Any

from mazebot.world.model import (
    ROBOT_RADIUS_M,
    Box,
    Cylinder,
    Obstacle,
    World,
    distance_to_obstacles,
)

_LAZY = {
    "load_world": "mazebot.world.io",
    "save_world": "mazebot.world.io",
    "world_from_dict": "mazebot.world.io",
    "load_sdf": "mazebot.world.sdf",
    "random_world": "mazebot.world.random_maze",
    "random_start": "mazebot.world.random_maze",
    "render_world": "mazebot.world.render",
    "draw_world": "mazebot.world.render",
    "unreachable_free_cells": "mazebot.world.cspace",
}

__all__ = [
    "ROBOT_RADIUS_M",
    "Box",
    "Cylinder",
    "Obstacle",
    "World",
    "distance_to_obstacles",
    *_LAZY,
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'mazebot.world' has no attribute {name!r}")
