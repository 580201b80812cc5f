"""Random contest mazes: reproducible, inside the rules, no unreachable pockets, robot-wide gaps."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest

from mazebot.msgs import Pose2D
from mazebot.world.cspace import CLEARANCE_M, clearance_raster, label_free, unreachable_free_cells
from mazebot.world.footprint import inside_arena, start_clearance_m
from mazebot.world.io import load_world, save_world, world_to_text
from mazebot.world.model import Box, Cylinder, Obstacle, World, obstacle_distances
from mazebot.world.random_maze import CORRIDOR_M, TOUCH_M, random_start, random_world

SEEDS = range(24)


@pytest.fixture(scope="module")
def worlds() -> list[World]:
    return [random_world(s) for s in SEEDS]


def test_same_seed_same_file_different_seed_different_file() -> None:
    assert world_to_text(random_world(5)) == world_to_text(random_world(5))
    assert world_to_text(random_world(5)) != world_to_text(random_world(6))


def test_golden_file_for_seed_0() -> None:
    # Guards "the same seed gives the same file on any machine": a change of the generator,
    # of numpy's Generator streams or of float formatting shows up here.
    text = world_to_text(random_world(0))
    assert text.startswith('version: 1\nname: "random-0"\narena: {width: 4.87, height: 4.87}\n')
    assert hashlib.sha256(text.encode()).hexdigest()[:16] == GOLDEN_SEED_0


GOLDEN_SEED_0 = "b40f4701e869e8c4"


def test_contest_rules(worlds: list[World]) -> None:
    for w in worlds:
        assert (w.width_m, w.height_m) == (4.87, 4.87)
        assert 4 <= len(w.boxes) <= 12 and 0 <= len(w.cylinders) <= 5
        for b in w.boxes:
            assert 0.3 <= b.length_m <= 2.0 and 0.15 <= b.width_m <= 0.6
        for c in w.cylinders:
            assert 0.1 <= c.radius_m <= 0.3
        assert all(inside_arena(o, w.width_m, w.height_m) for o in w.obstacles)
        assert w.start is not None and start_clearance_m(w, w.start) >= CLEARANCE_M


def test_numbers_have_three_decimals_and_files_round_trip(
    worlds: list[World], tmp_path: Path
) -> None:
    for w in worlds[:8]:
        for o in w.obstacles:
            values = [o.x_m, o.y_m] + (
                [o.length_m, o.width_m, o.yaw_deg] if isinstance(o, Box) else [o.radius_m]
            )
            assert all(v == round(v, 3) for v in values)
        p = tmp_path / f"{w.name}.yaml"
        save_world(w, p)
        assert load_world(p) == w


def test_every_free_cell_is_reachable_from_the_start(worlds: list[World]) -> None:
    for w in worlds:
        assert unreachable_free_cells(w) == 0, w.name
        raster = clearance_raster(w)
        labels, n = label_free(raster.free(CLEARANCE_M))
        assert n == 1
        assert labels[raster.cell_of(w.start.x_m, w.start.y_m)] == 1


def _gap(a: Obstacle, b: Obstacle) -> float:
    """Distance between two footprints from a dense outline sampling of `a` (≤ 1 mm apart)."""
    if isinstance(a, Cylinder):
        t = np.linspace(0, 2 * np.pi, 4000, endpoint=False)
        px, py = a.x_m + a.radius_m * np.cos(t), a.y_m + a.radius_m * np.sin(t)
    else:
        c = a.corners()
        seg = [np.linspace(c[i], c[(i + 1) % 4], 2000) for i in range(4)]
        pts = np.concatenate(seg)
        px, py = pts[:, 0], pts[:, 1]
    return float(obstacle_distances(World(1, 1, (b,)), px, py).min())


def test_gaps_are_closed_or_robot_wide(worlds: list[World]) -> None:
    slack = 0.005  # the generator samples outlines every 2 cm
    for w in worlds:
        obs = w.obstacles
        for i, a in enumerate(obs):
            for b in obs[i + 1 :]:
                g = min(_gap(a, b), _gap(b, a))
                assert g <= TOUCH_M + slack or g >= CORRIDOR_M - slack, (w.name, a, b, g)


def test_obstacles_spread_over_the_arena(worlds: list[World]) -> None:
    quadrants = [
        len({(o.x_m > w.width_m / 2, o.y_m > w.height_m / 2) for o in w.obstacles}) for w in worlds
    ]
    assert np.mean(quadrants) >= 3.5
    # and some obstacles touch the walls, as in the contest
    touching = sum(any(min(*_bounds_gap(o, w)) < 1e-3 for o in w.obstacles) for w in worlds)
    assert touching >= len(worlds) // 2


def _bounds_gap(o: Obstacle, w: World) -> tuple[float, float, float, float]:
    from mazebot.world.footprint import obstacle_bounds

    x0, y0, x1, y1 = obstacle_bounds(o)
    return x0, y0, w.width_m - x1, w.height_m - y1


def test_pocket_is_detected() -> None:
    # four boxes closing a 1 x 1 m room away from the start
    room = (
        Box(3.0, 2.5, 1.2, 0.1, 0.0),
        Box(3.0, 3.5, 1.2, 0.1, 0.0),
        Box(2.45, 3.0, 1.1, 0.1, 90.0),
        Box(3.55, 3.0, 1.1, 0.1, 90.0),
    )
    w = World(4.87, 4.87, room, Pose2D(1.0, 1.0, 0.0))
    assert unreachable_free_cells(w) > 0
    open_room = World(4.87, 4.87, room[:3], w.start)
    assert unreachable_free_cells(open_room) == 0


def test_random_start_for_a_world_without_one() -> None:
    w = World(3.0, 2.0, (Box(1.5, 1.0, 0.2, 2.0, 0.0),))  # splits the arena into two halves
    s = random_start(w, np.random.default_rng(3))
    assert s is not None and start_clearance_m(w, s) >= CLEARANCE_M
    assert random_start(World(0.3, 0.3), np.random.default_rng(0)) is None
