"""Gazebo SDF import: the course's two worlds (values read from the files by hand) and small SDF."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import pytest

from mazebot.errors import WorldError
from mazebot.world.footprint import inside_arena, start_fits
from mazebot.world.io import load_world, save_world
from mazebot.world.model import Box, Cylinder, World
from mazebot.world.sdf import import_sdf, import_sdf_text, load_sdf, parse_sdf

# ---------------------------------------------------------------- the course's worlds (shared data)

WORLD_2020 = "worlds/gazebo/mie443-2020-world_1.world"


@pytest.fixture(scope="module")
def world_2020(shared_file: Callable[[str], Path]) -> World:
    return load_sdf(shared_file(WORLD_2020))


@pytest.fixture(scope="module")
def world_2021(shared_file: Callable[[str], Path]) -> World:
    return load_sdf(shared_file("worlds/gazebo/mie443-2021-world_practice.world"))


def near(world: World, x: float, y: float, tol: float = 2e-3) -> list:
    return [o for o in world.obstacles if abs(o.x_m - x) < tol and abs(o.y_m - y) < tol]


def test_2020_arena_and_counts(world_2020: World) -> None:
    # border_Left/Right at x = ∓2.45 (state: -2.45001, 2.45), 0.02 thick; border_Bot/Top at
    # y = -1.84002 / 1.84001, 0.02 thick: inner 4.88 x 3.66 m
    assert (world_2020.width_m, world_2020.height_m) == (4.88, 3.66)
    # 5 static boxes + 2 static cylinders, the four borders are walls
    assert (len(world_2020.boxes), len(world_2020.cylinders)) == (5, 2)
    assert world_2020.start is None  # no robot saved in this world


def test_2020_state_poses_and_scale(world_2020: World) -> None:
    # origin = inner lower-left corner = (-2.45001 + 0.01, -1.84002 + 0.01)
    ox, oy = -2.44001, -1.83002
    # cylinder_1_clone: the body says (1.55196, 1.13818); the state moved it to (1.59172, 0.652449)
    (cyl,) = near(world_2020, 1.59172 - ox, 0.652449 - oy)
    assert cyl == Cylinder(pytest.approx(4.0317, abs=1e-4), pytest.approx(2.4825, abs=1e-4), 0.3)
    assert not near(world_2020, 1.55196 - ox, 1.13818 - oy, tol=0.05)
    # box_1: size 0.16 x 1, state scale (1, 1.9931, 1), state pose (0.645059, 4e-06), yaw ≈ 0:
    # its long side is local y, so it stands along the world's y axis
    (box,) = near(world_2020, 0.645059 - ox, 4e-06 - oy)
    assert isinstance(box, Box)
    assert (box.length_m, box.width_m) == (1.9931, 0.16)
    assert box.yaw_deg == pytest.approx(90.0, abs=0.01)
    # box_1_clone_clone: size 0.16 x 1.10724, scale 0.822784 -> 0.911 long, state yaw -1.57648
    (box,) = near(world_2020, 1.02354 - ox, -0.915799 - oy)
    assert box.length_m == pytest.approx(1.10724 * 0.822784, abs=1e-4)
    assert box.yaw_deg == pytest.approx(math.degrees(-1.57648) + 90.0 + 180.0, abs=0.01)


def test_2021_arena_counts_and_start(world_2021: World) -> None:
    # walls_2 at (-0.022836, 0.02028), links at ±3 m, 0.15 thick: inner 5.85 x 5.85 m
    assert (world_2021.width_m, world_2021.height_m) == (5.85, 5.85)
    # 16 box_1* models, 8 of the 9 Untitled_small (one lies beyond the bottom wall),
    # invisibleWall; 8 cylinders; the shortBox models are not static and the robot is skipped
    assert (len(world_2021.boxes), len(world_2021.cylinders)) == (25, 8)
    assert not [b for b in world_2021.boxes if (b.length_m, b.width_m) == (1.0, 1.0)]
    # mobile_base in the state at (0.637452, -1.92654), yaw 0.506209;
    # inner corner = (-0.022836 - 3 + 0.075, 0.02028 - 3 + 0.075) = (-2.947836, -2.90472)
    s = world_2021.start
    assert s is not None
    assert (s.x_m, s.y_m) == (pytest.approx(3.5853, abs=1e-4), pytest.approx(0.9782, abs=1e-4))
    assert s.yaw_rad == pytest.approx(0.506209, abs=1e-4)


def test_2021_positions(world_2021: World) -> None:
    ox, oy = -2.947836, -2.90472
    (inv,) = near(world_2021, -2.38151 - ox, -0.100183 - oy)  # invisibleWall, 1.01 x 1 x 0.2
    assert isinstance(inv, Box) and (inv.length_m, inv.width_m) == (1.01, 1.0)
    (cyl,) = near(world_2021, -2.12191 - ox, -1.51039 - oy)  # cylinder_1 (state pose)
    assert isinstance(cyl, Cylinder) and cyl.radius_m == 0.3
    # Untitled_small_clone_0: 0.23 long along y at y = -2.8287, it pokes 0.039 m into the bottom
    # wall and is trimmed to the part inside the arena
    (small,) = near(world_2021, 0.195531 - ox, 0.0956, tol=3e-3)
    assert isinstance(small, Box) and small.length_m == pytest.approx(0.23 - 0.0392, abs=1e-3)


def test_2021_import_notes_name_every_change(shared_file: Callable[[str], Path]) -> None:
    notes = import_sdf(shared_file("worlds/gazebo/mie443-2021-world_practice.world")).notes
    assert sorted(n.split(":")[0] for n in notes) == [
        "model 'Untitled_small'",  # beyond the bottom wall
        "model 'Untitled_small_clone_0'",  # trimmed
        "model 'Untitled_small_clone_2'",  # trimmed
        "model 'invisibleWall'",  # 0.2 m tall
        "model 'shortBox_0_0'",  # not static
        "model 'shortBox_0_0_0'",
    ]


def test_imported_worlds_are_valid_and_round_trip(
    world_2020: World, world_2021: World, tmp_path: Path
) -> None:
    for w in (world_2020, world_2021):
        assert all(inside_arena(o, w.width_m, w.height_m) for o in w.obstacles)
        assert w.start is None or start_fits(w, w.start)
        p = tmp_path / f"{w.name}.yaml"
        save_world(w, p)
        assert load_world(p) == w


def test_load_world_dispatches_on_extension(
    shared_file: Callable[[str], Path], world_2020: World
) -> None:
    assert load_world(shared_file(WORLD_2020)) == world_2020


# ---------------------------------------------------------------- small SDF written here


def box_model(
    name: str,
    x: float,
    y: float,
    sx: float,
    sy: float,
    yaw: float = 0.0,
    static: bool = True,
    extra: str = "",
) -> str:
    return f"""
    <model name='{name}'>
      <static>{int(static)}</static>
      <pose>{x} {y} 0.25 0 0 {yaw}</pose>
      <link name='link'>
        <collision name='collision'><geometry><box><size>{sx} {sy} 0.5</size></box></geometry></collision>
        <visual name='visual'><geometry><box><size>9 9 9</size></box></geometry></visual>
      </link>{extra}
    </model>"""


def walls(w: float = 4.0, h: float = 3.0, t: float = 0.1) -> str:
    """Four wall models around [-w/2, w/2] x [-h/2, h/2] (inner faces)."""
    return (
        box_model("wall_bottom", 0, -h / 2 - t / 2, w + 2 * t, t)
        + box_model("wall_top", 0, h / 2 + t / 2, w + 2 * t, t)
        + box_model("wall_left", -w / 2 - t / 2, 0, h, t, yaw=math.pi / 2)
        + box_model("wall_right", w / 2 + t / 2, 0, h, t, yaw=math.pi / 2)
    )


def sdf(body: str, state: str = "") -> str:
    return (
        f"<?xml version='1.0'?><sdf version='1.6'><world name='default'>{body}{state}</world></sdf>"
    )


def test_walls_become_the_arena() -> None:
    w = parse_sdf(sdf(walls() + box_model("b", 0.5, 0.25, 0.4, 0.2)), "t.world")
    assert (w.width_m, w.height_m) == (4.0, 3.0)
    assert w.obstacles == (Box(2.5, 1.75, 0.4, 0.2, 0.0),)


def test_state_block_overrides_pose_and_scale() -> None:
    state = """<state world_name='default'>
      <model name='b'><pose>1 -1 0.25 0 0 0</pose><scale>1 2.5 1</scale>
        <link name='link'><pose>1 -1 0.25 0 0 0</pose></link></model>
      <model name='c'><pose>-1 0.5 0.3 0 0 0</pose><scale>2 2 1</scale></model>
    </state>"""
    cyl = """<model name='c'><static>1</static><pose>0 0 0.3 0 0 0</pose><link name='link'>
      <collision name='k'><geometry><cylinder><radius>0.1</radius><length>0.6</length></cylinder></geometry></collision>
    </link></model>"""
    w = parse_sdf(sdf(walls() + box_model("b", 0.5, 0.25, 0.2, 0.4) + cyl, state), "t.world")
    # box 0.2 x 0.4 scaled to 0.2 x 1.0: its length (1.0) runs along y
    assert Box(3.0, 0.5, 1.0, 0.2, 90.0) in w.obstacles
    assert Cylinder(1.0, 2.0, 0.2) in w.obstacles


def test_link_state_pose_wins_over_model_state_pose() -> None:
    state = """<state world_name='default'>
      <model name='b'><pose>0 0 0 0 0 0</pose><link name='link'><pose>-1 1 0.25 0 0 0</pose></link></model>
    </state>"""
    w = parse_sdf(sdf(walls() + box_model("b", 0.5, 0.25, 0.4, 0.2), state), "t.world")
    assert w.obstacles == (Box(1.0, 2.5, 0.4, 0.2, 0.0),)


def test_non_static_models_skipped_robot_gives_start() -> None:
    robot = """<model name='mobile_base'><pose>1 0.5 0 0 0 1.0</pose><link name='base_footprint'>
      <collision name='base'><geometry><cylinder><radius>0.178</radius><length>0.1</length></cylinder></geometry></collision>
    </link></model>"""
    body = walls() + box_model("loose", 0.5, 0.25, 0.4, 0.2, static=False) + robot
    w = parse_sdf(sdf(body), "t.world")
    assert w.obstacles == ()
    assert w.start is not None
    assert (w.start.x_m, w.start.y_m) == (3.0, 2.0)
    assert w.start.yaw_rad == pytest.approx(1.0, abs=1e-4)


def test_robot_start_inside_an_obstacle_is_dropped() -> None:
    robot = "<model name='turtlebot'><pose>0.5 0.25 0 0 0 0</pose></model>"
    w = parse_sdf(sdf(walls() + box_model("b", 0.5, 0.25, 0.4, 0.2) + robot), "t.world")
    assert w.start is None and len(w.obstacles) == 1


def test_nested_models_links_and_collisions_compose() -> None:
    # model at (0.5, 0) turned 90°; link at (1, 0) in the model -> (0.5, 1) turned 90°;
    # collision at (0.5, 0) in the link -> (0.5, 1.5); a nested model at (0, -1) in the outer
    # model -> (1.5, 0) with a second link rotated by a further 90°
    body = (
        walls(6.0, 6.0)
        + """
    <model name='outer'><static>1</static><pose>0.5 0 0 0 0 1.5707963267948966</pose>
      <link name='a'><pose>1 0 0 0 0 0</pose>
        <collision name='c1'><pose>0.5 0 0.2 0 0 0</pose><geometry><box><size>0.6 0.2 0.4</size></box></geometry></collision>
        <collision name='c2'><pose>0 0 0.2 0 0 0</pose><geometry><cylinder><radius>0.1</radius><length>0.4</length></cylinder></geometry></collision>
      </link>
      <model name='inner'><pose>0 -1 0 0 0 0</pose>
        <link name='l'><pose>0 0 0.2 0 0 1.5707963267948966</pose>
          <collision name='c'><geometry><box><size>0.8 0.3 0.4</size></box></geometry></collision>
        </link>
      </model>
    </model>"""
    )
    w = parse_sdf(sdf(body), "t.world")
    got = sorted(w.obstacles, key=lambda o: (o.x_m, o.y_m))
    # arena origin (-3, -3)
    assert got == sorted(
        [Box(3.5, 4.5, 0.6, 0.2, 90.0), Cylinder(3.5, 4.0, 0.1), Box(4.5, 3.0, 0.8, 0.3, 0.0)],
        key=lambda o: (o.x_m, o.y_m),
    )


def test_lying_cylinder_and_tall_shapes() -> None:
    lying = """<model name='log'><static>1</static><pose>0 0 0.1 1.5707963267948966 0 0</pose><link name='l'>
      <collision name='c'><geometry><cylinder><radius>0.1</radius><length>1.0</length></cylinder></geometry></collision>
    </link></model>
    <model name='shelf'><static>1</static><pose>1 1 1.5 0 0 0</pose><link name='l'>
      <collision name='c'><geometry><box><size>0.5 0.5 0.1</size></box></geometry></collision>
    </link></model>"""
    w = parse_sdf(sdf(walls() + lying), "t.world")
    # a cylinder lying along the world's y: a 1.0 x 0.2 footprint; the shelf is above the robot
    assert w.obstacles == (Box(2.0, 1.5, 1.0, 0.2, 90.0),)


def test_rotated_arena() -> None:
    yaw = math.radians(30)
    c, s = math.cos(yaw), math.sin(yaw)

    def at(x: float, y: float, name: str, sx: float, sy: float, extra_yaw: float = 0.0) -> str:
        return box_model(name, c * x - s * y, s * x + c * y, sx, sy, yaw + extra_yaw)

    t = 0.1
    body = (
        at(0, -1.55, "w0", 4.2, t)
        + at(0, 1.55, "w1", 4.2, t)
        + at(-2.05, 0, "w2", 3.0, t, math.pi / 2)
        + at(2.05, 0, "w3", 3.0, t, math.pi / 2)
        + at(0.5, 0.25, "b", 0.4, 0.2)
    )
    w = parse_sdf(sdf(body), "t.world")
    assert (w.width_m, w.height_m) == (4.0, 3.0)
    (b,) = w.obstacles
    assert isinstance(b, Box)
    assert (b.x_m, b.y_m, b.length_m, b.width_m) == (2.5, 1.75, 0.4, 0.2)
    assert b.yaw_deg == pytest.approx(0.0, abs=1e-3)


def test_deleted_and_inserted_models_in_state() -> None:
    state = f"""<state world_name='default'><insertions>{box_model("new", -1, -1, 0.3, 0.3)}</insertions>
      <deletions><name>b</name></deletions></state>"""
    w = parse_sdf(sdf(walls() + box_model("b", 0.5, 0.25, 0.4, 0.2), state), "t.world")
    assert w.obstacles == (Box(1.0, 0.5, 0.3, 0.3, 0.0),)


def test_malformed_xml_is_one_line_error(tmp_path: Path) -> None:
    p = tmp_path / "bad.world"
    p.write_text("<sdf><world name='x'>\n<model name='a'>\n</world></sdf>")
    with pytest.raises(WorldError) as info:
        load_world(p)
    msg = str(info.value)
    assert msg.startswith(f"{p}: line 3: malformed XML") and "\n" not in msg


@pytest.mark.parametrize(
    ("text", "expect"),
    [
        ("<sdf version='1.6'><model name='m'/></sdf>", "no <world> element"),
        (sdf(box_model("b", 0, 0, 0.4, 0.2)), "found no long thin static box"),
        (
            sdf(
                box_model("wb", 0, -1.55, 4.2, 0.1)
                + box_model("wl", -2.05, 0, 3, 0.1, math.pi / 2)
                + box_model("wr", 2.05, 0, 3, 0.1, math.pi / 2)
            ),
            "no wall along the top side",
        ),
        (
            sdf(walls() + box_model("b", 0, 0, 0.4, 0.2).replace("0.4 0.2 0.5", "0.4 zero 0.5")),
            "expected 3 numbers",
        ),
        (
            sdf(
                walls()
                + box_model("b", 0, 0, 0.4, 0.2).replace(
                    "<pose>0 0 0.25 0 0 0.0</pose>", "<pose>0 0</pose>"
                )
            ),
            "model 'b' <pose>: expected 6 numbers",
        ),
    ],
)
def test_bad_sdf_is_one_line_error(text: str, expect: str) -> None:
    with pytest.raises(WorldError) as info:
        parse_sdf(text, "t.world")
    msg = str(info.value)
    assert msg.startswith("t.world: ") and expect in msg and "\n" not in msg


def test_unreadable_sdf(tmp_path: Path) -> None:
    with pytest.raises(WorldError, match="cannot read the file"):
        load_sdf(tmp_path / "none.world")


# ---------------------------------------------------------------- notes on what import changed


def notes_of(body: str, state: str = "") -> tuple[str, ...]:
    return import_sdf_text(sdf(body, state), "t.world").notes


def test_no_notes_for_a_plain_maze() -> None:
    ground = """<model name='ground_plane'><static>1</static><link name='link'>
      <collision name='c'><geometry><plane><normal>0 0 1</normal></plane></geometry></collision>
    </link></model>"""
    assert notes_of(walls() + ground + box_model("b", 0.5, 0.25, 0.4, 0.2)) == ()


def test_each_model_left_out_is_noted() -> None:
    mesh = """<model name='statue'><static>1</static><link name='l'><collision name='c'>
      <geometry><mesh><uri>model://statue/m.dae</uri></mesh></geometry></collision></link></model>"""
    flat = box_model("rug", 0.0, 0.0, 0.5, 0.5).replace("0.5 0.5 0.5", "0.5 0.5 0.005")
    body = (
        walls()
        + "<include><uri>model://sun</uri></include>"
        + box_model("loose", 0.5, 0.25, 0.4, 0.2, static=False)
        + box_model("far", 5.0, 0.0, 0.3, 0.3)
        + mesh
        + flat
    )
    notes = notes_of(body)
    assert len(notes) == 5 and all("\n" not in n for n in notes)
    assert "<include> model://sun: included models are not read; left out" in notes
    assert "model 'loose': not static (Gazebo may move it); left out" in notes
    assert "model 'far': outside the walls; left out" in notes
    assert any(n.startswith("model 'statue'") and "<mesh>" in n for n in notes)
    assert any(n.startswith("model 'rug'") and "under 1 cm" in n for n in notes)


