"""The robot's brain for one tick: mapper → strategy → safety governor.

Shared by the simulator loop (`mazebot.runner`), the ROS node (`mazebot.ros.explorer_node`)
and the Gymnasium environment (`mazebot.gym`: built without a strategy, the learner's action
is the command), so a robot runs exactly the code that was measured in simulation. Pure: time arrives with the
messages, randomness from the seed. The true pose reaches only a mapper that declares
`needs_truth` (simulation's `truth` mapper), never the strategy.

Seeding: `seed_streams(seed)` is the one split of a run's seed, `SeedSequence(seed).spawn(5)`:
the simulator's generator, the mapper's, the strategy's, and the simulated faults' schedule and
injector. The Brain takes the mapper's and the strategy's, the simulator (the run loop, the ROS
simulator node, the gym) the simulator's, the run loop the faults', so one seed gives the same
streams in simulation and on the robot.

Faults the brain notices on its own (`mazebot.safety_faults` says how the robot reacts):
odometry that jumped or was reset is re-anchored before anything uses it
(`mazebot.odometry_repair`); every scan is checked against the map at the predicted pose
before the mapper folds it in (`mazebot.mapping.trust`), and when the map is lost the brain
first tries to re-localise in it (`mazebot.relocalise`: a turn in place, a global search of
its scans against the frozen map, the turn started again when the scan check says the robot
was moved during it; `relocalisations` records every attempt with its restarts); only when
that fails does it say the map is lost (`maps_lost`), start a new map and restart the strategy.
A re-localisation that finds the pose where it already was says the map is wrong there, not the
pose: the map is kept and redrawn (`recovery.map_repair_s`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from mazebot.config import MazebotConfig
from mazebot.explore.base import StrategyOutput, UsesMemory
from mazebot.mapping.grid import OccupancyGrid
from mazebot.mapping.no_return import believable
from mazebot.mapping.scan_jump import ScanContinuity
from mazebot.mapping.trust import MapTrust, TrustReport
from mazebot.msgs import LaserScan, Observation, Odometry, Pose2D, Twist
from mazebot.nan_bursts import NanBursts
from mazebot.odometry_repair import OdometryRepair
from mazebot.plugins import governor_sections, make_mapper, make_strategy
from mazebot.relocalise import Relocaliser
from mazebot.safety import Governor, GovernorOutput
from mazebot.safety_faults import FaultGuard

MAP_EPOCH = 1_000_000_000  # map_version step when a new map replaces a lost one


@dataclass(frozen=True, slots=True)
class SeedStreams:
    sim: np.random.Generator
    mapper: np.random.Generator
    strategy: np.random.Generator
    fault_schedule: np.random.Generator
    fault_injector: np.random.Generator


def seed_streams(seed: int) -> SeedStreams:
    """The generators of one run: simulator, mapper, strategy, fault schedule, fault injector
    (independent, reproducible; the first three as the children of `SeedSequence(seed).spawn(3)`
    would be, so adding the faults' changed no run)."""
    return SeedStreams(*(np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(5)))


@dataclass(frozen=True, slots=True)
class Decision:
    obs: Observation
    grid: OccupancyGrid
    output: StrategyOutput
    governor: GovernorOutput

    @property
    def twist(self) -> Twist:
        return self.governor.twist


class Brain:
    def __init__(
        self,
        config: MazebotConfig,
        strategy: str | None,
        mapper: str,
        seed: int,
        governed: bool = True,
    ) -> None:
        """`strategy=None`: no strategy; every `decide` is given the command (an outside
        controller, e.g. a learned policy in `mazebot.gym`) in its place. `governed=False`
        (only for such a controller, as the gym's ``governor=False``): neither the governor nor
        the fault guard runs; the command goes out as given, state "off"."""
        if not governed and strategy is not None:
            raise ValueError("a strategy always runs under the governor")
        self.governed = governed
        streams = seed_streams(seed)
        self.config = config
        self.mapper_name = mapper
        self._streams = streams
        self.mapper = make_mapper(mapper, config, streams.mapper)
        self.strategy = (
            make_strategy(strategy, config, streams.strategy) if strategy is not None else None
        )
        self.governor = Governor(
            governor_sections(config),
            blocking=not getattr(self.strategy, "navigates_by_bumpers", False),  # see Strategy
        )
        if isinstance(self.strategy, UsesMemory):  # the run's one obstacle memory
            self.strategy.use_memory(self.governor.memory)
        rc, rob = config.recovery, config.robot
        self.repair = OdometryRepair(
            rob.max_linear_mps, rob.max_angular_radps, rc.odom_slack_m,
            math.radians(rc.odom_slack_deg),
        )  # fmt: skip
        self.trust = MapTrust(rc, config.laser.mount_x_m)
        self._mount_x_m = config.laser.mount_x_m
        self.nan_bursts = NanBursts()
        self.continuity = ScanContinuity(
            rc.trust_beam_stride, config.laser.mount_x_m, rc.jump_min_points
        )
        self.guard = FaultGuard(rc, config.safety, config.contest, config.sim)
        self.pose = Pose2D()
        self.odom: Odometry | None = None
        self.scan: LaserScan | None = None
        self._scan_odom: Pose2D | None = None  # the (repaired) odometry pose it was taken at
        self._scan_is_new = False
        self._odom_fault: str | None = None
        self._lost_reason = ""
        self._repair_until_s = -math.inf  # a re-localisation confirmed the pose: map redrawn
        self._reloc_unconfirmed = False  # accepted, and no scan has agreed with the map since
        self.maps_lost: list[dict[str, Any]] = []  # {"t_s", "reason"} per lost map
        self.reloc = Relocaliser(rc, config.laser.mount_x_m)
        self.relocalisations: list[dict[str, Any]] = []  # every attempt, accepted or not
        self._blocked: int | None = None  # the bumper the governor's last `blocked` named

    @property
    def needs_truth(self) -> bool:
        return bool(self.mapper.needs_truth)

    @property
    def map_version(self) -> int:
        """The mapper's map version, stepped by MAP_EPOCH for each new map after a lost one."""
        return len(self.maps_lost) * MAP_EPOCH + int(self.mapper.map_version)

    @property
    def reloc_restarts(self) -> int:
        """Re-localisation turns started again so far, the turn under way included."""
        done = sum(len(r.get("restarts", ())) for r in self.relocalisations)
        return done + (len(self.reloc.restarts) if self.reloc.active else 0)

    def relocalisation_record(self, t_s: float) -> list[dict[str, Any]]:
        """Every attempt so far, with the one whose turn is still under way at `t_s` (a run
        that ends during the turn) as tried, not accepted."""
        if not self.reloc.active:
            return list(self.relocalisations)
        r = self.reloc
        under_way = {
            "t_s": round(t_s, 3), "started_s": round(r.lost_s, 3), "lost": self._lost_reason,
            "accepted": False, "unfinished": True, "turned_deg": round(math.degrees(r.turned_rad), 1),
            "reason": "the run ended during the re-localisation turn",
            "restarts": list(r.restarts),
        }  # fmt: skip
        return [*self.relocalisations, under_way]

    def sense(self, odom: Odometry, scan: LaserScan | None, truth: Pose2D | None = None) -> Pose2D:
        """Fold in the latest odometry and, if one arrived, a scan; returns the pose estimate."""
        fixed = self.repair.update(odom)
        if fixed.fault is not None and self._odom_fault is None:
            self._odom_fault = fixed.fault
        odom = fixed.odom
        off = scan is None or not self.config.recovery.scan_jump
        jump = None if off else self.continuity.update(scan, odom.pose)
        if self.reloc.active:  # the map is frozen while the turn gathers its scans
            moved = self._moved_during_turn(jump, fixed.fault)
            if moved is not None:  # its scans so far were taken at another place: turn again
                self.reloc.restart(odom.stamp_s, odom.pose, moved)
            if scan is not None:
                self.reloc.add(scan, odom.pose)
                self.scan, self._scan_is_new = self.nan_bursts.filter(scan, odom.pose), True
                self._scan_odom = odom.pose
            self.odom = odom
            self.pose = self.mapper.update(odom, None, None)
            return self.pose
        scan_for_map = scan
        if scan is not None and not self.needs_truth:
            moved = odom.pose if self.odom is None else odom.pose.relative_to(self.odom.pose)
            predicted = moved if self.odom is None else self.pose.compose(moved)
            rep = self.trust.update(odom.stamp_s, scan, predicted, self.mapper.grid())
            frac = rep.contradicting_frac
            if frac is not None and frac < 0.5 * self.config.recovery.trust_suspect_frac:
                self._reloc_unconfirmed = False  # a scan has agreed with the map since
            if jump is not None and jump > self.config.recovery.jump_residual_m:
                self.trust.mark_moved(
                    f"the scan moved {jump:.2f} m from the last one with the odometry still: "
                    "the robot was moved, the map is lost"
                )
            # a no-return through a mapped wall is not believed (`mapping.no_return`)
            scan_for_map = believable(scan, predicted, self._mount_x_m, self.mapper.grid())
        fold = None if self.trust.moved else scan_for_map  # not at a pose known wrong
        self.odom = odom
        self.pose = self.mapper.update(odom, fold, truth if self.needs_truth else None)
        if scan is not None:  # the governor's and the strategy's view (`mazebot.nan_bursts`)
            self.scan, self._scan_is_new = self.nan_bursts.filter(scan, odom.pose), True
            self._scan_odom = odom.pose
        return self.pose

    def _moved_during_turn(self, jump: float | None, odom_fault: str | None) -> str | None:
        """Why the re-localisation turn must start again (None: it need not): the scan did not
        continue the last one. An odometry jump the repair re-anchored leaves the turn's scans
        connected — the scan check judges the repair, as it judges every step — so it restarts
        the turn only with the scan check off (soak settings, random 1–10, seed 23, 60 s:
        restarting on every odometry jump spent the 3 restarts on the jumps at 28.6, 29.9 and
        31.0 s and lost 8 maps of 10)."""
        if jump is not None and jump > self.config.recovery.jump_residual_m:
            return f"the scan moved {jump:.2f} m from the last one with the odometry still"
        if odom_fault is not None and not self.config.recovery.scan_jump:
            return f"odometry: {odom_fault}"
        return None

    def _relocalise(self, t_s: float, reason: str) -> str | None:
        """End the gathering turn: move the mapper to the pose found, or lose the map (its
        reason returned)."""
        assert self.odom is not None
        res = self.reloc.solve(self.odom.pose)
        self.relocalisations.append(
            {"t_s": round(t_s, 3), "started_s": round(self.reloc.lost_s, 3), "lost": reason}
            | res.as_dict()
            | {"restarts": list(self.reloc.restarts)}
        )
        if not res.accepted:
            lost = f"{reason}; re-localisation failed ({res.reason})"
            self._lose_map(t_s, lost)
            return lost
        rc = self.config.recovery
        off = res.pose.relative_to(self.pose)  # the found pose against the dead-reckoned one
        near = math.hypot(off.x_m, off.y_m) <= rc.reloc_in_place_m
        in_place = near and abs(off.yaw_rad) <= math.radians(rc.reloc_in_place_deg)
        self.mapper.relocalise(res.pose, self.odom)
        self.pose = res.pose
        self.trust.reset()
        if in_place:  # the pose was right: what contradicted it is the map's, redrawn on the way
            self._repair_until_s = t_s + rc.map_repair_s
        else:
            self._reloc_unconfirmed = True
        if self.strategy is not None:
            self.strategy.reset(self._streams.strategy)
        return None

    def _can_relocalise(self) -> bool:
        """Enabled, the mapper can move its pose, and the last accepted re-localisation was
        confirmed — a scan agreed with the map after it. Lost again before that, it was wrong
        (or the map is): then a new map."""
        return (
            self.config.recovery.reloc_enabled
            and self.odom is not None
            and hasattr(self.mapper, "relocalise")
            and not self._reloc_unconfirmed
        )

    def _lose_map(self, t_s: float, reason: str) -> None:
        """Say the map is lost, start a new one from here, restart the strategy on it."""
        self.maps_lost.append({"t_s": round(t_s, 3), "reason": reason})
        self._reloc_unconfirmed = False
        self.mapper = make_mapper(self.mapper_name, self.config, self._streams.mapper)
        self.governor.memory.new_map()  # the contacts' map-frame copies belong to the old map
        if self.strategy is not None:
            self.strategy.reset(self._streams.strategy)
        self.trust.reset()
        if self.odom is not None:
            self.pose = self.mapper.update(self.odom, None, None)

    def decide(
        self,
        t_s: float,
        odom: Odometry,
        bumpers: tuple[bool, bool, bool],
        command: Twist | None = None,
    ) -> Decision:
        """Decide on the last sensed messages (`odom` is used only before the first `sense`).
        A `command` stands in for the strategy's twist; the governor filters it all the same."""
        trust: TrustReport = self.trust.update(t_s, None, self.pose, self.mapper.grid())
        if (
            t_s < self._repair_until_s
            and trust.state in ("suspect", "lost")
            and not self.trust.moved
        ):
            self.trust.reset()  # the pose is confirmed; the map is being redrawn
            why = f"{trust.reason} — but the re-localisation confirmed the pose: map redrawn"
            trust = TrustReport("doubt", trust.contradicting_frac, why, trust.doubt_frac)
        lost = None
        if self.reloc.active and self.reloc.gathered(t_s):
            lost = self._relocalise(t_s, self._lost_reason)
            trust = self.trust.report
        elif trust.state == "lost" and not self.reloc.active:
            if self._can_relocalise():
                assert self.odom is not None
                self._lost_reason = trust.reason
                self.reloc.start(t_s, self.odom.pose, self.pose, self.mapper.grid())
                self.trust.reset()
                trust = self.trust.report
            else:
                lost = trust.reason
                self._lose_map(t_s, lost)
        grid = self.mapper.grid()
        seen = self.odom if self.odom is not None else odom
        at = None if self._scan_odom == seen.pose else self._scan_odom  # (a robot's newer tick)
        obs = Observation(t_s, seen, self.scan, self._scan_is_new, bumpers, self.pose, at)
        self._scan_is_new = False
        if self.reloc.active:
            turned = round(math.degrees(self.reloc.turned_rad))
            tel = {"relocalising_deg": turned, "restarts": len(self.reloc.restarts)}
            out = StrategyOutput(self.reloc.command(), "scanning", tel)
        elif command is not None:
            out = StrategyOutput(command, "exploring")
        elif self.strategy is not None:
            seen_bumpers = self.guard.strategy_bumpers(bumpers)
            if self._blocked is not None:  # the governor stopped it short of a contact
                seen_bumpers = tuple(  # type: ignore[assignment]
                    b or k == self._blocked for k, b in enumerate(seen_bumpers)
                )
            strategy_obs = obs if seen_bumpers == bumpers else replace(obs, bumpers=seen_bumpers)
            if self.governed:  # the bump layer first, so the strategy queries this tick's bump
                # no contact points for a bumper judged stuck: nothing is there
                (pl, pc, pr), (sl, sc, sr) = bumpers, self.guard.stuck
                real = (pl and not sl, pc and not sc, pr and not sr)
                self.governor.memory.contacts.observe(
                    obs.odom.pose, obs.pose, real, seen_bumpers, obs.scan, obs.scan_is_new, t_s
                )
            out = self.strategy.step(strategy_obs, grid, t_s)
        else:
            raise ValueError("a Brain without a strategy needs the command to decide on")
        if not self.governed:
            self._odom_fault = None
            return Decision(obs, grid, out, GovernorOutput(out.twist, "off", ""))
        gov = self.governor.step(obs, grid, out.twist, t_s)
        self._blocked = gov.telemetry.get("blocked_bumper") if gov.state == "blocked" else None
        gov = self.guard.step(gov, obs, t_s, self._odom_fault, trust, lost)
        self._odom_fault = None
        return Decision(obs, grid, out, gov)
