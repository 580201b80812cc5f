"""One run of a sweep (`Job`) and its key.

A job is plain picklable data — the world reference, the seed, the names, the time limit and
the validated config as a dict — so the local pool and Ray ship the same object. The key
(world, strategy, mapper, seed, time, config hash) identifies a run across interruptions:
the results file is resumed by it.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from typing import Any

from mazebot.bench.worlds import WorldRef


def config_hash(config: dict[str, Any]) -> str:
    """A short stable digest of a config dump (key order does not matter)."""
    text = json.dumps(config, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:12]


@dataclass(frozen=True, slots=True)
class Job:
    world: WorldRef
    seed: int
    strategy: str
    mapper: str
    time_s: float
    config: dict[str, Any]
    config_hash: str

    @property
    def key(self) -> str:
        return "|".join(
            (self.world.ident, self.strategy, self.mapper, str(self.seed),
             f"{self.time_s:g}", self.config_hash)
        )  # fmt: skip

    @property
    def slug(self) -> str:
        """A file-name-safe label (for kept run directories)."""
        return (
            f"{self.world.name}_s{self.seed}_{self.strategy}_{self.mapper}_{self.config_hash[:6]}"
        )
