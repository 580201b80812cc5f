"""The strategy interface (a small plugin contract, as Nav2's).

A strategy is constructed with its own typed config section(s) (the built-in ones are listed,
with how each is built, in `mazebot.plugins`), reset with a seeded `numpy.random.Generator`,
then stepped once per tick (`sim.dt_s` of robot time) with what the robot senses
(`mazebot.msgs.Observation`) and the map so far. It returns the
twist it wants, a status, and a JSON-serialisable telemetry dict (its inner state, which the
dashboard draws). Strategies never see the true pose. Every command passes through the safety
governor (`mazebot.safety`) before it reaches the robot.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal, Protocol, runtime_checkable

import numpy as np

from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Observation, Twist
from mazebot.obstacle_memory import ObstacleMemory

Status = Literal["exploring", "searching", "scanning", "bumper", "done"]


@dataclass(frozen=True, slots=True)
class StrategyOutput:
    twist: Twist
    status: Status
    telemetry: dict[str, Any] = field(default_factory=dict)


class Strategy(Protocol):
    """Two optional capabilities, which the Brain looks for (absent means "no"):

    - ``navigates_by_bumpers: ClassVar[bool] = True`` (only ``grid``, the report's algorithm):
      the Brain runs the governor without its ``blocked`` rule, which would change how such a
      strategy finds its way.
    - ``use_memory(memory)`` (`UsesMemory`): the Brain hands over the run's one obstacle
      memory (`mazebot.obstacle_memory.ObstacleMemory`: the scan returns of the last
      ``safety.memory_s`` and the contacts, `mazebot.contacts`), once, after construction; the
      governor observes into it each tick after the strategy's step, and a strategy queries
      it (with its own max age) instead of keeping a copy. `mazebot run` and the ROS node
      build a Brain, so both hand it over (the gym environment's Brain has no strategy: the
      learner's action is the command). ``nbv``'s arc guard and ``wander`` query its scan
      and contact layers; ``nbv``, ``explore_lite`` and ``wall`` plan round its bump layer's
      map-frame points through a `mazebot.explore.bumps.BumpView` each (their max age, max
      points and forgetting as query parameters; the Brain folds the tick's bumps in before
      the strategy steps). ``grid`` keeps its own bump handling on purpose: it is the
      report's algorithm, kept exact.
    """

    name: ClassVar[str]

    def reset(self, rng: np.random.Generator) -> None:
        """Forget everything: the start of a run (constructors call it too)."""
        ...

    def step(self, obs: Observation, grid: OccupancyGrid, t_s: float) -> StrategyOutput: ...


@runtime_checkable
class UsesMemory(Protocol):
    """The optional capability of a strategy that queries the Brain's obstacle memory."""

    def use_memory(self, memory: ObstacleMemory) -> None:
        """Query `memory` from now on (the same object for the whole run: it is cleared in
        place, never replaced)."""
        ...


def route_telemetry(
    mode: str, goal_xy: tuple[float, float] | None, path: list[tuple[float, float]]
) -> dict[str, Any]:
    """The dashboard's view of a planning strategy's route: its mode, goal and path (every
    third point), rounded to millimetres."""
    return {
        "mode": mode,
        "goal": None if goal_xy is None else [round(goal_xy[0], 3), round(goal_xy[1], 3)],
        "path": [[round(x, 3), round(y, 3)] for x, y in path[::3]],
    }


__all__ = [
    "Observation",
    "Status",
    "Strategy",
    "StrategyOutput",
    "UsesMemory",
    "route_telemetry",
]
