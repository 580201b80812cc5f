"""The safety governor's rules on hand-built observations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.mapping.grid import FREE, OCCUPIED, OccupancyGrid
from mazebot.msgs import LaserScan, Observation, Odometry, Pose2D, Twist
from mazebot.plugins import governor_sections
from mazebot.safety import Governor
from mazebot.sim.laser import scan_from_config

CFG = MazebotConfig()
FAST = Twist(0.2, 0.0)
BACK = Twist(-0.2, 0.0)  # FAST backwards


def make_scan(t_s: float, range_m: float | None = 3.0, ranges: np.ndarray | None = None):
    c = CFG.laser
    if ranges is None:
        ranges = np.full(c.beams, np.nan if range_m is None else range_m)
    return scan_from_config(c, t_s, ranges)


def free_grid(value: int = FREE, size_m: float = 6.0) -> OccupancyGrid:
    res = 0.05
    n = int(size_m / res)
    return OccupancyGrid(res, -size_m / 2, -size_m / 2, np.full((n, n), value, dtype=np.int8))


def with_box(grid: OccupancyGrid, x0: float, x1: float, y0: float, y1: float) -> OccupancyGrid:
    data = grid.data.copy()
    xs, ys = grid.cell_centres()
    data[(xs >= x0) & (xs <= x1) & (ys >= y0) & (ys <= y1)] = OCCUPIED
    return OccupancyGrid(grid.resolution_m, grid.origin_x_m, grid.origin_y_m, data)


def obs(
    t_s: float,
    pose: Pose2D = Pose2D(),
    scan: LaserScan | str | None = "auto",
    new: bool = True,
    bumpers: tuple[bool, bool, bool] = (False, False, False),
    v_mps: float = 0.0,
) -> Observation:
    s = make_scan(t_s) if scan == "auto" else scan
    return Observation(
        t_s=t_s,
        odom=Odometry(t_s, pose, Twist(v_mps, 0.0)),
        scan=s,  # type: ignore[arg-type]
        scan_is_new=new,
        bumpers=bumpers,
        pose=pose,
    )


def test_open_space_passes_under_max_speed():
    g = Governor(governor_sections(CFG))
    out = g.step(obs(0.0), free_grid(), Twist(0.5, 0.3), 0.0)
    assert out.state == "limited"
    assert out.twist.linear_x <= CFG.contest.max_speed_mps
    assert out.twist.angular_z == 0.3
    out = g.step(obs(0.1), free_grid(), FAST, 0.1)
    assert out.state == "ok" and out.twist == FAST


# how far ahead along the motion the governor looks: 2 ticks at 0.25 m/s + braking to 0.1 m/s
LOOK_M = 2 * 0.25 * 0.1 + (0.25**2 - 0.1**2) / 2.0
NEED_M = CFG.contest.near_distance_m + CFG.safety.near_margin_m


def test_wall_ahead_in_scan_slows_before_near():
    g = Governor(governor_sections(CFG))
    # the laser sits 0.087 m behind the centre: a 0.60 m return is 0.513 m from the centre,
    # 0.335 m from the edge — not near yet, but it will be before a slow-down takes hold.
    out = g.step(obs(0.0, scan=make_scan(0.0, 0.60)), free_grid(), FAST, 0.0)
    assert out.telemetry["clearance_scan_m"] == pytest.approx(0.335 - LOOK_M, abs=1e-3)
    assert out.state == "limited"
    assert out.twist.linear_x <= CFG.contest.near_speed_mps
    # the wall leaves the 60° view (the robot turned round; it backs toward the wall): it is
    # remembered in the odom frame... (a scan whose beams passed where it stood would forget
    # it: tests/test_obstacle_memory.py)
    turned = Pose2D(0.0, 0.0, math.pi)
    out = g.step(obs(0.1, pose=turned, scan=make_scan(0.1, 1.5)), free_grid(), BACK, 0.1)
    assert out.state == "limited"
    assert out.telemetry["clearance_memory_m"] == pytest.approx(0.335 - LOOK_M, abs=0.02)
    # ...for memory_s, then forgotten
    t = CFG.safety.memory_s + 0.2
    out = g.step(obs(t, scan=make_scan(t, 1.5)), free_grid(), FAST, t)
    assert out.state == "ok"


def test_a_wall_far_enough_ahead_allows_the_top_speed():
    g = Governor(governor_sections(CFG))
    r = 0.178 + 0.087 + NEED_M + LOOK_M + 0.02  # just beyond the slow-down distance
    out = g.step(obs(0.0, scan=make_scan(0.0, r)), free_grid(), FAST, 0.0)
    assert out.state == "ok" and out.twist == FAST


def test_memory_follows_the_odometry_frame():
    g = Governor(governor_sections(CFG))
    g.step(obs(0.0, scan=make_scan(0.0, 1.0)), free_grid(), FAST, 0.0)  # wall 0.913 m ahead
    # 0.4 m further on, turned round (the wall out of view, backing toward it), the wall is
    # 0.513 m from the centre
    moved = obs(0.1, pose=Pose2D(0.4, 0.0, math.pi), scan=make_scan(0.1, 3.0))
    out = g.step(moved, free_grid(), BACK, 0.1)
    assert out.telemetry["clearance_memory_m"] == pytest.approx(0.513 - 0.178 - LOOK_M, abs=0.02)
    assert out.state == "limited"


def test_wall_beside_known_only_from_map_slows_and_reverse_counts():
    g = Governor(governor_sections(CFG))
    grid = with_box(free_grid(), -1.0, 1.0, 0.45, 0.6)  # a wall 0.27 m from the left edge
    out = g.step(obs(0.0), grid, Twist(-0.2, 0.0), 0.0)
    assert out.state == "limited"
    assert out.twist.linear_x == pytest.approx(
        -CFG.contest.near_speed_mps * (1 - CFG.safety.speed_margin_frac)
    )
    out = g.step(obs(0.1), grid, FAST, 0.1)
    assert out.state == "limited" and out.twist.linear_x <= CFG.contest.near_speed_mps


def test_driving_along_a_wall_beyond_the_rule_keeps_the_top_speed():
    g = Governor(governor_sections(CFG))
    # a wall parallel to the heading, its near face 0.178 + 0.34 m from the centre: the edge
    # stays 0.34 m (> 0.25 + margin) from it however far the robot drives on
    grid = with_box(free_grid(), -2.0, 2.0, 0.55, 0.7)
    out = g.step(obs(0.0), grid, FAST, 0.0)
    assert out.state == "ok" and out.twist == FAST
    # reversing is always slow: nothing behind is in view
    out = g.step(obs(0.1), grid, Twist(-0.2, 0.0), 0.1)
    assert out.state == "limited" and out.twist.linear_x >= -CFG.contest.near_speed_mps


def _flat_wall_scan(t_s: float, face_m: float) -> LaserScan:
    """A scan facing a flat wall `face_m` ahead of the robot's centre (the laser 0.087 m
    behind it)."""
    c = CFG.laser
    angles = c.angle_min_rad + c.angle_increment_rad * np.arange(c.beams)
    return make_scan(t_s, ranges=(face_m - c.mount_x_m) / np.cos(angles))


@pytest.mark.parametrize("seen_moments_ago", [False, True])
def test_a_map_wall_no_return_confirms_is_kept_further_off(seen_moments_ago: bool) -> None:
    # a wall parallel to the heading, the edge 0.31 m from its cells' near surfaces: beyond
    # near_distance + near_margin (0.29 m), inside it + unconfirmed_margin (0.33 m)
    face_m = 0.178 + 0.31 + 0.035  # the face of cells whose centre is 0.035 m beyond it
    grid = with_box(free_grid(), -2.0, 2.0, face_m, face_m + 0.15)
    g = Governor(governor_sections(CFG))
    t = 0.0
    if seen_moments_ago:  # it faced the wall a moment ago: the returns are remembered
        g.step(obs(t, pose=Pose2D(0.0, 0.0, math.pi / 2), scan=_flat_wall_scan(t, face_m)),
               grid, Twist(0.0, 0.5), t)  # fmt: skip
        t = 0.1
    out = g.step(obs(t), grid, FAST, t)
    d_map = out.telemetry["clearance_map_m"]
    assert NEED_M < d_map <= NEED_M + CFG.safety.unconfirmed_margin_m
    if seen_moments_ago:  # where a return of seconds ago says, with seconds of drift
        assert out.state == "ok" and out.twist == FAST
        assert out.telemetry["map_unconfirmed"] is False
    else:  # only the map says so, with the mapper's pose error of when it drew it
        assert out.state == "limited" and out.twist.linear_x <= CFG.contest.near_speed_mps
        assert out.telemetry["map_unconfirmed"] is True
        assert "only the map remembers" in out.reason
        cfg = CFG.model_copy(
            update={"safety": CFG.safety.model_copy(update={"unconfirmed_margin_m": 0.0})}
        )
        out = Governor(governor_sections(cfg)).step(obs(t), grid, FAST, t)
        assert out.state == "ok"  # the extra margin is what held it


def test_nan_beams_count_as_close():
    g = Governor(governor_sections(CFG))
    r = np.full(CFG.laser.beams, 3.0)
    r[300:340] = np.nan
    out = g.step(obs(0.0, scan=make_scan(0.0, ranges=r)), free_grid(), FAST, 0.0)
    assert out.state == "limited" and out.twist.linear_x <= CFG.contest.near_speed_mps


@pytest.mark.parametrize("which", [0, 1, 2])
def test_pressed_bumper_refuses_forward_motion_but_allows_backing_and_turning(which):
    g = Governor(governor_sections(CFG))
    b = tuple(i == which for i in range(3))
    out = g.step(obs(0.0, bumpers=b), free_grid(), Twist(0.2, 0.5), 0.0)  # type: ignore[arg-type]
    assert out.state == "bumper"
    assert out.twist.linear_x == 0.0 and out.twist.angular_z == 0.5
    out = g.step(obs(0.1, bumpers=b), free_grid(), Twist(-0.2, 0.0), 0.1)  # type: ignore[arg-type]
    assert out.state == "bumper"
    assert -CFG.contest.near_speed_mps <= out.twist.linear_x < 0.0


def test_stale_scan_stops_and_resumes():
    g = Governor(governor_sections(CFG))
    s0 = make_scan(0.0)
    assert g.step(obs(0.0, scan=s0), free_grid(), FAST, 0.0).state == "ok"
    assert g.step(obs(0.4, scan=s0, new=False), free_grid(), FAST, 0.4).state == "ok"
    out = g.step(obs(0.6, scan=s0, new=False), free_grid(), FAST, 0.6)
    assert out.state == "stale_scan" and out.twist == Twist()
    assert "no scan" in out.reason and out.telemetry["reason"] == out.reason
    out = g.step(obs(0.7, scan=make_scan(0.7)), free_grid(), FAST, 0.7)
    assert out.state == "ok" and out.twist == FAST


def test_no_scan_yet_stops():
    out = Governor(governor_sections(CFG)).step(
        obs(0.0, scan=None, new=False), free_grid(), FAST, 0.0
    )
    assert out.state == "stale_scan" and out.twist == Twist()


def test_all_nan_scan_refuses_forward_then_stops_then_resumes():
    g = Governor(governor_sections(CFG))
    nan = make_scan(0.0, None)
    out = g.step(obs(0.0, scan=nan), free_grid(), Twist(0.2, 0.4), 0.0)
    assert out.state == "nan_scan" and out.twist.linear_x == 0.0 and out.twist.angular_z == 0.4
    t = CFG.safety.nan_scan_stop_s + 0.1
    out = g.step(obs(t, scan=make_scan(t, None)), free_grid(), Twist(0.2, 0.4), t)
    assert out.state == "nan_scan" and out.twist == Twist()
    out = g.step(obs(t + 0.1, scan=make_scan(t + 0.1)), free_grid(), FAST, t + 0.1)
    # moving again (the NaN beams are remembered as "closer than range_min": slowly)
    assert out.state == "limited" and out.twist.linear_x > 0


def test_odometry_jump_stops_then_resumes():
    g = Governor(governor_sections(CFG))
    assert g.step(obs(0.0), free_grid(), FAST, 0.0).state == "ok"
    out = g.step(obs(0.1, pose=Pose2D(0.8, 0.0, 0.0)), free_grid(), FAST, 0.1)
    assert out.state == "odom_jump" and out.twist == Twist() and "0.80 m" in out.reason
    t = 0.1 + CFG.safety.odom_jump_hold_s - 0.1
    assert g.step(obs(t, pose=Pose2D(0.8, 0.0, 0.0)), free_grid(), FAST, t).state == "odom_jump"
    t2 = 0.1 + CFG.safety.odom_jump_hold_s + 0.05
    out = g.step(obs(t2, pose=Pose2D(0.81, 0.0, 0.0)), free_grid(), FAST, t2)
    assert out.state == "ok"


def test_nan_odometry_stops():
    out = Governor(governor_sections(CFG)).step(
        obs(0.0, pose=Pose2D(math.nan, 0.0, 0.0)), free_grid(), FAST, 0.0
    )
    assert out.state == "odom_jump" and out.twist == Twist()


def test_time_limit_stops():
    g = Governor(governor_sections(CFG))
    t = CFG.contest.time_limit_s
    assert g.step(obs(t - 0.1), free_grid(), FAST, t - 0.1).state == "ok"
    out = g.step(obs(t), free_grid(), FAST, t)
    assert out.state == "time_limit" and out.twist == Twist()


def test_telemetry_is_json_serialisable():
    import json

    g = Governor(governor_sections(CFG))
    out = g.step(obs(0.0), free_grid(), FAST, 0.0)
    json.dumps(out.telemetry)


def test_a_remembered_contact_blocks_motion_into_it_but_not_turning_or_backing_off():
    g = Governor(governor_sections(CFG))
    grid = free_grid()
    # something too close to see (NaN in the middle of the view) pressed the centre bumper
    r = np.full(CFG.laser.beams, 3.0)
    r[200:440] = np.nan
    g.step(obs(0.0, scan=make_scan(0.0, ranges=r), bumpers=(False, True, False)), grid, FAST, 0.0)
    # released: driving on into the contact is refused, turning in place and reversing are not
    out = g.step(obs(0.1, scan=make_scan(0.1, ranges=r)), grid, Twist(0.05, 0.0), 0.1)
    assert out.state == "blocked" and out.twist.linear_x == 0.0
    out = g.step(obs(0.2, scan=make_scan(0.2, ranges=r)), grid, Twist(0.05, 1.0), 0.2)
    assert out.twist.linear_x == 0.0 and out.twist.angular_z == 1.0
    out = g.step(obs(0.3, scan=make_scan(0.3, ranges=r)), grid, Twist(0.0, 1.0), 0.3)
    assert out.state != "blocked" and out.twist.angular_z == 1.0
    out = g.step(obs(0.4, scan=make_scan(0.4, ranges=r)), grid, Twist(-0.05, 0.0), 0.4)
    assert out.state != "blocked" and out.twist.linear_x == -0.05
    # facing away from it, forward is free again
    away = Pose2D(0.0, 0.0, math.pi)
    out = g.step(obs(0.5, pose=away), grid, Twist(0.05, 0.0), 0.5)
    assert out.state == "ok" and out.twist.linear_x == 0.05


def test_driving_back_to_where_a_bumper_closed_is_refused_before_it_closes_again():
    """A contact point lies 2 cm outside the edge that pressed (`CONTACT_OUT_M`); the blocked
    rule counts from the edge, so coming back at the near speed it stops short of the pose
    that pressed (fault-free random 2: the robot drove back into its press five times)."""
    g = Governor(governor_sections(CFG))
    grid = free_grid()
    r = np.full(CFG.laser.beams, 3.0)
    r[200:440] = np.nan  # too close to see
    g.step(obs(0.0, scan=make_scan(0.0, ranges=r), bumpers=(False, True, False)), grid, FAST, 0.0)
    g.step(obs(0.1, scan=make_scan(0.1, ranges=r)), grid, Twist(-0.099, 0.0), 0.1)
    back = Pose2D(-0.03, 0.0, 0.0)  # backed off 3 cm, coming forward again at the near speed
    out = g.step(obs(0.2, pose=back, scan=make_scan(0.2, ranges=r)), grid, Twist(0.099, 0.0), 0.2)
    assert out.state == "blocked" and out.twist.linear_x == 0.0
    further = Pose2D(-0.15, 0.0, 0.0)  # from further back it may come nearer, slowly
    out = g.step(
        obs(0.3, pose=further, scan=make_scan(0.3, ranges=r)), grid, Twist(0.099, 0.0), 0.3
    )
    assert out.state != "blocked" and out.twist.linear_x > 0.0


def test_a_wall_seen_moments_ago_beside_the_view_blocks_an_arc_into_it():
    g = Governor(governor_sections(CFG))
    grid = free_grid()
    # a wall across y = 0.198 (2 cm from the edge once the robot stands at the origin), seen
    # head-on from 0.3 m back: the scan's centre beams return at 0.585 m
    back = Pose2D(0.0, -0.3, math.pi / 2)
    r = np.full(CFG.laser.beams, np.nan)
    r[310:330] = 0.585
    g.step(obs(0.0, pose=back, scan=make_scan(0.0, ranges=r)), grid, Twist(), 0.0)
    # now at the origin facing +x: the wall is beside the view, only the memory holds it
    out = g.step(obs(0.1), grid, Twist(0.09, 3.0), 0.1)  # a tight left arc into it
    assert out.state == "blocked" and out.twist.linear_x == 0.0
    assert out.telemetry["blocked_bumper"] == 0  # the left bumper would close
    out = g.step(obs(0.2), grid, Twist(0.09, -1.0), 0.2)  # arcing away from it
    assert out.state != "blocked" and out.twist.linear_x > 0
    # returns older than contact_memory_s no longer block (they carry odometry drift)
    t = CFG.safety.contact_memory_s + 0.5
    out = g.step(obs(t), grid, Twist(0.09, 3.0), t)
    assert out.state != "blocked"


def test_without_blocking_a_remembered_contact_only_slows_the_robot():
    """`blocking=False` (a strategy that navigates by its bumpers: `grid`) drives on at the
    near speed where the blocking governor refuses."""
    grid = free_grid()
    r = np.full(CFG.laser.beams, 3.0)
    r[200:440] = np.nan
    states = {}
    for blocking in (True, False):
        g = Governor(governor_sections(CFG), blocking=blocking)
        first = obs(0.0, scan=make_scan(0.0, ranges=r), bumpers=(False, True, False))
        g.step(first, grid, FAST, 0.0)
        out = g.step(obs(0.1, scan=make_scan(0.1, ranges=r)), grid, Twist(0.05, 0.0), 0.1)
        states[blocking] = (out.state, out.twist.linear_x)
    assert states[True] == ("blocked", 0.0)
    assert states[False][0] != "blocked" and states[False][1] == 0.05


@pytest.mark.parametrize(("wall_y_m", "refused"), [(0.225, False), (0.175, True)])
def test_the_map_refuses_motion_only_where_the_planners_would_not_route(wall_y_m, refused):
    """One passability (`safety.map_pass_m`, nbv's lethal distance): a gap whose occupied cell
    centres lie 0.225 m either side of the route (a 0.45 m gap) is driven into; cells 0.175 m
    off the route are nearer than `map_pass_m` and refuse the approach."""
    assert CFG.safety.map_pass_m == pytest.approx(0.20)
    g = Governor(governor_sections(CFG))
    grid = free_grid()
    for y in (wall_y_m, -wall_y_m):
        grid = with_box(grid, 0.05, 0.6, y - 0.01, y + 0.01)
    g.step(obs(0.0), grid, Twist(), 0.0)
    out = g.step(obs(0.1), grid, Twist(0.1, 0.0), 0.1)
    assert (out.state == "blocked") == refused
    assert (out.twist.linear_x == 0.0) == refused
