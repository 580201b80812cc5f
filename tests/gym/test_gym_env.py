"""The Gymnasium environment: API checks, determinism, the governor, reward, ends, options."""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import mazebot.gym
from mazebot.errors import ConfigError, WorldError
from mazebot.gym.env import ExploreEnv
from mazebot.world.io import save_world
from mazebot.world.random_maze import random_world


# the action box is in physical units (m/s, rad/s) on purpose, not normalised to [-1, 1]
@pytest.mark.filterwarnings("ignore:.*symmetric and normalized space")
@pytest.mark.parametrize("env_id", sorted(mazebot.gym.ENVIRONMENTS))
def test_check_env_passes(env_id: str) -> None:
    env = gym.make(env_id, render_mode="rgb_array")
    check_env(env.unwrapped)  # reset-seed and step determinism, spaces, render, close
    assert env.unwrapped.opts.mapper == mazebot.gym.ENVIRONMENTS[env_id]
    env.close()


def rollout(seed: int, actions: np.ndarray, **kwargs) -> list[tuple]:
    env = gym.make("mazebot/Explore-v0", **kwargs)
    obs, info = env.reset(seed=seed)
    out = [(obs, 0.0, False, False, info)]
    for a in actions:
        out.append(env.step(a))
    env.close()
    return out


def same(a, b) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, tuple):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and np.array_equal(a, b)
    return a == b


def test_same_seed_same_episode_for_a_fixed_action_sequence() -> None:
    rng = np.random.default_rng(3)
    actions = rng.uniform([-0.3, -2.0], [0.3, 2.0], size=(150, 2)).astype(np.float32)
    a, b = rollout(11, actions), rollout(11, actions)
    assert all(same(x, y) for x, y in zip(a, b, strict=True))
    c = rollout(12, actions)
    assert not same(a[0][0], c[0][0])  # another seed: another maze and start


def test_random_policy_with_the_governor_never_breaks_the_speed_rule() -> None:
    """Checked on the true geometry at every physics sub-step (the simulator's measure, as in
    `mazebot run`); without the governor the same policy does break it, so the check bites."""
    totals = {}
    for governor in (True, False):
        env = gym.make("mazebot/Explore-v0", governor=governor, map_crop_cells=0)
        count = 0
        for seed in (1, 2, 3):
            env.reset(seed=seed)
            env.action_space.seed(seed)
            for _ in range(1500):
                _, _, term, trunc, info = env.step(env.action_space.sample())
                if term or trunc:
                    break
            count += info["violations"]
            assert info["max_penetration_m"] == 0.0
        totals[governor] = count
        env.close()
    assert totals[True] == 0
    assert totals[False] > 0


def test_governor_off_really_is_off(monkeypatch: pytest.MonkeyPatch) -> None:
    """`governor=False`: neither the governor nor the fault guard runs; the action is sent."""
    from mazebot.safety import Governor
    from mazebot.safety_faults import FaultGuard

    def refuse(*_: object, **__: object) -> None:
        raise AssertionError("ran with governor=False")

    monkeypatch.setattr(Governor, "step", refuse)
    monkeypatch.setattr(FaultGuard, "step", refuse)
    env = gym.make("mazebot/Explore-v0", governor=False, map_crop_cells=0)
    env.reset(seed=3)
    for _ in range(5):
        _, _, _, _, info = env.step(np.array([0.5, 0.3], dtype=np.float32))
        assert info["governor_state"] == "off" and not info["overridden"]
        assert info["cmd"] == pytest.approx([0.5, 0.3])
    env.close()


def test_info_says_when_and_why_the_governor_overrode() -> None:
    env = gym.make("mazebot/Explore-v0")
    env.reset(seed=5)
    _, _, _, _, info = env.step(np.array([0.7, 0.0], dtype=np.float32))
    assert info["overridden"] is True
    assert info["governor_state"] == "limited" and info["governor_reason"]
    assert 0 < info["cmd"][0] < 0.25  # the contest's limit, with the governor's margin
    _, _, _, _, info = env.step(np.array([0.0, 0.5], dtype=np.float32))
    assert info["overridden"] is False and info["governor_state"] == "ok"
    off = gym.make("mazebot/Explore-v0", governor=False)
    off.reset(seed=5)
    _, _, _, _, info = off.step(np.array([0.7, 0.0], dtype=np.float32))
    assert info["governor_state"] == "off" and info["overridden"] is False
    assert info["cmd"][0] == pytest.approx(0.7)


def test_reward_is_new_explorable_area_minus_bumps_and_time() -> None:
    env = gym.make("mazebot/Explore-v0", governor=False, time_penalty_per_s=0.5,
                   bump_penalty=2.0)  # fmt: skip
    _, info = env.reset(seed=4)
    u = env.unwrapped
    c0, total, presses = info["coverage"], 0.0, 0
    for _ in range(600):  # full speed ahead with a slow turn: bumps into something
        _, r, term, trunc, info = env.step(np.array([0.7, 0.3], dtype=np.float32))
        total += r
        if term or trunc:
            break
    presses = info["collisions"]
    assert presses >= 1
    expected = (info["coverage"] - c0) * u.explorable_m2 - 2.0 * presses - 0.5 * info["t_s"]
    assert total == pytest.approx(expected, abs=1e-6)
    assert u.explorable_m2 == pytest.approx(u.truth.n_explorable * 0.05**2)


