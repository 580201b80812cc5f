"""`ExploreEnv`: the MIE443 contest as a Gymnasium environment.

One `step` is one tick (``sim.dt_s``, 0.1 s of robot time): the action (a desired twist) goes
through the safety governor (unless ``governor=False``) to the simulated TurtleBot 2; the mapper
folds in the new odometry and scan. The robot's side is `mazebot.brain.Brain` without a
strategy — the action is its command — so mapper, odometry repair, map trust, governor and
fault guard are exactly those of `mazebot run` and the ROS node; simulator, ground truth and
coverage are the run loop's. With ``governor=False`` neither the governor nor the fault guard
runs (the Brain is built ungoverned): the action goes to the robot as given.

- ``reset(seed=…, options={"world": …})`` draws an episode seed N from the environment's
  generator (seeded by ``seed``) and makes the episode `mazebot run --seed N` would run: the
  random contest maze N (or the given world: a `World` or a world file path; one without a
  start gets the seeded start `mazebot run` gives it), and the simulator's and mapper's streams
  of `brain.seed_streams(N)`. The same seed and actions give the same episode; ``info`` of the
  reset names ``episode_seed`` and ``world``.
- Reward per step: ``reward_per_m2`` × the explorable free area newly marked free in the map
  (coverage gained × explorable area: the same truth-checked set as the coverage measure, so
  free cells seen through drift or beyond the walls earn nothing, and cells lost to drift cost)
  − ``bump_penalty`` × bumper presses − ``time_penalty_per_s`` × ``dt_s``.
- ``terminated``: coverage ≥ ``done_coverage`` (the maze is fully explored). ``truncated``: the
  contest's time limit (``contest.time_limit_s``) is reached.
- ``info`` every step: ``t_s``, ``coverage``, ``collisions`` (bumper presses so far),
  ``violations`` (ticks breaking the speed rule on the true geometry, as the runner counts them),
  ``violation`` (this tick), ``max_penetration_m``, ``governor_state`` / ``governor_reason``
  (the governor's verdict; "off" without it), ``overridden`` (the governor changed the action),
  ``cmd`` (the twist sent to the robot). On the last step of an episode also the map measures
  ``wall_recall``, ``wall_precision``, ``false_free``.
- ``render_mode="rgb_array"``: the dashboard's map view (`mazebot.gym.render`).

Pure: no clock, no I/O except reading a world file named in the options or config.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from mazebot.brain import Brain, seed_streams
from mazebot.config import MazebotConfig
from mazebot.errors import ConfigError, WorldError
from mazebot.eval.measures import coverage, map_measures
from mazebot.eval.truth import GroundTruth
from mazebot.gym.config import GymConfig, gym_config, run_config
from mazebot.gym.observe import Observer, action_space, action_twist
from mazebot.mapping.base import Mapper
from mazebot.msgs import BumperEvent, Pose2D, Twist
from mazebot.plugins import check_mapper, simulator_sections
from mazebot.sim.simulator import SimStep, Simulator
from mazebot.world.model import World
from mazebot.world.resolve import resolve_world, with_seeded_start

RESET_OPTIONS = ("world",)


class ExploreEnv(gym.Env[dict[str, np.ndarray], np.ndarray]):
    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        render_mode: str | None = None,
        config: MazebotConfig | dict[str, Any] | str | Path | None = None,
        **options: Any,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError(
                f"render_mode: unknown mode '{render_mode}'; choose one of "
                f"{', '.join(self.metadata['render_modes'])} or None"
            )
        self.render_mode = render_mode
        self.config = run_config(config)
        self.opts: GymConfig = gym_config(options, "mazebot.gym")
        check_mapper(self.opts.mapper, "mapper")
        self._world = self._load(self.opts.world, "world") if self.opts.world else None
        self.action_space = action_space(self.config)
        self._observe = Observer(self.config, self.opts)
        self.observation_space = self._observe.space
        self.dt_s = self.config.sim.dt_s
        self.time_limit_s = self.config.contest.time_limit_s
        self._view: Any = None
        self.sim: Simulator | None = None

    # -- episode set-up ----------------------------------------------------------------------
    def _load(self, world: Any, key: str) -> World:
        if isinstance(world, World):
            return world
        if isinstance(world, str | Path):
            from mazebot.world.io import load_world

            return load_world(world, self.config.robot.radius_m)
        raise WorldError(f"{key}: expected a World or a world file path, got {type(world)}")

    def _episode_world(self, options: dict[str, Any] | None, seed: int) -> World:
        """The episode's world for the episode seed, as `mazebot run --seed` resolves it."""
        opts = dict(options or {})
        unknown = sorted(set(opts) - set(RESET_OPTIONS))
        if unknown:
            raise ConfigError(
                f"reset options: unknown key '{unknown[0]}'; allowed: {', '.join(RESET_OPTIONS)}"
            )
        radius = self.config.robot.radius_m
        world = opts.get("world")
        if world is None and self._world is None:
            return resolve_world(None, seed, radius_m=radius)  # a random contest maze
        world = self._load(world, "options.world") if world is not None else self._world
        return with_seeded_start(world, seed, radius)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        super().reset(seed=seed)
        # one episode seed from the environment's generator; the episode is then the run
        # `mazebot run --seed <episode_seed>` would make: maze, start, sensor and mapper noise
        self.episode_seed = int(self.np_random.integers(2**31))
        world = self._episode_world(options, self.episode_seed)
        self.world = world
        assert world.start is not None
        self.start = world.start
        sim_rng = seed_streams(self.episode_seed).sim
        self.sim = Simulator(world, simulator_sections(self.config), sim_rng)
        # the robot's side as `mazebot run` and the ROS node run it, the action in place of a
        # strategy: mapper (with odometry repair and map trust) → governor → fault guard
        self.brain = Brain(
            self.config, None, self.opts.mapper, self.episode_seed, governed=self.opts.governor
        )
        self.truth = GroundTruth(world, self.start)
        self.explorable_m2 = self.truth.n_explorable * self.truth.res**2
        self.collisions = 0
        self.violations = 0
        self.max_penetration_m = 0.0
        self.path: list[tuple[float, float]] = []
        self._last = self.sim.reset()
        self._sense(self._last)
        self._map_version = -1
        self.coverage = self._coverage()
        self._cmd = Twist()
        self._view = None
        info = self._info("reset", "", False)
        info.update(episode_seed=self.episode_seed, world=world.name)
        return self._obs(), info

    # -- one tick ----------------------------------------------------------------------------
    @property
    def mapper(self) -> Mapper:
        return self.brain.mapper

    def _sense(self, st: SimStep) -> None:
        truth = st.true_pose.relative_to(self.start) if self.brain.needs_truth else None
        self.pose: Pose2D = self.brain.sense(st.odom, st.scan, truth)
        p = self.pose
        if not self.path or (p.x_m - self.path[-1][0]) ** 2 + (p.y_m - self.path[-1][1]) ** 2 >= (
            0.02**2  # a path point every 2 cm, as the dashboard's (monitor.live.PATH_STEP_M)
        ):
            self.path.append((p.x_m, p.y_m))

    def _coverage(self) -> float:
        version = self.brain.map_version
        if version != self._map_version:
            self._map_version = version
            self.coverage = coverage(self.truth, self.mapper.grid())
        return self.coverage

    def step(
        self, action: np.ndarray
    ) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        if self.sim is None:
            raise gym.error.ResetNeeded("call reset() before step()")
        desired = action_twist(action, self.action_space)
        st = self._last
        gov = self.brain.decide(st.t_s, st.odom, st.bumpers, command=desired).governor
        cmd, state, reason = gov.twist, gov.state, gov.reason
        nxt = self.sim.step(cmd)
        presses = sum(1 for e in nxt.bumper_events if e.state == BumperEvent.PRESSED)
        self.collisions += presses
        self.violations += int(nxt.violation)
        self.max_penetration_m = max(self.max_penetration_m, nxt.penetration_m)
        self._sense(nxt)
        self._last, self._cmd = nxt, cmd
        before = self.coverage
        gained_m2 = (self._coverage() - before) * self.explorable_m2
        o = self.opts
        reward = o.reward_per_m2 * gained_m2 - o.bump_penalty * presses
        reward -= o.time_penalty_per_s * self.dt_s
        terminated = self.coverage >= o.done_coverage
        truncated = not terminated and nxt.t_s >= self.time_limit_s - 1e-9
        overridden = cmd.linear_x != desired.linear_x or cmd.angular_z != desired.angular_z
        info = self._info(state, reason, overridden)
        info["violation"] = bool(nxt.violation)
        if terminated or truncated:
            m = map_measures(self.truth, self.mapper.grid())
            info.update(
                wall_recall=m.wall_recall, wall_precision=m.wall_precision, false_free=m.false_free
            )
        return self._obs(), float(reward), bool(terminated), bool(truncated), info

    def _obs(self) -> dict[str, np.ndarray]:
        st = self._last
        return self._observe(self.brain.scan, st.odom, st.bumpers, self.mapper.grid(), self.pose)

    def _info(self, state: str, reason: str, overridden: bool) -> dict[str, Any]:
        return {
            "t_s": self._last.t_s,
            "coverage": self.coverage,
            "collisions": self.collisions,
            "violations": self.violations,
            "violation": False,
            "max_penetration_m": self.max_penetration_m,
            "governor_state": state,
            "governor_reason": reason,
            "overridden": bool(overridden),
            "cmd": np.array([self._cmd.linear_x, self._cmd.angular_z], dtype=np.float64),
        }

    # -- rendering ---------------------------------------------------------------------------
    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        from mazebot.gym.render import MapView

        if self.sim is None:
            raise gym.error.ResetNeeded("call reset() before render()")
        if self._view is None:
            self._view = MapView(self.config, self.opts.render_size_px)
        st = self._last
        return self._view.draw(
            self.mapper.grid(),
            self.brain.map_version,
            self.pose,
            st.true_pose.relative_to(self.start),
            self.path,
            self.brain.scan,
            st.bumpers,
        )
