"""The gym picture follows the dashboard's map view: its colours are the ones draw.js uses."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

import mazebot
from mazebot.gym import render
from mazebot.gym.render import map_greys

DRAW_JS = (Path(mazebot.__file__).parent / "monitor" / "static" / "draw.js").read_text()


def hex_rgb(c: tuple[int, ...]) -> str:
    return "#" + "".join(f"{v:02x}" for v in c[:3])


def js_rgba() -> set[tuple[int, int, int, int]]:
    """Every rgba(r, g, b, a) colour of draw.js, alpha as 0–255."""
    found = re.findall(r"rgba\(\s*(\d+),\s*(\d+),\s*(\d+),\s*([\d.]+)\s*\)", DRAW_JS)
    return {(int(r), int(g), int(b), round(float(a) * 255)) for r, g, b, a in found}


def test_colours_are_the_dashboards() -> None:
    text = DRAW_JS.lower()
    for solid in (render.BACKGROUND, render.PATH, render.RETURN, render.TRUE_POSE):
        assert hex_rgb(solid) in text, hex_rgb(solid)
    colours = js_rgba()
    for translucent in (render.GRID_LINE, render.RAY, render.ROBOT_FILL, render.ROBOT_BUMPED):
        assert translucent in colours, translucent


def test_map_greys_are_installmaps() -> None:
    assert "if (v < 0) g = 107" in DRAW_JS and "else if (v >= 100) g = 17" in DRAW_JS
    assert "Math.round(242 - (v / 100) * 225)" in DRAW_JS
    cells = np.array([-1, 0, 50, 99, 100], dtype=np.int8)
    assert map_greys(cells).tolist() == [107, 242, round(242 - 112.5), round(242 - 222.75), 17]