def test_terminated_when_explored_and_truncated_at_the_time_limit() -> None:
    env = gym.make("mazebot/Explore-v0", done_coverage=0.01)
    env.reset(seed=2)
    _, _, term, trunc, info = env.step(np.zeros(2, dtype=np.float32))
    assert term and not trunc
    assert {"wall_recall", "wall_precision", "false_free"} <= info.keys()
    env = gym.make("mazebot/Explore-v0", config={"contest": {"time_limit_s": 1.0}})
    env.reset(seed=2)
    ends = [env.step(np.zeros(2, dtype=np.float32))[3] for _ in range(10)]
    assert ends == [False] * 9 + [True]


def test_world_option_and_seeded_start(tmp_path: Path) -> None:
    world = random_world(8)
    path = tmp_path / "w.yaml"
    save_world(world, path)
    env = gym.make("mazebot/Explore-v0")
    env.reset(seed=1, options={"world": str(path)})
    assert env.unwrapped.world == world
    no_start = world.with_start(None)
    env.reset(seed=1, options={"world": no_start})
    s1 = env.unwrapped.start
    env.reset(seed=1, options={"world": no_start})
    assert env.unwrapped.start == s1 and s1 != world.start
    fixed = gym.make("mazebot/Explore-v0", world=str(path))
    fixed.reset(seed=3)
    assert fixed.unwrapped.world == world


def test_bad_options_are_one_line_errors(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"unknown option 'mapp'.*did you mean 'mapper'"):
        ExploreEnv(mapp="odom")
    with pytest.raises(ConfigError, match="unknown mapper 'odmo'"):
        ExploreEnv(mapper="odmo")
    with pytest.raises(ConfigError, match="option 'done_coverage'"):
        ExploreEnv(done_coverage=2.0)
    with pytest.raises(ConfigError, match=r"contest\.time_limit_s"):
        ExploreEnv(config={"contest": {"time_limit_s": -1}})
    env = ExploreEnv()
    with pytest.raises(ConfigError, match="unknown key 'wrld'"):
        env.reset(seed=0, options={"wrld": "x.yaml"})
    bad = tmp_path / "bad.yaml"
    bad.write_text("version: 1\narena: {width: 4}\n")
    with pytest.raises(WorldError) as err:
        env.reset(seed=0, options={"world": str(bad)})
    assert "\n" not in str(err.value) and "bad.yaml" in str(err.value)


def test_render_is_the_dashboards_map_view() -> None:
    env = gym.make("mazebot/Explore-v0", render_mode="rgb_array", render_size_px=300)
    env.reset(seed=6)
    for _ in range(20):
        env.step(np.array([0.2, 0.4], dtype=np.float32))
    img = env.render()
    assert img.shape == (300, 300, 3) and img.dtype == np.uint8
    assert tuple(img[0, 0]) == (0x20, 0x24, 0x2A)  # the dashboard's background
    greys = img[(img[..., 0] == img[..., 1]) & (img[..., 1] == img[..., 2])][:, 0]
    assert {242, 107, 17} <= set(greys.tolist())  # free, unknown and occupied map cells
    # the robot's disc at the estimated pose, filled as the dashboard fills it
    u = env.unwrapped
    v = u._view.view
    span = max(v[2] - v[0], v[3] - v[1])
    p = u.pose  # a point inside the disc, behind the centre (off the white heading line)
    bx, by = p.x_m - 0.1 * math.cos(p.yaw_rad), p.y_m - 0.1 * math.sin(p.yaw_rad)
    x = 150 + (bx - (v[0] + v[2]) / 2) * 300 / span
    y = 150 - (by - (v[1] + v[3]) / 2) * 300 / span
    r, g, b = (int(c) for c in img[round(y), round(x)])
    assert b > r and g > r  # rgba(40, 199, 250, 0.55) over the map
    plain = gym.make("mazebot/Explore-v0")
    plain.reset(seed=6)
    assert plain.render() is None  # no render_mode, no picture


def test_an_episode_is_the_run_of_its_episode_seed() -> None:
    """reset names the episode seed N; maze, start, first scan: `mazebot run --seed N`'s."""
    from mazebot.runner import Episode, RunSpec
    from mazebot.world.resolve import resolve_world

    env = gym.make("mazebot/Explore-v0", nan_range_m=0.0)
    obs, info = env.reset(seed=21)
    n = info["episode_seed"]
    world = resolve_world(None, n)
    assert env.unwrapped.world == world and info["world"] == world.name
    first = Episode(RunSpec(world, strategy="wander", mapper="odom", seed=n)).step()
    assert first.t_s == 0.0
    ranges = np.nan_to_num(np.asarray(first.scan.ranges, dtype=np.float32), nan=0.0)
    np.testing.assert_array_equal(obs["scan"], ranges)
