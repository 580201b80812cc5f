"""The world a run uses: a file or a seeded random maze, with its start pose.

One definition for `mazebot run`, `mazebot ros sim` and `mazebot bench`, so a sweep's row is
the run `mazebot run --seed N [--world FILE]` gives. A world without a start gets one drawn
from `numpy.random.default_rng(seed)`; every check is for a robot disc of `radius_m`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mazebot.errors import WorldError
from mazebot.msgs import Pose2D
from mazebot.world.model import ROBOT_RADIUS_M, World


def with_seeded_start(
    world: World, seed: int, radius_m: float = ROBOT_RADIUS_M, source: object = None
) -> World:
    """`world` as is when it has a start, else with a random start drawn from `seed`."""
    from mazebot.world.random_maze import random_start

    if world.start is not None:
        return world
    start = random_start(world, np.random.default_rng(seed), radius_m)
    if start is None:
        raise WorldError(f"{source or world.name}: no free place for the robot; add 'start:' to it")
    return world.with_start(start)


def resolve_world(
    world_path: Path | None,
    seed: int,
    start: Pose2D | None = None,
    radius_m: float = ROBOT_RADIUS_M,
    notes: list[str] | None = None,
) -> World:
    """The world to run: a file (its start, or a seeded random start) or a seeded random maze,
    checked for a robot of `radius_m` (the config's `robot.radius_m`). The notes of a Gazebo
    world's import (what was left out or changed) are appended to `notes`, when given."""
    from mazebot.world.io import load_world_noted
    from mazebot.world.random_maze import random_world

    if world_path is None:
        world = random_world(seed, radius_m=radius_m)
    else:
        world, said = load_world_noted(world_path, radius_m)
        if notes is not None:
            notes.extend(said)
    if start is not None:
        from mazebot.world.footprint import start_problem

        problem = start_problem(world, start, radius_m)
        if problem is not None:
            raise WorldError(
                f"--start: {problem} (world {world.name}); pick a free place inside it"
            )
        return world.with_start(start)
    return with_seeded_start(world, seed, radius_m, world_path)
