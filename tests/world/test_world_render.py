"""World pictures: a PNG with the arena, the obstacles and the start arrow, written atomically."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

from mazebot.errors import WorldError
from mazebot.world.io import pose_from_deg
from mazebot.world.model import Box, Cylinder, World
from mazebot.world.render import START_COLOUR, draw_world, render_world

WORLD = World(
    4.0,
    3.0,
    (Box(1.0, 1.0, 1.0, 0.2, 30.0), Cylinder(3.0, 2.0, 0.3)),
    pose_from_deg(2.0, 2.0, 90.0),
    "pic",
)


def test_render_writes_a_png_with_the_start_colour(tmp_path: Path) -> None:
    p = tmp_path / "w.png"
    render_world(WORLD, p)
    img = np.asarray(Image.open(p).convert("RGB")).reshape(-1, 3).astype(int)
    assert img.shape[0] > 100_000
    target = np.array([int(START_COLOUR[i : i + 2], 16) for i in (1, 3, 5)])
    assert (np.abs(img - target).sum(axis=1) < 30).sum() > 50
    assert [q.name for q in tmp_path.iterdir()] == ["w.png"]


def test_draw_world_adds_one_patch_per_obstacle_plus_arena_and_start() -> None:
    ax = Figure().add_subplot(1, 1, 1)
    draw_world(ax, WORLD)
    assert len(ax.patches) == 1 + 2 + 2
    ax2 = Figure().add_subplot(1, 1, 1)
    draw_world(ax2, WORLD, show_start=False)
    assert len(ax2.patches) == 3
    assert ax.get_xlim()[1] > 4.0 and ax.get_ylim()[1] > 3.0


def test_render_to_unwritable_place_is_one_line_error(tmp_path: Path) -> None:
    with pytest.raises(WorldError) as info:
        render_world(WORLD, tmp_path / "missing" / "w.png")
    assert "cannot write the picture" in str(info.value) and "\n" not in str(info.value)