def test_changes_are_noted_trim_low_gap_and_start() -> None:
    low = (
        box_model("kerb", -1.0, 0.0, 0.5, 0.2)
        .replace("<pose>-1.0 0.0 0.25 0 0 0.0</pose>", "<pose>-1.0 0.0 0.1 0 0 0.0</pose>")
        .replace("0.5 0.2 0.5", "0.5 0.2 0.2")
    )
    poking = box_model("poke", 1.9, 0.0, 0.4, 0.2)  # 0.1 m into the right wall
    robot = "<model name='mobile_base'><pose>-1.0 0.0 0 0 0 0</pose></model>"  # on the kerb
    gap = walls().replace("4.2 0.1 0.5", "3.0 0.1 0.5", 1)  # the bottom wall 3 of 4 m
    w, notes = (lambda r: (r.world, r.notes))(import_sdf_text(sdf(gap + low + poking + robot), "t"))
    assert w.start is None and len(w.obstacles) == 2
    assert "model 'poke': reaches into a wall; trimmed to the part inside" in notes
    assert any(n.startswith("model 'kerb': 0.20 m tall, kept as a full-height") for n in notes)
    assert any(n.startswith("walls: the bottom walls cover 3.00 of 4.00 m") for n in notes)
    assert any(n.startswith("robot: its start (1, 1.5) is not free space") for n in notes)
