"""`mazebot/Explore-v0` in real worker processes: gymnasium.vector.AsyncVectorEnv."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import mazebot.gym  # noqa: F401


def make() -> gym.Env:
    return gym.make("mazebot/Explore-v0", config={"contest": {"time_limit_s": 1.0}})


def test_async_vector_env_steps_and_autoresets() -> None:
    envs = gym.vector.AsyncVectorEnv([make, make])
    try:
        obs, info = envs.reset(seed=[3, 4])
        assert obs["scan"].shape == (2, 640) and obs["map"].shape == (2, 64, 64)
        assert not np.array_equal(obs["scan"][0], obs["scan"][1])  # two mazes
        truncs, times = [], []
        for _ in range(12):
            obs, reward, _, trunc, info = envs.step(np.zeros((2, 2), dtype=np.float32))
            truncs.append(trunc.tolist())
            times.append(info["t_s"].tolist())
        assert reward.shape == (2,) and info["coverage"].shape == (2,)
        assert truncs[9] == [True, True]  # 1 s = 10 ticks
        assert times[9] == [1.0, 1.0] and times[10] == [0.0, 0.0]  # autoreset
        assert truncs[11] == [False, False]
    finally:
        envs.close()
