from __future__ import annotations

from pathlib import Path

import pytest

from mazebot.bench.suite import build_suite, read_suite
from mazebot.config import MazebotConfig
from mazebot.errors import ConfigError
from mazebot.world.io import save_world
from mazebot.world.random_maze import random_world


def _suite(tmp_path: Path, text: str):  # type: ignore[no-untyped-def]
    f = tmp_path / "s.yaml"
    f.write_text(text)
    return build_suite(read_suite(f), str(f), tmp_path, MazebotConfig())


def test_jobs_cover_worlds_seeds_strategies_mappers(tmp_path: Path) -> None:
    (tmp_path / "w").mkdir()
    save_world(random_world(5), tmp_path / "w" / "m.yaml")
    s = _suite(
        tmp_path,
        "worlds: [random:1-2, {source: w, seeds: 1-3}]\nstrategies: [wall, wander]\n"
        "mappers: [truth, odom]\ntime: 30\n",
    )
    jobs = s.jobs()
    assert s.name == "s"
    assert len(jobs) == (2 + 3) * 2 * 2
    assert len({j.key for j in jobs}) == len(jobs)
    # random maze N runs with seed N; file worlds with the listed seeds
    assert sorted({(j.world.name, j.seed) for j in jobs}) == [
        ("m", 1), ("m", 2), ("m", 3), ("random-1", 1), ("random-2", 2),
    ]  # fmt: skip
    assert {j.time_s for j in jobs} == {30.0}


def test_config_overrides_change_the_key_and_reach_the_job(tmp_path: Path) -> None:
    a = _suite(tmp_path, "worlds: random:1\n").jobs()[0]
    b = _suite(tmp_path, "worlds: random:1\nconfig: {contest: {max_speed_mps: 0.2}}\n").jobs()[0]
    assert a.key != b.key and a.config_hash != b.config_hash
    assert b.config["contest"]["max_speed_mps"] == 0.2
    assert b.config["laser"] == a.config["laser"]  # the rest stays at the defaults
    again = _suite(tmp_path, "worlds: random:1\n").jobs()[0]
    assert again.key == a.key


@pytest.mark.parametrize(
    ("text", "match"),
    [
        (
            "worlds: random:1\nstrategy: [wall]\n",
            r"s\.yaml: unknown key 'strategy' \(did you mean 'strategies'\?\)",
        ),
        ("worlds: random:1\nstrategies: [wal]\n", r"s\.yaml: strategies: unknown strategy 'wal'"),
        ("worlds: random:1\nmappers: [slamm]\n", r"s\.yaml: mappers: unknown mapper 'slamm'"),
        ("worlds: [randm:1-2]\n", r"s\.yaml: worlds\[0\]: unknown world generator 'randm'"),
        ("worlds: [nowhere/]\n", r"s\.yaml: worlds\[0\]: unknown world source"),
        (
            "worlds: random:1\nconfig: {safety: {nope: 1}}\n",
            r"s\.yaml: config: unknown key 'safety\.nope'",
        ),
        ("worlds: random:1\ntime: -5\n", r"s\.yaml: time: expected positive"),
        ("worlds: random:1\nseeds: x\n", r"s\.yaml: seeds: expected seeds"),
        ("worlds: [{source: random:1, seed: 2}]\n", r"s\.yaml: worlds\[0\]: expected \{source"),
        ("[1, 2]\n", r"s\.yaml: the top level must be a mapping"),
        ("worlds: [random:1\n", r"s\.yaml: not valid YAML at line"),
    ],
)
def test_bad_suites_are_refused_with_file_and_field(tmp_path: Path, text: str, match: str) -> None:
    with pytest.raises(ConfigError, match=match) as info:
        _suite(tmp_path, text)
    assert "\n" not in str(info.value)


def test_options_name_themselves_in_errors(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"^--strategies: unknown strategy 'x'"):
        build_suite({"strategies": ["x"]}, "mazebot bench", tmp_path, MazebotConfig(),
                    {"strategies": "--strategies"})  # fmt: skip
