"""Pictures of worlds: `draw_world` onto a matplotlib axes, `render_world` to a PNG file.

An adapter at the edge (matplotlib, Agg backend, no display needed). `draw_world` draws in world
metres (arena outline, obstacles, the start pose as an arrow of the robot's footprint) and leaves
the axes for callers such as the run summary to add paths or maps. `render_world` writes the PNG
atomically (temporary file + `os.replace`).
"""

from __future__ import annotations

import io
import math
import os

import matplotlib

matplotlib.use("Agg")

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle, FancyArrow, Polygon, Rectangle

from mazebot.atomic import atomic_write_bytes
from mazebot.errors import WorldError
from mazebot.world.model import ROBOT_RADIUS_M, Box, World

OBSTACLE_COLOUR = "#5b6470"
WALL_COLOUR = "#20252b"
START_COLOUR = "#d9480f"


def draw_world(
    ax: Axes, world: World, *, show_start: bool = True, obstacle_alpha: float = 1.0
) -> None:
    """Draw the arena walls, the obstacles and (optionally) the start pose onto `ax`."""
    ax.add_patch(
        Rectangle(
            (0, 0),
            world.width_m,
            world.height_m,
            fill=False,
            edgecolor=WALL_COLOUR,
            linewidth=2.5,
            zorder=3,
        )
    )
    for ob in world.obstacles:
        if isinstance(ob, Box):
            patch = Polygon(ob.corners(), closed=True)
        else:
            patch = Circle((ob.x_m, ob.y_m), ob.radius_m)
        patch.set_facecolor(OBSTACLE_COLOUR)
        patch.set_edgecolor(WALL_COLOUR)
        patch.set_linewidth(0.8)
        patch.set_alpha(obstacle_alpha)
        patch.set_zorder(2)
        ax.add_patch(patch)
    if show_start and world.start is not None:
        s = world.start
        ax.add_patch(
            Circle(
                (s.x_m, s.y_m),
                ROBOT_RADIUS_M,
                fill=False,
                edgecolor=START_COLOUR,
                linewidth=1.5,
                zorder=4,
            )
        )
        length = 1.6 * ROBOT_RADIUS_M
        ax.add_patch(
            FancyArrow(
                s.x_m,
                s.y_m,
                length * math.cos(s.yaw_rad),
                length * math.sin(s.yaw_rad),
                width=0.03,
                head_width=0.12,
                head_length=0.1,
                length_includes_head=True,
                color=START_COLOUR,
                zorder=5,
            )
        )
    ax.set_xlim(-0.1, world.width_m + 0.1)
    ax.set_ylim(-0.1, world.height_m + 0.1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def world_png(world: World, *, dpi: int = 100) -> bytes:
    """The PNG bytes of a picture of the world."""
    fig = Figure(figsize=(6, 6 * max(0.4, min(2.5, world.height_m / world.width_m)) + 0.4), dpi=dpi)
    ax = fig.add_subplot(1, 1, 1)
    draw_world(ax, world)
    ax.set_title(
        f"{world.name}  ({world.width_m:g} × {world.height_m:g} m, {len(world.obstacles)} obstacles)"
    )
    ax.grid(True, linewidth=0.3, alpha=0.5)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()


def render_world(world: World, path_png: str | os.PathLike[str], *, dpi: int = 100) -> None:
    """Write a PNG picture of the world to `path_png`, atomically."""
    data = world_png(world, dpi=dpi)
    try:
        atomic_write_bytes(path_png, data)
    except OSError as err:
        raise WorldError(
            f"{path_png}: cannot write the picture ({err.strerror or err}); choose a writable path"
        ) from None
