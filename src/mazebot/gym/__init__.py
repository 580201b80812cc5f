"""Gymnasium environments of the MIE443 contest; `import mazebot.gym` registers them.

- ``mazebot/Explore-v0``: the contest with the ``odom`` mapper (dead reckoning; pass
  ``mapper="slam"`` for mazebot's own SLAM).
- ``mazebot/ExploreTruth-v0``: the same with the true pose as the mapper (``truth``), for
  ablations that measure exploration apart from mapping error.

Both take the options of `mazebot.gym.config.GymConfig` and ``config=`` (the run
configuration) as keyword arguments to `gymnasium.make`. Only importing this package needs
gymnasium; the rest of mazebot never imports it.
"""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

from mazebot.gym.config import GymConfig
from mazebot.gym.env import ExploreEnv

ENVIRONMENTS = {"mazebot/Explore-v0": "odom", "mazebot/ExploreTruth-v0": "truth"}

for _env_id, _mapper in ENVIRONMENTS.items():
    if _env_id not in registry:
        register(id=_env_id, entry_point="mazebot.gym.env:ExploreEnv", kwargs={"mapper": _mapper})

__all__ = ["ENVIRONMENTS", "ExploreEnv", "GymConfig"]
