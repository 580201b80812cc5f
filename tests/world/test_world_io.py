"""World files: version-1 YAML load/save, exact round trips, and one-line errors for bad files."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from mazebot.errors import WorldError
from mazebot.msgs import Pose2D
from mazebot.world.io import (
    load_world,
    pose_from_deg,
    save_world,
    world_from_dict,
    world_to_text,
    yaw_to_deg,
)
from mazebot.world.model import Box, Cylinder, World

GOOD = """\
version: 1
name: my-maze
arena: {width: 4.87, height: 4.87}
obstacles:
  - {type: box, x: 1.20, y: 3.40, length: 0.60, width: 0.30, yaw_deg: 30}
  - {type: cylinder, x: 2.50, y: 2.50, radius: 0.15}
start: {x: 0.50, y: 0.50, yaw_deg: 90}
"""


def write(tmp_path: Path, text: str, name: str = "maze.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def error_of(tmp_path: Path, text: str, name: str = "maze.yaml") -> str:
    p = write(tmp_path, text, name)
    with pytest.raises(WorldError) as info:
        load_world(p)
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith(str(p))
    return msg


def test_design_example_loads(tmp_path: Path) -> None:
    w = load_world(write(tmp_path, GOOD))
    assert (w.width_m, w.height_m, w.name) == (4.87, 4.87, "my-maze")
    assert w.obstacles == (Box(1.2, 3.4, 0.6, 0.3, 30.0), Cylinder(2.5, 2.5, 0.15))
    assert w.start is not None
    assert (w.start.x_m, w.start.y_m) == (0.5, 0.5)
    assert w.start.yaw_rad == pytest.approx(math.pi / 2)


def test_optional_parts_default(tmp_path: Path) -> None:
    w = load_world(write(tmp_path, "version: 1\narena: {width: 3, height: 2}\n", "plain.yaml"))
    assert w == World(3.0, 2.0, (), None, "plain")


def test_round_trip_is_exact(tmp_path: Path) -> None:
    start = pose_from_deg(0.723456789012, 0.5333333333333333, -123.456789)
    w = World(
        4.87,
        3.1,
        (
            Box(1.0 / 3.0, 2.2, 0.1234567891234, 0.2, 359.99999),
            Box(2.0, 1.0, 0.5, 0.3, -45.0),
            Cylinder(3.5, 1.5, 0.1 + 0.2),
        ),
        start,
        'odd "name": x',
    )
    p = tmp_path / "out.yaml"
    save_world(w, p)
    assert load_world(p) == w
    text = p.read_text()
    save_world(load_world(p), p)
    assert p.read_text() == text


def test_yaw_degrees_written_shortest(tmp_path: Path) -> None:
    w = load_world(write(tmp_path, GOOD))
    assert "yaw_deg: 90.0}" in world_to_text(w)
    for deg in (0.0, 12.3, -179.9, 45.0, 0.001):
        yaw = pose_from_deg(0, 0, deg).yaw_rad
        assert pose_from_deg(0, 0, yaw_to_deg(yaw)).yaw_rad == yaw


def test_save_is_atomic_and_leaves_no_temp_files(tmp_path: Path) -> None:
    w = load_world(write(tmp_path, GOOD))
    target = tmp_path / "saved.yaml"
    target.write_text("old")
    save_world(w, target)
    assert load_world(target) == World(w.width_m, w.height_m, w.obstacles, w.start, "my-maze")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["maze.yaml", "saved.yaml"]


def test_save_to_missing_directory_is_one_line_error(tmp_path: Path) -> None:
    w = World(2.0, 2.0)
    with pytest.raises(WorldError) as info:
        save_world(w, tmp_path / "nope" / "w.yaml")
    assert "cannot write" in str(info.value) and "\n" not in str(info.value)


def test_save_refuses_an_invalid_world(tmp_path: Path) -> None:
    bad = World(2.0, 2.0, (Cylinder(1.95, 1.0, 0.2),))
    with pytest.raises(
        WorldError, match=r"obstacles\[0\]: cylinder reaches 0.150 m outside the arena"
    ):
        save_world(bad, tmp_path / "bad.yaml")
    assert not any(tmp_path.iterdir())


def test_world_from_dict_names_source() -> None:
    w = world_from_dict({"version": 1, "arena": {"width": 2, "height": 2}}, "inline")
    assert w.width_m == 2.0 and w.name == "inline"
    with pytest.raises(WorldError, match=r"^inline: arena\.height: missing key"):
        world_from_dict({"version": 1, "arena": {"width": 2}}, "inline")


# ---------------------------------------------------------------- one test per kind of bad file


def test_missing_top_key(tmp_path: Path) -> None:
    msg = error_of(tmp_path, "version: 1\nobstacles: []\n")
    assert ": arena: missing key" in msg and "required keys: version, arena" in msg


def test_missing_obstacle_key(tmp_path: Path) -> None:
    msg = error_of(
        tmp_path,
        "version: 1\narena: {width: 4, height: 4}\nobstacles:\n  - {type: box, x: 1, y: 1, length: 0.5}\n",
    )
    assert "obstacles[0].width: missing key" in msg


def test_unknown_key_suggests_nearest(tmp_path: Path) -> None:
    msg = error_of(tmp_path, GOOD.replace("length: 0.60", "lenght: 0.60"))
    assert "obstacles[0].lenght: unknown key (did you mean 'length'?)" in msg
    assert "allowed keys: type, x, y, length, width, yaw_deg" in msg
    msg = error_of(tmp_path, GOOD.replace("obstacles:", "obstacle:"))
    assert "obstacle: unknown key (did you mean 'obstacles'?)" in msg


def test_unknown_obstacle_type(tmp_path: Path) -> None:
    msg = error_of(tmp_path, GOOD.replace("type: cylinder", "type: cylindre"))
    assert "obstacles[1].type: unknown obstacle type 'cylindre' (did you mean 'cylinder'?)" in msg


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ("x: 1.20", "x: 'left'", "obstacles[0].x"),
        ("radius: 0.15", "radius: [1]", "obstacles[1].radius"),
        ("yaw_deg: 30", "yaw_deg: true", "obstacles[0].yaw_deg"),
        ("width: 4.87,", "width: .nan,", "arena.width"),
    ],
)
def test_wrong_type(tmp_path: Path, old: str, new: str, key: str) -> None:
    msg = error_of(tmp_path, GOOD.replace(old, new))
    assert f": {key}: " in msg
    assert "expected a number" in msg or "not finite" in msg


def test_wrong_container_type(tmp_path: Path) -> None:
    msg = error_of(tmp_path, GOOD.replace("arena: {width: 4.87, height: 4.87}", "arena: 4.87"))
    assert ": arena: expected a mapping, got a number" in msg
    msg = error_of(tmp_path, "version: 1\narena: {width: 4, height: 4}\nobstacles: {type: box}\n")
    assert ": obstacles: expected a list" in msg


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ("radius: 0.15", "radius: 0", "obstacles[1].radius"),
        ("width: 0.30", "width: -0.3", "obstacles[0].width"),
        ("height: 4.87", "height: 0", "arena.height"),
    ],
)
def test_non_positive_size(tmp_path: Path, old: str, new: str, key: str) -> None:
    msg = error_of(tmp_path, GOOD.replace(old, new))
    assert f": {key}: " in msg and "is not positive" in msg


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ("x: 2.50, y: 2.50, radius: 0.15", "x: 4.80, y: 2.50, radius: 0.15", "obstacles[1]"),
        ("x: 1.20, y: 3.40", "x: 1.20, y: 4.75", "obstacles[0]"),  # a corner pokes through the top
        ("x: 1.20, y: 3.40", "x: -1.0, y: 3.40", "obstacles[0]"),
    ],
)
def test_obstacle_outside_arena(tmp_path: Path, old: str, new: str, key: str) -> None:
    msg = error_of(tmp_path, GOOD.replace(old, new))
    assert f": {key}: " in msg and "outside the arena" in msg and "[0, 4.87] x [0, 4.87]" in msg


def test_obstacle_touching_the_wall_is_allowed(tmp_path: Path) -> None:
    w = load_world(
        write(
            tmp_path,
            GOOD.replace("x: 2.50, y: 2.50, radius: 0.15", "x: 4.72, y: 2.50, radius: 0.15"),
        )
    )
    assert w.cylinders[0].x_m == 4.72


def test_start_overlapping_obstacle(tmp_path: Path) -> None:
    # cylinder edge at 2.65; the robot disc (0.178) at x = 2.80 reaches 2.622
    msg = error_of(tmp_path, GOOD.replace("start: {x: 0.50, y: 0.50", "start: {x: 2.80, y: 2.50"))
    assert ": start: " in msg and "overlaps an obstacle or a wall" in msg


def test_start_overlapping_wall(tmp_path: Path) -> None:
    msg = error_of(tmp_path, GOOD.replace("start: {x: 0.50, y: 0.50", "start: {x: 0.17, y: 0.50"))
    assert ": start: " in msg and "overlaps" in msg
    ok = load_world(
        write(
            tmp_path,
            GOOD.replace("start: {x: 0.50, y: 0.50", "start: {x: 0.18, y: 0.50"),
            "ok.yaml",
        )
    )
    assert ok.start == pose_from_deg(0.18, 0.5, 90)


def test_start_unknown_key(tmp_path: Path) -> None:
    msg = error_of(tmp_path, GOOD.replace("yaw_deg: 90}", "yaw: 90}"))
    assert "start.yaw: unknown key (did you mean 'yaw_deg'?)" in msg


def test_unreadable_file(tmp_path: Path) -> None:
    missing = tmp_path / "missing.yaml"
    with pytest.raises(WorldError) as info:
        load_world(missing)
    assert str(info.value).startswith(f"{missing}: (file): cannot read the file")
    with pytest.raises(WorldError, match="cannot read the file"):
        load_world(tmp_path)  # a directory


def test_non_yaml_file(tmp_path: Path) -> None:
    msg = error_of(tmp_path, "version: 1\narena: {width: 4, height: [\n")
    assert "not a YAML file" in msg and "line" in msg
    p = tmp_path / "bin.yaml"
    p.write_bytes(b"\x89PNG\r\n\x1a\n\x00\xff\xfe")
    with pytest.raises(WorldError, match="not a text file"):
        load_world(p)
    msg = error_of(tmp_path, "just some words\n")
    assert "expected a YAML mapping, got a string" in msg
    msg = error_of(tmp_path, "")
    assert "the file is empty" in msg


def test_unsupported_version(tmp_path: Path) -> None:
    msg = error_of(tmp_path, GOOD.replace("version: 1", "version: 2"))
    assert ": version: unsupported version 2; supported: 1" in msg
    msg = error_of(tmp_path, GOOD.replace("version: 1", "version: '1'"))
    assert "unsupported version '1'" in msg


def test_start_pose_is_wrapped() -> None:
    p = pose_from_deg(1.0, 2.0, 270.0)
    assert p == Pose2D(1.0, 2.0, p.yaw_rad)
    assert p.yaw_rad == pytest.approx(-math.pi / 2)
