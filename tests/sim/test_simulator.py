"""The simulated TurtleBot 2: kinematics, contacts and bumpers, the Kinect laser, determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.msgs import BumperEvent, Pose2D, Twist
from mazebot.plugins import simulator_sections
from mazebot.sim import Simulator, bumper_for_angle
from mazebot.sim.geometry import WorldGeometry
from mazebot.world.model import Box, Cylinder, World, distance_to_obstacles

R = 0.178


def quiet_config() -> MazebotConfig:
    return MazebotConfig.model_validate(
        {"laser": {"noise_sigma_m": 0.0}, "odometry": {"encoder_noise_frac": 0.0}}
    )


def sim(world: World, config: MazebotConfig | None = None, seed: int = 0) -> Simulator:
    return Simulator(
        world, simulator_sections(config or quiet_config()), np.random.default_rng(seed)
    )


@pytest.mark.parametrize(
    ("angle_deg", "bumper"),
    [(0, BumperEvent.CENTER), (30, BumperEvent.CENTER), (-30, BumperEvent.CENTER),
     (30.01, BumperEvent.LEFT), (90, BumperEvent.LEFT), (-30.01, BumperEvent.RIGHT),
     (-90, BumperEvent.RIGHT)],
)  # fmt: skip
def test_bumper_ranges_follow_gazebo_ros_kobuki(angle_deg: float, bumper: int) -> None:
    assert bumper_for_angle(math.radians(angle_deg)) == bumper


@pytest.mark.parametrize(
    ("angle_deg", "bumper"),
    [(0, BumperEvent.CENTER), (45, BumperEvent.LEFT), (-45, BumperEvent.RIGHT),
     (80, BumperEvent.LEFT), (-80, BumperEvent.RIGHT)],
)  # fmt: skip
def test_bumper_side_for_contact_angle(angle_deg: float, bumper: int) -> None:
    # a cylinder touching the footprint at that bearing from the heading
    yaw = 0.4
    b = yaw + math.radians(angle_deg)
    cyl = Cylinder(
        2.0 + (R + 0.2 + 0.0005) * math.cos(b), 2.0 + (R + 0.2 + 0.0005) * math.sin(b), 0.2
    )
    s = sim(World(4.0, 4.0, (cyl,), Pose2D(2.0, 2.0, yaw)))
    s.reset()
    step = s.step(Twist(0.0, 0.0))
    assert step.contact
    assert step.bumpers[bumper]
    assert sum(step.bumpers) == 1
    assert step.bumper_events == (BumperEvent(step.t_s, bumper, BumperEvent.PRESSED),)


def test_no_bumper_for_contact_behind() -> None:
    assert bumper_for_angle(math.radians(150)) is None
    assert bumper_for_angle(math.radians(-120)) is None


def test_driving_into_a_wall_stops_at_the_surface_and_releases_on_backing_off() -> None:
    s = sim(World(4.0, 4.0, (), Pose2D(1.0, 2.0, math.pi)))
    s.reset()
    pressed = None
    for _ in range(80):
        st = s.step(Twist(0.25, 0.0))
        assert st.penetration_m == 0.0
        if st.bumper_events:
            pressed = st
    assert pressed is not None and pressed.bumpers[BumperEvent.CENTER]
    assert st.true_pose.x_m == pytest.approx(R, abs=2e-3)
    released = []
    for _ in range(20):
        released.extend(s.step(Twist(-0.2, 0.0)).bumper_events)
    assert BumperEvent.RELEASED in [e.state for e in released]


def test_sliding_along_a_wall_never_goes_deeper() -> None:
    s = sim(World(4.0, 4.0, (Box(2.0, 2.0, 2.0, 0.4, 0.0),), Pose2D(1.0, 1.3, math.radians(40))))
    s.reset()
    for _ in range(100):
        st = s.step(Twist(0.25, 0.0))
        d = distance_to_obstacles(s.world, np.array(st.true_pose.x_m), np.array(st.true_pose.y_m))
        assert float(d) >= R - 1e-9
    assert st.true_pose.x_m > 2.0  # it slid along the box's lower face


def test_acceleration_limits_and_command_timeout() -> None:
    s = sim(World(10.0, 10.0, (), Pose2D(2.0, 5.0, 0.0)))
    s.reset()
    st = s.step(Twist(0.5, 0.0))
    assert st.odom.twist.linear_x == pytest.approx(0.1)  # 1.0 m/s² × 0.1 s
    for _ in range(9):
        st = s.step(Twist(0.5, 0.0))
    assert st.odom.twist.linear_x == pytest.approx(0.5)
    # commands stop: after the 0.6 s timeout the base brakes to a stop
    speeds = [s.step(None).odom.twist.linear_x for _ in range(20)]
    assert speeds[4] == pytest.approx(0.5)  # still within 0.6 s of the last command
    assert speeds[-1] == pytest.approx(0.0)


def test_laser_nan_below_minimum_range() -> None:
    # laser 0.087 m behind the centre; wall 0.3 m ahead of the centre → 0.387 m < 0.45 m
    s = sim(World(4.0, 4.0, (), Pose2D(3.7, 2.0, 0.0)))
    scan = s.reset().scan
    assert scan is not None
    assert len(scan.ranges) == 640
    assert np.isnan(scan.ranges).all()
    assert scan.angle_min == pytest.approx(-0.5216)
    assert scan.angle_increment == pytest.approx(0.0016367)


def test_beams_hit_a_box_corner_and_a_cylinder_at_known_ranges() -> None:
    geo = WorldGeometry.from_world(
        World(10.0, 10.0, (Box(5.0, 5.0, 1.0, 1.0, 45.0), Cylinder(5.0, 8.0, 0.5)))
    )
    corner_x = 5.0 - math.sqrt(0.5)  # the box's left corner (a diamond)
    r = geo.cast(1.0, 5.0, np.array([0.0]), 20.0)
    assert r[0] == pytest.approx(corner_x - 1.0, abs=1e-9)
    r = geo.cast(5.0, 5.9, np.array([math.pi / 2]), 20.0)  # up, into the cylinder
    assert r[0] == pytest.approx(8.0 - 0.5 - 5.9, abs=1e-9)
    # a grazing ray just below the corner misses the box but hits the far wall
    r = geo.cast(1.0, 5.0 + math.sqrt(0.5) + 1e-3, np.array([0.0]), 20.0)
    assert r[0] == pytest.approx(9.0, abs=1e-9)


def test_scan_ranges_in_the_simulator_match_geometry() -> None:
    world = World(6.0, 6.0, (Cylinder(4.0, 3.0, 0.3),), Pose2D(2.0, 3.0, 0.0))
    scan = sim(world).reset().scan
    assert scan is not None
    mid = int(np.argmin(np.abs(scan.angles_rad)))
    assert abs(scan.angles_rad[mid]) < 0.001
    # laser at x = 2 − 0.087; the cylinder's front at x = 3.7
    assert scan.ranges[mid] == pytest.approx(3.7 - (2.0 - 0.087), abs=1e-3)


def test_laser_noise_is_gaussian_with_configured_sigma() -> None:
    cfg = MazebotConfig.model_validate({"laser": {"noise_sigma_m": 0.02}})
    world = World(6.0, 6.0, (), Pose2D(3.0, 3.0, 0.0))
    s = Simulator(world, simulator_sections(cfg), np.random.default_rng(3))
    s.reset()
    exact = WorldGeometry.from_world(world).cast(3.0 - 0.087, 3.0, s.laser._offsets, 20.0)
    errs = np.concatenate([s.step(Twist()).scan.ranges - exact for _ in range(20)])
    assert np.std(errs) == pytest.approx(0.02, rel=0.1)


def _trajectory(seed: int) -> np.ndarray:
    world = World(4.87, 4.87, (Box(2.5, 2.5, 1.0, 0.3, 30.0),), Pose2D(1.0, 1.0, 0.3))
    s = Simulator(world, simulator_sections(MazebotConfig()), np.random.default_rng(seed))
    s.reset()
    out = []
    for k in range(300):
        st = s.step(Twist(0.2, 0.5 * math.sin(k / 20)))
        out.append(
            (st.true_pose.x_m, st.true_pose.y_m, st.odom.pose.x_m, np.nansum(st.scan.ranges))
        )
    return np.array(out)


def test_same_seed_same_trajectory_other_seed_differs() -> None:
    a, b, c = _trajectory(7), _trajectory(7), _trajectory(8)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_odometry_drifts_from_the_true_path_with_the_default_bias() -> None:
    world = World(20.0, 20.0, (), Pose2D(2.0, 10.0, 0.0))
    s = Simulator(world, simulator_sections(MazebotConfig()), np.random.default_rng(1))
    s.reset()
    for _ in range(400):  # 40 s straight at 0.25 m/s commanded
        st = s.step(Twist(0.25, 0.0))
    true_rel = st.true_pose.relative_to(world.start)
    assert true_rel.y_m < -0.3  # the robot veers to the right
    err = math.hypot(true_rel.x_m - st.odom.pose.x_m, true_rel.y_m - st.odom.pose.y_m)
    assert 0.005 < err < 1.0  # odometry follows, with a small drift
