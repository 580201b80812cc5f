"""Gazebo SDF import: a `.world` file with static box and cylinder models becomes a `World`.

Guarantees (see `load_sdf`):
- every collision `<box>`, `<cylinder>` and `<sphere>` of every static model (nested models and
  several links and collisions per model included) is placed by composing model ⊕ link ⊕
  collision poses in 3-D; the footprint is the shape's outline on the floor (yaw is what matters;
  tilted shapes get their bounding rectangle);
- the `<state>` block, when present, wins: model and link poses there are world poses (Gazebo
  writes them so), and its `<scale>` multiplies the model's geometry sizes; models the state
  inserted are read, models it deleted are skipped;
- the arena is the free rectangle enclosed by the walls (see `sdf_arena`), shifted so its
  lower-left inner corner is (0, 0); the walls themselves are not obstacles;
- non-static models are skipped, except that a TurtleBot (`mobile_base`, `turtlebot`, `kobuki`)
  gives the start pose (dropped if the robot disc would overlap an obstacle there);
- `<include>`d models and geometry other than box, cylinder and sphere (meshes, planes, …) are
  not read; shapes under 1 cm tall or with their bottom above the robot are left out;
- `import_sdf` also returns one note per model left out or changed (here and in `sdf_arena`:
  beyond the walls, trimmed, low, gaps in the walls), for `mazebot world import` to report;
- a bad file raises `WorldError` with one line naming the file, the element and the fix.
"""

from __future__ import annotations

import math
import os
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from mazebot.errors import WorldError
from mazebot.world.model import ROBOT_RADIUS_M, World
from mazebot.world.sdf_arena import Footprint, build_world

ROBOT_MODEL = re.compile(r"mobile_base|turtlebot|kobuki", re.IGNORECASE)
MIN_HEIGHT_M = 0.01  # shapes lower than this are floor decoration, not obstacles
MAX_BOTTOM_M = 0.45  # shapes whose bottom is higher than the robot's top do not block it


@dataclass(frozen=True, slots=True)
class SdfImport:
    """An imported world and one line per model left out or changed on the way."""

    world: World
    notes: tuple[str, ...]


@dataclass(frozen=True, slots=True, eq=False)
class Pose3:
    """A rigid 3-D pose: rotation matrix `rot` (3×3) and translation `t_m` (3,)."""

    rot: np.ndarray
    t_m: np.ndarray

    @staticmethod
    def identity() -> Pose3:
        return Pose3(np.eye(3), np.zeros(3))

    def compose(self, other: Pose3) -> Pose3:
        return Pose3(self.rot @ other.rot, self.t_m + self.rot @ other.t_m)


def _rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rotation matrix of SDF's fixed-axis roll-pitch-yaw: Rz(yaw) · Ry(pitch) · Rx(roll)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


