"""Suite files and options → the validated list of jobs of a sweep.

A suite (YAML) names world sources, strategies, mappers, seeds, the time limit and config
overrides:

    name: strategies
    worlds:                      # generators, files, folders; per-source seeds optional
      - random:1-20              # random maze N, run with seed N (as `mazebot run --seed N`)
      - {source: ../worlds/gazebo, seeds: 1-3}
    strategies: [nbv, grid, wall, wander]   # default: the default strategy (nbv), as `run`
    mappers: [truth, odom]       # default: the default mapper (slam), as `run`
    seeds: 1                     # run seeds of file worlds without their own
    time: 480
    config: {safety: {...}}      # over the defaults (or over --config FILE)

Guarantee: every field is checked before any run starts — an unknown key, world source,
strategy, mapper or config key is one line naming the suite file and the field (exit 2).
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from mazebot.bench.job import Job, config_hash
from mazebot.bench.worlds import WorldRef, expand_source, parse_seeds
from mazebot.config import MazebotConfig, config_from_dict, dump_config, with_overrides
from mazebot.errors import ConfigError, did_you_mean

SUITE_KEYS = ("name", "worlds", "strategies", "mappers", "seeds", "time", "config")


@dataclass(frozen=True, slots=True)
class Suite:
    name: str
    worlds: tuple[tuple[WorldRef, tuple[int, ...]], ...]  # each world with its run seeds
    strategies: tuple[str, ...]
    mappers: tuple[str, ...]
    time_s: float
    config: dict[str, Any] = field(default_factory=dict)  # full validated config dump

    def jobs(self) -> list[Job]:
        h = config_hash(self.config)
        return [
            Job(w, seed, s, m, self.time_s, self.config, h)
            for w, seeds in self.worlds
            for seed in seeds
            for s in self.strategies
            for m in self.mappers
        ]

    def to_yaml(self) -> str:
        """The resolved suite (every world listed), written beside the results for the record."""
        doc = {
            "name": self.name,
            "worlds": [
                {"world": w.ident, "class": w.world_class, "path": w.path, "seeds": list(seeds)}
                for w, seeds in self.worlds
            ],
            "strategies": list(self.strategies),
            "mappers": list(self.mappers),
            "time": self.time_s,
            "config": self.config,
        }
        return yaml.safe_dump(doc, sort_keys=False)


def _names(where: str, value: Any, valid: Sequence[str], what: str) -> tuple[str, ...]:
    items = value.split(",") if isinstance(value, str) else value
    if not isinstance(items, list) or not items or not all(isinstance(v, str) for v in items):
        raise ConfigError(f"{where}: expected a list of {what} names, e.g. [{valid[0]}]")
    for v in items:
        if v not in valid:
            raise ConfigError(
                f"{where}: unknown {what} '{v}'{did_you_mean(v, valid)}; "
                f"choose from {', '.join(valid)}"
            )
    return tuple(dict.fromkeys(items))


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def build_suite(
    data: dict[str, Any],
    source: str,
    base_dir: Path,
    base_config: MazebotConfig,
    labels: dict[str, str] | None = None,
) -> Suite:
    """Validate a suite mapping. Errors name `source: field`, or `labels[field]` (an option)."""
    from mazebot.plugins import DEFAULT_MAPPER, DEFAULT_STRATEGY, mapper_names, strategy_names

    def at(name: str) -> str:
        return (labels or {}).get(name) or f"{source}: {name}"

    for k in data:
        if k not in SUITE_KEYS:
            raise ConfigError(
                f"{source}: unknown key '{k}'{did_you_mean(str(k), SUITE_KEYS)}; "
                f"allowed: {', '.join(SUITE_KEYS)}"
            )
    overrides = data.get("config") or {}
    if not isinstance(overrides, dict):
        raise ConfigError(f"{at('config')}: expected a mapping of sections, e.g. 'safety:'")
    config = config_from_dict(_merge(dump_config(base_config), overrides), at("config"))
    time_s = data.get("time", config.contest.time_limit_s)
    if isinstance(time_s, bool) or not isinstance(time_s, int | float) or time_s <= 0:
        raise ConfigError(f"{at('time')}: expected positive seconds of robot time, got {time_s}")
    config = with_overrides(config, {"contest.time_limit_s": float(time_s)}, at("time"))
    default_seeds = parse_seeds(data.get("seeds", 1), at("seeds"))
    raw_worlds = data.get("worlds", ["random:1-20"])
    if isinstance(raw_worlds, str):
        raw_worlds = [raw_worlds]
    if not isinstance(raw_worlds, list) or not raw_worlds:
        raise ConfigError(f"{at('worlds')}: expected a list of sources, e.g. ['random:1-20']")
    worlds: list[tuple[WorldRef, tuple[int, ...]]] = []
    for i, item in enumerate(raw_worlds):
        where = f"{at('worlds')}[{i}]"
        seeds: list[int] | None = None
        if isinstance(item, dict):
            extra = set(item) - {"source", "seeds"}
            if "source" not in item or extra:
                raise ConfigError(f"{where}: expected {{source: PATH_OR_GENERATOR, seeds: 1-3}}")
            seeds = parse_seeds(item["seeds"], f"{where}.seeds") if "seeds" in item else None
            item = item["source"]
        if not isinstance(item, str):
            raise ConfigError(f"{where}: expected a file, a folder or e.g. 'random:1-20'")
        for ref in expand_source(item, base_dir, where, config.robot.radius_m):
            if ref.generator is not None and seeds is None:
                worlds.append((ref, (int(ref.maze_seed or 0),)))
            else:
                worlds.append((ref, tuple(seeds or default_seeds)))
    strategies = _names(
        at("strategies"), data.get("strategies", [DEFAULT_STRATEGY]), strategy_names(), "strategy"
    )
    mappers = _names(at("mappers"), data.get("mappers", [DEFAULT_MAPPER]), mapper_names(), "mapper")
    suite = Suite("", tuple(worlds), strategies, mappers, float(time_s), dump_config(config))
    name = data.get("name") or f"sweep-{config_hash({'keys': [j.key for j in suite.jobs()]})[:8]}"
    return dataclasses.replace(suite, name=str(name))


def read_suite(path: Path) -> dict[str, Any]:
    """A suite file's raw mapping (its name defaults to the file's stem)."""
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except OSError as err:
        raise ConfigError(f"{path}: cannot read suite file ({err.strerror})") from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark else ""
        raise ConfigError(f"{path}: not valid YAML{where}; fix the syntax") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: the top level must be a mapping with 'worlds:', 'strategies:'")
    data.setdefault("name", path.stem)
    return data
