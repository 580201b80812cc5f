"""The brain under faults, in the real run loop: odometry jumps and resets are re-anchored so
SLAM keeps its map and pose; the governor stops while it happens and the robot moves on."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from mazebot.brain import Brain
from mazebot.config import MazebotConfig, with_overrides
from mazebot.mapping.trust import TrustReport
from mazebot.msgs import Odometry, Pose2D, Twist
from mazebot.relocalise import RelocResult
from mazebot.runner import Episode, RunSpec
from mazebot.sim.laser import scan_from_config
from mazebot.world.model import Box, World
from mazebot.world.resolve import resolve_world


def test_slam_keeps_its_map_and_pose_through_an_odometry_reset_and_a_jump(
    tmp_path: Path,
) -> None:
    f = tmp_path / "odom.yaml"
    f.write_text(
        "version: 1\nfaults:\n  - {kind: odom_reset, at_s: 12}\n"
        "  - {kind: odom_jump, at_s: 20, dx_m: 0.7, dy_m: -0.4, dyaw_deg: 35}\n"
    )
    cfg = with_overrides(MazebotConfig(), {"faults.file": str(f)})
    ep = Episode(RunSpec(resolve_world(None, 2), cfg, "frontier", "slam", seed=2, time_s=32.0))
    states: list[tuple[float, str]] = []
    while ep.t_s < 32.0 - 1e-9 and not ep.done:
        fr = ep.step()
        states.append((fr.t_s, fr.safety_state["state"]))
    res = ep.finish(0.0, "time")
    jumps = [t for t, s in states if s == "odom_jump"]
    assert jumps and 12.0 <= jumps[0] <= 12.2 and any(20.0 <= t <= 20.2 for t in jumps)
    assert len(jumps) <= 2 * 6 + 2  # held ≈ 0.5 s each time, then released
    assert res.measures["maps_lost"] == 0
    assert res.measures["fault_recovery_max_s"] is not None
    assert res.measures["fault_recovery_max_s"] <= 5.0
    last = res.trajectory[-1]
    true_map = ep.start.inverse().compose(type(ep.start)(last[1], last[2], last[3]))
    err = math.hypot(true_map.x_m - last[7], true_map.y_m - last[8])
    assert err < 0.15  # the estimate did not follow the jumped odometry
    assert res.measures["violations"] == 0


def test_the_fault_schedule_follows_the_seed_alone_and_leaves_the_sensor_noise_alone() -> None:
    cfg = with_overrides(MazebotConfig(), {"faults.preset": "all"})

    def episode(maze: int, config: MazebotConfig, seed: int = 3) -> Episode:
        return Episode(RunSpec(resolve_world(None, maze), config, "wander", "odom", seed, 120.0))

    a, b = episode(1, cfg), episode(2, cfg)
    assert a.faults is not None and b.faults is not None
    assert len(a.faults.schedule.events) > 3
    assert a.faults.schedule.as_list() == b.faults.schedule.as_list()  # the maze plays no part
    assert episode(1, cfg, 4).faults.schedule.as_list() != a.faults.schedule.as_list()
    first = min(e["start_s"] for e in a.faults.schedule.as_list() if e["kind"] != "veer")
    quiet = with_overrides(MazebotConfig(), {"faults.preset": "dropout", "faults.first_s": 8.0})
    plain, faulty = episode(1, MazebotConfig()), episode(1, quiet)
    assert first > 0
    for _ in range(70):  # the same scans, noise and all, until the first fault can start
        plain.step(), faulty.step()
        fs, ps = faulty._last.scan, plain._last.scan
        assert (fs is None) == (ps is None)
        assert fs is None or np.array_equal(fs.ranges, ps.ranges, equal_nan=True)
        assert faulty._last.odom == plain._last.odom


def _kidnapped_behind_a_wall(tmp_path: Path, **overrides: object) -> list[tuple[float, str, str]]:
    """A room split by a wall at x = 1.3 m; the robot, looking around at the start, is lifted
    over it at 3 s (1.4 m along +x) into space its map has never seen: every return then ends on
    unknown cells, so nothing lands on mapped free space. (t, trust state, reason) per tick."""
    f = tmp_path / "kidnap.yaml"
    f.write_text(
        "version: 1\nfaults:\n"
        "  - {kind: kidnap, at_s: 3, distance_m: 1.4, direction_deg: 0, turn_deg: 0}\n"
    )
    world = World(4.5, 3.2, (Box(1.3, 1.6, 0.1, 2.2),), Pose2D(0.5, 1.6, 0.0), "split")
    cfg = with_overrides(MazebotConfig(), {"faults.file": str(f), **overrides})
    ep = Episode(RunSpec(world, cfg, "nbv", "slam", seed=1, time_s=7.0))
    out = []
    while ep.t_s < 7.0 - 1e-9 and not ep.done:
        fr = ep.step()
        rep = ep.brain.trust.report
        out.append((fr.t_s, rep.state, rep.reason))
        if fr.t_s > 3.05:
            assert ep._last.true_pose.x_m > 1.8  # lifted over the wall
    return out


def test_put_down_facing_unmapped_space_the_rays_through_the_mapped_wall_raise_doubt(
    tmp_path: Path,
) -> None:
    ticks = _kidnapped_behind_a_wall(tmp_path)
    after = [(t, s, r) for t, s, r in ticks if t >= 3.0]
    assert all(s in ("ok", "doubt") for _, s, _ in after)  # never suspect: nothing on free space
    doubt = [(t, r) for t, s, r in after if s == "doubt"]
    assert doubt and doubt[0][0] <= 3.0 + 2.5  # as soon as it turns its rays across the wall
    assert "0 returns on mapped free space" in doubt[0][1] and "through mapped walls" in doubt[0][1]
    assert all(s == "ok" for t, s, _ in ticks if t < 3.0)  # and not before the kidnap
    # without the see-through signal the same run never doubts its pose
    blind = _kidnapped_behind_a_wall(tmp_path, **{"recovery.trust_through_margin_m": 100.0})
    assert all(s == "ok" for _, s, _ in blind)


def test_a_small_kidnap_the_map_check_misses_is_seen_by_the_next_scan(tmp_path: Path) -> None:
    """Lifted 0.2 m back from the wall it looks at (the soak's random maze 3, seed 23: put down
    0.17 m away, within the map check's tolerance, it drove on at full speed with its pose
    0.16 m off and broke the speed rule): the first scan after the kidnap does not continue the
    one before, so the pose is lost at once and the brain re-localises; before, it is never
    judged moved."""
    f = tmp_path / "kidnap.yaml"
    f.write_text(
        "version: 1\nfaults:\n"
        "  - {kind: kidnap, at_s: 3, distance_m: 0.2, direction_deg: 0, turn_deg: 0}\n"
    )
    world = World(4.5, 3.2, (Box(1.3, 1.6, 0.1, 2.2),), Pose2D(0.5, 1.6, 0.0), "split")

    def run(**overrides: object) -> list[tuple[float, bool]]:
        cfg = with_overrides(MazebotConfig(), {"faults.file": str(f), **overrides})
        ep = Episode(RunSpec(world, cfg, "nbv", "slam", seed=1, time_s=4.0))
        out = []
        while ep.t_s < 4.0 - 1e-9 and not ep.done:
            fr = ep.step()
            out.append((fr.t_s, ep.brain.reloc.active))
            if ep.brain.reloc.active:
                assert "the robot was moved" in ep.brain._lost_reason
        return out

    ticks = run()
    assert not any(active for t, active in ticks if t < 3.0)
    assert all(active for t, active in ticks if t >= 3.05)  # from the first scan after it
    # without the check (a residual no scan reaches) the same kidnap goes unnoticed that long
    assert not any(active for _, active in run(**{"recovery.jump_residual_m": 100.0}))


SECOND_KIDNAP = "  - {kind: kidnap, at_s: 19, distance_m: 0.5, direction_deg: 90, turn_deg: -15}\n"


def _moved_during_the_turn(tmp_path: Path, second: str, **overrides: object) -> Episode:
    """Random maze 2, seed 2: kidnapped at 12 s (0.8 m back), the pose is lost and the robot
    turns to re-localise; 7 s into that turn comes the `second` fault. With a second kidnap
    (0.5 m aside) before the restart (main 9784c17) the turn went on, matched scans of two
    places and was refused as ambiguous (0.42 against 0.44; its best pose 0.47 m off): a new
    map at 22.9 s."""
    f = tmp_path / "kidnap2.yaml"
    f.write_text(
        "version: 1\nfaults:\n"
        "  - {kind: kidnap, at_s: 12, distance_m: 0.8, direction_deg: 180, turn_deg: 25}\n" + second
    )
    cfg = with_overrides(MazebotConfig(), {"faults.file": str(f), **overrides})
    ep = Episode(RunSpec(resolve_world(None, 2), cfg, "nbv", "slam", seed=2, time_s=36.0))
    while ep.t_s < 36.0 - 1e-9 and not ep.done:
        ep.step()
    return ep


def test_a_kidnap_during_the_re_localisation_turn_starts_the_turn_again(tmp_path: Path) -> None:
    ep = _moved_during_the_turn(tmp_path, SECOND_KIDNAP)
    r = ep.brain.relocalisations[0]
    assert 12.0 <= r["started_s"] <= 12.3  # lost at the first kidnap's next scan
    (again,) = r["restarts"]  # the second kidnap's next scan: the turn began again there
    assert 19.0 <= again["t_s"] <= 19.3 and "the scan moved" in again["reason"]
    assert r["accepted"] and r["turned_deg"] >= 355.0 and r["t_s"] > again["t_s"] + 10.0
    assert r["error_m"] < 0.1 and r["error_deg"] < 3.0  # re-localised where it now is
    assert ep.brain.maps_lost == [] and ep.brain.reloc_restarts == 1
    # no restart allowed: the moved turn ends the attempt at once, the map is lost
    old = _moved_during_the_turn(tmp_path, SECOND_KIDNAP, **{"recovery.reloc_max_restarts": 0})
    r = old.brain.relocalisations[0]
    assert not r["accepted"] and "after 0 restart(s)" in r["reason"]
    assert 19.0 <= r["t_s"] <= 19.3 and len(old.brain.maps_lost) == 1


def test_an_odometry_jump_during_the_turn_does_not_restart_it(tmp_path: Path) -> None:
    # the repair re-anchors the odometry: the turn's scans stay connected, the turn goes on
    jump = "  - {kind: odom_jump, at_s: 19, dx_m: 0.6, dy_m: -0.3, dyaw_deg: 40}\n"
    ep = _moved_during_the_turn(tmp_path, jump)
    r = ep.brain.relocalisations[0]
    assert r["restarts"] == [] and r["accepted"] and r["t_s"] < 25.0
    assert r["error_m"] < 0.1 and ep.brain.maps_lost == []


def _lost_after_a_relocalisation(found: Pose2D) -> Brain:
    """A Brain whose map check says "lost" on every tick, re-localised once to `found`."""
    brain = Brain(MazebotConfig(), None, "odom", seed=1)
    scan = scan_from_config(brain.config.laser, 0.0, np.full(brain.config.laser.beams, 3.0))
    brain.sense(Odometry(0.0, Pose2D()), scan)
    lost = TrustReport("lost", 0.45, "45 % of the returns fall on mapped free space for 2.0 s")
    brain.trust.update = lambda *a, **k: lost  # type: ignore[method-assign]
    brain.reloc.start(0.0, Pose2D(), brain.pose, brain.mapper.grid())

    def solve(odom_pose: Pose2D) -> RelocResult:
        brain.reloc.active = False
        return RelocResult(True, found, found, 0.8, 0.5, 0.05, 300, 360.0, "re-localised")

    brain.reloc.solve = solve  # type: ignore[method-assign]
    assert brain._relocalise(1.0, "lost") is None
    return brain


def test_a_relocalisation_that_confirms_the_pose_keeps_the_map_and_redraws_it() -> None:
    """Random 17, seed 2, ghosts (ae35271): the turn found the pose it started from (0.02 m
    off the truth), the face that contradicted the map still did, and the next loss threw the
    complete map away. Confirmed in place, contradictions only raise doubt for map_repair_s
    (the robot creeps on and the mapper redraws), and a later loss re-localises again."""
    brain = _lost_after_a_relocalisation(Pose2D(0.03, -0.02, 0.02))
    stop = (False, False, False)
    d = brain.decide(2.0, Odometry(2.0, Pose2D()), stop, command=Twist(0.2, 0.0))
    assert brain.maps_lost == [] and not brain.reloc.active
    assert d.governor.state != "map_suspect" and d.twist.linear_x > 0
    repair_s = brain.config.recovery.map_repair_s
    brain.decide(1.0 + repair_s + 0.1, Odometry(2.0, Pose2D()), stop, command=Twist(0.2, 0.0))
    assert brain.maps_lost == [] and brain.reloc.active  # lost again later: another search


def test_a_relocalisation_elsewhere_is_still_unconfirmed_and_the_next_loss_a_new_map() -> None:
    brain = _lost_after_a_relocalisation(Pose2D(0.6, 0.0, 0.3))
    brain.decide(2.0, Odometry(2.0, Pose2D()), (False, False, False), command=Twist(0.2, 0.0))
    assert len(brain.maps_lost) == 1