class _Reader:
    """Walks one SDF document and collects static footprints and the robot's pose."""

    def __init__(self, source: str) -> None:
        self.source = source
        self.footprints: list[Footprint] = []
        self.robot: Pose3 | None = None
        self.skipped_includes = 0
        self.notes: list[str] = []
        self.model_name = ""  # "model 'a'" (nested: "model 'a' model 'b'"), for the notes

    def includes(self, parent: ET.Element, where: str) -> None:
        for inc in parent.findall("include"):
            self.skipped_includes += 1
            uri = (inc.findtext("uri") or "?").strip()
            self.notes.append(f"{where}<include> {uri}: included models are not read; left out")

    def fail(self, where: str, problem: str, fix: str) -> WorldError:
        return WorldError(f"{self.source}: {where}: {problem}; {fix}")

    def numbers(self, el: ET.Element, n: int, where: str) -> list[float]:
        text = (el.text or "").split()
        try:
            values = [float(v) for v in text]
        except ValueError:
            values = []
        if len(values) != n or not all(math.isfinite(v) for v in values):
            raise self.fail(
                where,
                f"expected {n} numbers, got {' '.join(text)!r}",
                f"write <{el.tag}> as {n} numbers",
            )
        return values

    def pose(self, parent: ET.Element, where: str) -> Pose3 | None:
        el = parent.find("pose")
        if el is None:
            return None
        x, y, z, roll, pitch, yaw = self.numbers(el, 6, f"{where} <pose>")
        if (el.get("degrees") or "").strip().lower() in ("true", "1"):
            roll, pitch, yaw = math.radians(roll), math.radians(pitch), math.radians(yaw)
        return Pose3(_rpy(roll, pitch, yaw), np.array([x, y, z]))

    def model(
        self,
        el: ET.Element,
        parent: Pose3,
        state: ET.Element | None,
        static_parent: bool,
        scale: np.ndarray,
        where: str,
    ) -> None:
        name = el.get("name", "?")
        parent_is_world = not where
        where = f"{where}model '{name}'"
        static = static_parent or _truthy(el.find("static"))
        local = self.pose(el, where) or Pose3.identity()
        state_pose = self.pose(state, f"<state> {where}") if state is not None else None
        pose = state_pose if state_pose is not None else parent.compose(local)
        if state is not None and state.find("scale") is not None:
            scale = scale * np.array(
                self.numbers(state.find("scale"), 3, f"<state> {where} <scale>")
            )
        if not static:
            if self.robot is None and parent_is_world and ROBOT_MODEL.search(name):
                self.robot = pose
            elif el.find("link/collision") is not None or el.find("model") is not None:
                self.notes.append(f"{where}: not static (Gazebo may move it); left out")
            return
        link_states = {s.get("name"): s for s in state.findall("link")} if state is not None else {}
        for link in el.findall("link"):
            lname = link.get("name", "?")
            lwhere = f"{where} link '{lname}'"
            lstate = link_states.get(lname)
            lpose = self.pose(lstate, f"<state> {lwhere}") if lstate is not None else None
            if lpose is None:
                lpose = pose.compose(self.pose(link, lwhere) or Pose3.identity())
            for col in link.findall("collision"):
                cwhere = f"{lwhere} collision '{col.get('name', '?')}'"
                cpose = lpose.compose(self.pose(col, cwhere) or Pose3.identity())
                self.geometry(col.find("geometry"), cpose, scale, cwhere, where)
        nested_states = (
            {s.get("name"): s for s in state.findall("model")} if state is not None else {}
        )
        for child in el.findall("model"):
            self.model(
                child, pose, nested_states.get(child.get("name")), static, scale, f"{where} "
            )
        self.includes(el, f"{where} ")

    def geometry(
        self, geom: ET.Element | None, pose: Pose3, scale: np.ndarray, where: str, model: str
    ) -> None:
        if geom is None:
            return
        box, cyl, sph = geom.find("box"), geom.find("cylinder"), geom.find("sphere")
        if box is None and cyl is None and sph is None:
            kinds = [f"<{g.tag}>" for g in geom if g.tag != "plane"]  # a plane: the ground
            if kinds:
                self.notes.append(f"{where}: {', '.join(kinds)} geometry is not read; left out")
            return
        self.model_name = model
        if box is not None:
            size_el = box.find("size")
            if size_el is None:
                raise self.fail(f"{where} <box>", "missing <size>", "write <size>x y z</size>")
            size = np.array(self.numbers(size_el, 3, f"{where} <box><size>")) * scale
            self.add(_box_footprint(pose, size), where)
        elif cyl is not None:
            r = self.scalar(cyl, "radius", where) * float(max(scale[0], scale[1]))
            length = self.scalar(cyl, "length", where) * float(scale[2])
            self.add(_cylinder_footprint(pose, r, length), where)
        elif sph is not None:
            r = self.scalar(sph, "radius", where) * float(scale.max())
            z = float(pose.t_m[2])
            self.add(
                Footprint(
                    "cylinder", float(pose.t_m[0]), float(pose.t_m[1]), r, r, 0.0, z - r, z + r
                ),
                where,
            )

    def scalar(self, el: ET.Element, tag: str, where: str) -> float:
        child = el.find(tag)
        if child is None:
            raise self.fail(f"{where} <{el.tag}>", f"missing <{tag}>", f"write <{tag}> in metres")
        return self.numbers(child, 1, f"{where} <{el.tag}><{tag}>")[0]

    def add(self, fp: Footprint, where: str) -> None:
        if fp.size_a_m <= 0 or fp.size_b_m <= 0:
            raise self.fail(
                where, "a collision shape has a non-positive size", "give positive sizes"
            )
        if fp.z_max_m - fp.z_min_m < MIN_HEIGHT_M:
            self.notes.append(f"{where}: under {MIN_HEIGHT_M * 100:g} cm tall (floor); left out")
            return
        if fp.z_min_m > MAX_BOTTOM_M:
            self.notes.append(f"{where}: its bottom is above the robot; left out")
            return
        self.footprints.append(replace(fp, model=self.model_name))


