from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from mazebot.bench.worlds import expand_source, parse_seeds
from mazebot.cli.run import resolve_world
from mazebot.errors import ConfigError, WorldError
from mazebot.world.io import save_world, world_to_text
from mazebot.world.model import ROBOT_RADIUS_M
from mazebot.world.random_maze import random_world


def test_parse_seeds_forms() -> None:
    assert parse_seeds("1-3,9") == [1, 2, 3, 9]
    assert parse_seeds(5) == [5]
    assert parse_seeds([4, 2]) == [4, 2]
    for bad in ("a-b", "3-1", "", [1, "x"], True):
        with pytest.raises(ConfigError, match="seeds"):
            parse_seeds(bad)  # type: ignore[arg-type]


def test_generator_source_gives_the_worlds_mazebot_run_gives(tmp_path: Path) -> None:
    refs = expand_source("random:3-4", tmp_path, "s.yaml: worlds[0]")
    assert [r.name for r in refs] == ["random-3", "random-4"]
    assert {r.world_class for r in refs} == {"random"}
    for r in refs:
        assert world_to_text(r.resolve(r.maze_seed or 0, ROBOT_RADIUS_M)) == world_to_text(
            resolve_world(None, r.maze_seed or 0)
        )


def test_folder_and_file_sources(tmp_path: Path) -> None:
    d = tmp_path / "mazes"
    d.mkdir()
    save_world(random_world(1), d / "a.yaml")
    save_world(dataclasses.replace(random_world(2), start=None), d / "b.yaml")
    (d / "notes.txt").write_text("not a world")
    refs = expand_source("mazes", tmp_path, "w")
    assert [r.name for r in refs] == ["a", "b"] and {r.world_class for r in refs} == {"mazes"}
    # a world without a start gets the seeded start `mazebot run --world F --seed N` gives
    b = refs[1]
    assert world_to_text(b.resolve(7, ROBOT_RADIUS_M)) == world_to_text(
        resolve_world(d / "b.yaml", 7)
    )
    one = expand_source(str(d / "a.yaml"), Path("/"), "w")
    assert one[0].digest == refs[0].digest
    # editing a file changes its identity (the run key), so its runs are redone
    save_world(random_world(3), d / "a.yaml")
    assert expand_source("mazes/a.yaml", tmp_path, "w")[0].ident != refs[0].ident


def test_bad_sources_are_one_line_errors(tmp_path: Path) -> None:
    with pytest.raises(
        ConfigError, match=r"^s: worlds\[1\]: unknown world generator 'randm'.*'random'"
    ):
        expand_source("randm:1-3", tmp_path, "s: worlds[1]")
    with pytest.raises(ConfigError, match="unknown world source 'nowhere'"):
        expand_source("nowhere", tmp_path, "w")
    (tmp_path / "empty").mkdir()
    with pytest.raises(ConfigError, match="holds no world files"):
        expand_source("empty", tmp_path, "w")
    (tmp_path / "bad.yaml").write_text("version: 1\narena: {width: -1, height: 2}\n")
    with pytest.raises(WorldError, match=r"bad\.yaml"):
        expand_source("bad.yaml", tmp_path, "w")


def test_maze_kinds_are_generators(tmp_path: Path) -> None:
    from mazebot.world.random_kinds import kind_world

    refs = expand_source("random-spiral:2,5", tmp_path, "w")
    assert [(r.name, r.world_class) for r in refs] == [
        ("random-spiral-2", "random-spiral"), ("random-spiral-5", "random-spiral"),
    ]  # fmt: skip
    w = refs[0].resolve(2, ROBOT_RADIUS_M)
    assert world_to_text(w) == world_to_text(kind_world("spiral", 2))
