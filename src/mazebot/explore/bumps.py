"""A strategy's view of the bump layer of the run's one obstacle memory (`mazebot.contacts`).

`nbv`, `explore_lite` and `wall` plan round where their bumpers closed. They do not keep a bump
list of their own: each holds a `BumpView`, which queries the contact layer that the Brain's
governor keeps (handed over with `use_memory`), in the map frame the strategies plan in, with
the strategy's own parameters — the max age (`nbv` 60 s, `wall` 120 s, `explore_lite` for
good; `nbv` 15 s for a press it was only shown, where the governor's `blocked` rule stopped the
robot short of a contact), the max points (`wall` 50), whether a contact a later scan saw past
still counts (`explore_lite` no, `nbv` and `wall` yes) and what the strategy chose to forget (`forget`: `nbv` drops
its contacts when nothing is left to see but behind them; a `reset`, as the Brain's restart
after a re-localisation or a new map, forgets the contacts felt before). Stepped outside a
Brain (no memory handed), the view keeps a layer of its own and folds the observed bumpers in
itself. Pure: time arrives with each call.
"""

from __future__ import annotations

import math

import numpy as np

from mazebot.msgs import Observation
from mazebot.obstacle_memory import SHOWN, ContactLayer, ObstacleMemory


class BumpView:
    def __init__(
        self,
        radius_m: float,
        max_age_s: float = math.inf,
        max_points: int = 200,
        seen_through: bool = True,
        shown_max_age_s: float | None = None,
    ) -> None:
        """`seen_through`: whether contacts a later scan saw past still count.
        `shown_max_age_s`: the max age of contacts that were only shown (the governor's
        `blocked` stand-in: nothing was touched), None: `max_age_s` as for the rest."""
        self.radius_m = radius_m
        self.seen_through = seen_through
        self.max_age_s = max_age_s
        self.shown_max_age_s = max_age_s if shown_max_age_s is None else shown_max_age_s
        self.max_points = max_points
        self.layer = ContactLayer(radius_m)
        self.owns_layer = True  # until `use_memory`: then the Brain's governor fills it
        self.t_s = -math.inf
        self.reset()

    def use_memory(self, memory: ObstacleMemory) -> None:
        """Query the contact layer of the Brain's obstacle memory from now on."""
        self.layer, self.owns_layer = memory.contacts, False
        self.reset()

    def reset(self) -> None:
        """Forget the contacts felt so far (the layer itself, when it is the view's own)."""
        if self.owns_layer:
            self.layer.reset()
        self.since_s: float | None = None  # set at the next `observe`
        self._key: tuple[int, float, float] | None = None
        self._pts = np.zeros((0, 2))

    def observe(self, obs: Observation, t_s: float) -> None:
        """Call first in every step: the tick's bumpers (folded in here only when the layer
        is the view's own: the Brain folds them into its memory before the strategy steps)."""
        if self.since_s is None:
            self.since_s = t_s
        if self.owns_layer:
            self.layer.observe(
                obs.odom.pose, obs.pose, obs.bumpers, obs.bumpers, obs.scan, obs.scan_is_new, t_s
            )
        self.t_s = t_s

    def forget(self, t_s: float) -> None:
        """Forget the contacts felt up to `t_s`, this tick's too (this view only)."""
        self.since_s = math.nextafter(t_s, math.inf)

    def array(self) -> np.ndarray:
        """The strategy's contacts now: map frame, shape (n, 2), oldest first — those shown to
        it since its last `forget`/`reset`, younger than its max age, its newest max points."""
        key = (self.layer.version, self.t_s, -math.inf if self.since_s is None else self.since_s)
        if key != self._key:
            t = self.layer.times(SHOWN, self.seen_through)
            touched = self.layer.touched(SHOWN, self.seen_through)
            age = np.where(touched, self.max_age_s, self.shown_max_age_s)
            keep = np.flatnonzero((t >= key[2]) & (self.t_s - t < age))
            self._pts = self.layer.map_array(SHOWN, self.seen_through)[keep[-self.max_points :]]
            self._key = key
        return self._pts

    def points(self) -> tuple[tuple[float, float], ...]:
        """`array` as (x, y) tuples."""
        return tuple((float(x), float(y)) for x, y in self.array())

    def __len__(self) -> int:
        return len(self.array())
