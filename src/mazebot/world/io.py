"""World files: load (YAML version 1 or Gazebo SDF), validate, and save atomically.

Guarantees:
- `load_world` returns a valid `World` or raises `WorldError` whose message is one line naming the
  file, the key, what is wrong and what is allowed. Valid means: every size is positive, every
  obstacle's footprint lies inside [0, width] × [0, height], no side exceeds `MAX_ARENA_M`
  (every map and measure grid follows the arena's size), and the start pose (when given) leaves
  the robot disc (radius `radius_m`, by default the config's `robot.radius_m`) clear of every obstacle and wall.
- `save_world` writes version 1 through a temporary file and `os.replace`, so a reader never sees
  a half-written file; `load_world(save_world(w))` equals `w` exactly (floats are written with
  `repr`, start yaws as the shortest decimal degree that reproduces the same radians).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from mazebot.atomic import atomic_write_bytes
from mazebot.errors import WorldError, did_you_mean
from mazebot.msgs import Pose2D, wrap_angle
from mazebot.world.footprint import arena_overflow_m, inside_arena, start_problem
from mazebot.world.model import (
    MAX_ARENA_M,
    ROBOT_RADIUS_M,
    Box,
    Cylinder,
    Obstacle,
    World,
    pose_from_deg,
)

WORLD_VERSION = 1
SDF_SUFFIXES = (".world", ".sdf")

_TOP_REQUIRED = ("version", "arena")
_TOP_OPTIONAL = ("name", "obstacles", "start")
_ARENA_KEYS = ("width", "height")
_BOX_REQUIRED = ("type", "x", "y", "length", "width")
_BOX_OPTIONAL = ("yaw_deg",)
_CYL_REQUIRED = ("type", "x", "y", "radius")
_START_REQUIRED = ("x", "y")
_START_OPTIONAL = ("yaw_deg",)
_OBSTACLE_TYPES = ("box", "cylinder")


def yaw_to_deg(yaw_rad: float) -> float:
    """The shortest decimal degree value `d` with `pose_from_deg(0, 0, d).yaw_rad == yaw_rad`.

    Falls back to `math.degrees(yaw_rad)` (then a reload differs by at most an ulp) when no
    decimal reproduces the radians exactly.
    """
    exact = math.degrees(yaw_rad)
    candidates = [round(exact, k) for k in range(17)]
    candidates += [exact, math.nextafter(exact, math.inf), math.nextafter(exact, -math.inf)]
    for d in candidates:
        if wrap_angle(math.radians(d)) == yaw_rad:
            return float(d)
    return exact


# ---------------------------------------------------------------- validation helpers


def _fail(source: str, key: str, problem: str, allowed: str) -> WorldError:
    return WorldError(f"{source}: {key}: {problem}; {allowed}")


def _check_keys(
    source: str,
    where: str,
    data: Mapping[str, Any],
    required: tuple[str, ...],
    optional: tuple[str, ...] = (),
) -> None:
    valid = required + optional
    allowed = "allowed keys: " + ", ".join(valid)
    for key in data:
        if not isinstance(key, str) or key not in valid:
            hint = did_you_mean(str(key), valid)
            raise _fail(source, f"{where}{key}", f"unknown key{hint}", allowed)
    for key in required:
        if key not in data:
            raise _fail(
                source, f"{where}{key}", "missing key", f"required keys: {', '.join(required)}"
            )


def _mapping(source: str, key: str, value: Any, what: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise _fail(source, key, f"expected a mapping, got {_type_name(value)}", what)
    return value


def _type_name(value: Any) -> str:
    if value is None:
        return "nothing"
    return {bool: "a boolean", int: "an integer", float: "a number", str: "a string"}.get(
        type(value), f"a {type(value).__name__}"
    )


def _number(source: str, key: str, value: Any, *, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _fail(
            source,
            key,
            f"expected a number, got {_type_name(value)} {value!r}",
            "give metres or degrees as a number",
        )
    v = float(value)
    if not math.isfinite(v):
        raise _fail(source, key, f"{value!r} is not finite", "give a finite number")
    if positive and v <= 0.0:
        raise _fail(source, key, f"{value!r} is not positive", "sizes must be > 0 (metres)")
    return v


# ---------------------------------------------------------------- dict -> World


def world_from_dict(data: Any, source: str, radius_m: float = ROBOT_RADIUS_M) -> World:
    """Build and validate a `World` from a parsed version-1 document; `source` names the file."""
    top = _mapping(
        source, "(top level)", data, "a world file is a mapping with 'version: 1' and 'arena'"
    )
    if "version" in top:
        version = top["version"]
        if isinstance(version, bool) or version != WORLD_VERSION:
            raise _fail(
                source, "version", f"unsupported version {version!r}", f"supported: {WORLD_VERSION}"
            )
    _check_keys(source, "", top, _TOP_REQUIRED, _TOP_OPTIONAL)
    name = top.get("name", Path(source).stem or "maze")
    if not isinstance(name, str) or not name:
        raise _fail(
            source,
            "name",
            f"expected a non-empty string, got {_type_name(name)}",
            "give a name such as 'my-maze'",
        )
    arena = _mapping(source, "arena", top["arena"], "write arena: {width: 4.87, height: 4.87}")
    _check_keys(source, "arena.", arena, _ARENA_KEYS)
    width = _number(source, "arena.width", arena["width"], positive=True)
    height = _number(source, "arena.height", arena["height"], positive=True)
    for key, side in (("width", width), ("height", height)):
        if side > MAX_ARENA_M:
            raise _fail(
                source,
                f"arena.{key}",
                f"{side:g} m is larger than mazebot simulates",
                f"at most {MAX_ARENA_M:g} m a side (the contest arena is 4.87 m)",
            )
    raw_obstacles = top.get("obstacles", [])
    if raw_obstacles is None:
        raw_obstacles = []
    if not isinstance(raw_obstacles, list):
        raise _fail(
            source,
            "obstacles",
            f"expected a list, got {_type_name(raw_obstacles)}",
            "write a list of {type: box, ...} or {type: cylinder, ...}",
        )
    obstacles = tuple(
        _obstacle(source, f"obstacles[{i}]", raw, width, height)
        for i, raw in enumerate(raw_obstacles)
    )
    world = World(width, height, obstacles, None, name)
    if top.get("start") is not None:
        start = _start(source, top["start"])
        problem = start_problem(world, start, radius_m)
        if problem is not None:
            raise _fail(source, "start", problem, "move the start to free space or remove it")
        world = world.with_start(start)
    return world


def _obstacle(source: str, where: str, raw: Any, width: float, height: float) -> Obstacle:
    ob = _mapping(
        source,
        where,
        raw,
        "write {type: box, x, y, length, width, yaw_deg} or {type: cylinder, x, y, radius}",
    )
    if "type" not in ob:
        raise _fail(source, f"{where}.type", "missing key", "type is 'box' or 'cylinder'")
    kind = ob["type"]
    if kind not in _OBSTACLE_TYPES:
        hint = did_you_mean(str(kind), _OBSTACLE_TYPES)
        raise _fail(
            source,
            f"{where}.type",
            f"unknown obstacle type {kind!r}{hint}",
            "type is 'box' or 'cylinder'",
        )
    k = f"{where}."
    result: Obstacle
    if kind == "box":
        _check_keys(source, k, ob, _BOX_REQUIRED, _BOX_OPTIONAL)
        result = Box(
            _number(source, k + "x", ob["x"]),
            _number(source, k + "y", ob["y"]),
            _number(source, k + "length", ob["length"], positive=True),
            _number(source, k + "width", ob["width"], positive=True),
            _number(source, k + "yaw_deg", ob.get("yaw_deg", 0.0)),
        )
    else:
        _check_keys(source, k, ob, _CYL_REQUIRED)
        result = Cylinder(
            _number(source, k + "x", ob["x"]),
            _number(source, k + "y", ob["y"]),
            _number(source, k + "radius", ob["radius"], positive=True),
        )
    if not inside_arena(result, width, height):
        over = arena_overflow_m(result, width, height)
        raise _fail(
            source,
            where,
            f"{kind} reaches {over:.3f} m outside the arena",
            f"its footprint must lie inside [0, {width:g}] x [0, {height:g}]",
        )
    return result


def _start(source: str, raw: Any) -> Pose2D:
    st = _mapping(source, "start", raw, "write start: {x: 0.5, y: 0.5, yaw_deg: 90}")
    _check_keys(source, "start.", st, _START_REQUIRED, _START_OPTIONAL)
    return pose_from_deg(
        _number(source, "start.x", st["x"]),
        _number(source, "start.y", st["y"]),
        _number(source, "start.yaw_deg", st.get("yaw_deg", 0.0)),
    )


# ---------------------------------------------------------------- World -> text


def _fmt(v: float) -> str:
    """A float as YAML text that PyYAML reads back as the identical float."""
    r = repr(float(v))
    if "e" in r and "." not in r.split("e")[0]:
        mant, exp = r.split("e")
        r = f"{mant}.0e{exp}"
    return r


def world_to_text(world: World) -> str:
    """The version-1 YAML text of a world (one obstacle per line)."""
    lines = [
        f"version: {WORLD_VERSION}",
        f"name: {json.dumps(world.name)}",
        f"arena: {{width: {_fmt(world.width_m)}, height: {_fmt(world.height_m)}}}",
    ]
    if not world.obstacles:
        lines.append("obstacles: []")
    else:
        lines.append("obstacles:")
    for ob in world.obstacles:
        if isinstance(ob, Box):
            lines.append(
                f"  - {{type: box, x: {_fmt(ob.x_m)}, y: {_fmt(ob.y_m)}, length: {_fmt(ob.length_m)}, "
                f"width: {_fmt(ob.width_m)}, yaw_deg: {_fmt(ob.yaw_deg)}}}"
            )
        else:
            lines.append(
                f"  - {{type: cylinder, x: {_fmt(ob.x_m)}, y: {_fmt(ob.y_m)}, radius: {_fmt(ob.radius_m)}}}"
            )
    if world.start is not None:
        s = world.start
        lines.append(
            f"start: {{x: {_fmt(s.x_m)}, y: {_fmt(s.y_m)}, yaw_deg: {_fmt(yaw_to_deg(s.yaw_rad))}}}"
        )
    return "\n".join(lines) + "\n"


def save_world(world: World, path: str | os.PathLike[str]) -> None:
    """Write `world` as a version-1 YAML file, atomically.

    The text is validated as `load_world` would before anything is written, so an invalid world
    (an obstacle outside the arena, a start in an obstacle) raises `WorldError` and writes nothing.
    """
    text = world_to_text(world)
    world_from_dict(yaml.safe_load(text), str(path))
    try:
        atomic_write_bytes(path, text.encode("utf-8"))
    except OSError as err:
        raise WorldError(
            f"{path}: cannot write the world file ({err.strerror or err}); choose a writable path"
        ) from None


# ---------------------------------------------------------------- file -> World


def load_world_noted(
    path: str | os.PathLike[str], radius_m: float = ROBOT_RADIUS_M
) -> tuple[World, tuple[str, ...]]:
    """`load_world`, and the import's notes on what a Gazebo world lost or had changed (one
    line each, as `mazebot world import` prints them; none for a YAML world)."""
    if Path(str(path)).suffix.lower() in SDF_SUFFIXES:
        from mazebot.world.sdf import import_sdf

        imported = import_sdf(path, radius_m)
        return imported.world, imported.notes
    return load_world(path, radius_m), ()


def load_world(path: str | os.PathLike[str], radius_m: float = ROBOT_RADIUS_M) -> World:
    """Load a world: a Gazebo SDF for `.world`/`.sdf` files, a version-1 YAML file otherwise."""
    source = str(path)
    if Path(source).suffix.lower() in SDF_SUFFIXES:
        return load_world_noted(path, radius_m)[0]
    text = read_text(source)
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else "(file)"
        problem = getattr(err, "problem", None) or "invalid YAML"
        raise _fail(
            source,
            where,
            f"not a YAML file ({problem})",
            "a world file is YAML version 1 or a Gazebo .world file",
        ) from None
    if data is None:
        raise _fail(
            source,
            "(file)",
            "the file is empty",
            "a world file is a mapping with 'version: 1' and 'arena'",
        )
    if not isinstance(data, Mapping):
        raise _fail(
            source,
            "(top level)",
            f"not a world file (expected a YAML mapping, got {_type_name(data)})",
            "a world file is YAML version 1 or a Gazebo .world file",
        )
    return world_from_dict(data, source, radius_m)


def read_text(source: str) -> str:
    """The UTF-8 text of a file, or a one-line `WorldError`."""
    try:
        raw = Path(source).read_bytes()
    except OSError as err:
        raise _fail(
            source,
            "(file)",
            f"cannot read the file ({err.strerror or err})",
            "give the path of a readable world file",
        ) from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        raise _fail(
            source,
            "(file)",
            "not a text file (not UTF-8)",
            "a world file is YAML version 1 or a Gazebo .world file",
        ) from None