def _box_footprint(pose: Pose3, size: np.ndarray) -> Footprint:
    axes = pose.rot  # columns: the box's local axes in the world
    half_z = 0.5 * float(np.abs(axes[2, :]) @ size)
    z = float(pose.t_m[2])
    vertical = int(np.argmax(np.abs(axes[2, :])))
    others = [k for k in range(3) if k != vertical]
    if abs(axes[2, vertical]) > math.cos(math.radians(5.0)):
        i, j = sorted(others, key=lambda k: -size[k])
        yaw = math.atan2(axes[1, i], axes[0, i])
        return Footprint(
            "box",
            float(pose.t_m[0]),
            float(pose.t_m[1]),
            float(size[i]),
            float(size[j]),
            yaw,
            z - half_z,
            z + half_z,
        )
    # tilted: the rectangle around the projected corners, along the most horizontal axis
    k = int(np.argmin(np.abs(axes[2, :])))
    yaw = math.atan2(axes[1, k], axes[0, k])
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * 0.5
    corners = (signs * size) @ axes.T
    c, s = math.cos(yaw), math.sin(yaw)
    u = corners[:, 0] * c + corners[:, 1] * s
    v = -corners[:, 0] * s + corners[:, 1] * c
    cx = float(pose.t_m[0] + c * (u.max() + u.min()) / 2 - s * (v.max() + v.min()) / 2)
    cy = float(pose.t_m[1] + s * (u.max() + u.min()) / 2 + c * (v.max() + v.min()) / 2)
    return Footprint(
        "box",
        cx,
        cy,
        float(u.max() - u.min()),
        float(v.max() - v.min()),
        yaw,
        z - half_z,
        z + half_z,
    )


def _cylinder_footprint(pose: Pose3, r: float, length: float) -> Footprint:
    axis = pose.rot[:, 2]
    x, y, z = (float(v) for v in pose.t_m)
    az = abs(float(axis[2]))
    half_z = 0.5 * length * az + r * math.sqrt(max(0.0, 1.0 - az * az))
    if az > math.cos(math.radians(5.0)):
        return Footprint("cylinder", x, y, r, r, 0.0, z - half_z, z + half_z)
    yaw = math.atan2(float(axis[1]), float(axis[0]))
    along = length * math.sqrt(max(0.0, 1.0 - az * az)) + 2 * r * az
    return Footprint("box", x, y, along, 2 * r, yaw, z - half_z, z + half_z)


def _truthy(el: ET.Element | None) -> bool:
    return el is not None and (el.text or "").strip().lower() in ("1", "true")


def parse_sdf(text: bytes | str, source: str, radius_m: float = ROBOT_RADIUS_M) -> World:
    """Build a `World` from SDF text; `source` names the file in error messages."""
    return import_sdf_text(text, source, radius_m).world


def import_sdf_text(text: bytes | str, source: str, radius_m: float = ROBOT_RADIUS_M) -> SdfImport:
    """The world of SDF text and the notes on what was left out or changed."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as err:
        line = err.position[0] if getattr(err, "position", None) else "?"
        raise WorldError(
            f"{source}: line {line}: malformed XML ({err}); a Gazebo world is an SDF XML file"
        ) from None
    world_el = root if root.tag == "world" else root.find("world")
    if world_el is None:
        raise WorldError(
            f"{source}: <world>: no <world> element in <{root.tag}>; a Gazebo world file is <sdf><world>…</world></sdf>"
        )
    reader = _Reader(source)
    states = world_el.findall("state")
    state = states[-1] if states else None
    state_models = {s.get("name"): s for s in state.findall("model")} if state is not None else {}
    deleted: set[str] = set()
    models = list(world_el.findall("model"))
    if state is not None:
        for dels in state.findall("deletions"):
            deleted |= {(n.text or "").strip() for n in dels.findall("name")}
        for ins in state.findall("insertions"):
            models += ins.findall("model")
    seen: set[str] = set()
    for el in models:
        name = el.get("name", "?")
        if name in deleted or name in seen:
            continue
        seen.add(name)
        reader.model(el, Pose3.identity(), state_models.get(name), False, np.ones(3), "")
    reader.includes(world_el, "")
    robot = None
    if reader.robot is not None:
        r = reader.robot.rot
        robot = (
            float(reader.robot.t_m[0]),
            float(reader.robot.t_m[1]),
            math.atan2(r[1, 0], r[0, 0]),
        )
    world, notes = build_world(
        reader.footprints,
        robot,
        source,
        Path(source).stem or "gazebo-world",
        reader.skipped_includes,
        radius_m,
    )
    return SdfImport(world, tuple(dict.fromkeys([*reader.notes, *notes])))


def load_sdf(path: str | os.PathLike[str], radius_m: float = ROBOT_RADIUS_M) -> World:
    """Load a Gazebo `.world` (SDF) file as a `World`; see the module guarantees."""
    return import_sdf(path, radius_m).world


def import_sdf(path: str | os.PathLike[str], radius_m: float = ROBOT_RADIUS_M) -> SdfImport:
    """Load a Gazebo `.world` file: the world and the notes on what was left out or changed."""
    source = str(path)
    try:
        data = Path(source).read_bytes()
    except OSError as err:
        raise WorldError(
            f"{source}: (file): cannot read the file ({err.strerror or err}); give the path of a readable Gazebo .world file"
        ) from None
    return import_sdf_text(data, source, radius_m)
