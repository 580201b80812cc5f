"""The typed configuration: defaults, YAML loading, one-line errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from mazebot.config import MazebotConfig, dump_config, load_config
from mazebot.errors import ConfigError


def test_defaults_carry_the_robot_numbers() -> None:
    c = MazebotConfig()
    assert c.robot.radius_m == 0.178
    assert c.laser.beams == 640 and c.laser.range_min_m == 0.45
    assert c.contest.time_limit_s == 480 and c.contest.max_speed_mps == 0.25


def test_yaml_overrides_and_round_trip(tmp_path: Path) -> None:
    p = tmp_path / "c.yaml"
    p.write_text("laser:\n  noise_sigma_m: 0.02\ncontest:\n  time_limit_s: 120\n")
    c = load_config(p)
    assert c.laser.noise_sigma_m == 0.02 and c.contest.time_limit_s == 120
    assert MazebotConfig.model_validate(dump_config(c)) == c


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("laser:\n  noise_sigma: 0.02\n", "did you mean 'noise_sigma_m'"),
        ("lazer: {}\n", "did you mean 'laser'"),
        ("laser:\n  beams: many\n", "laser.beams"),
        ("robot:\n  radius_m: -1\n", "robot.radius_m"),
        ("laser: [1, 2\n", "not valid YAML"),
        ("- 1\n- 2\n", "mapping of sections"),
    ],
)
def test_bad_config_gives_one_line(tmp_path: Path, text: str, needle: str) -> None:
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    with pytest.raises(ConfigError) as err:
        load_config(p)
    msg = str(err.value)
    assert needle in msg and str(p) in msg and "\n" not in msg


def test_missing_config_file(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read config"):
        load_config(tmp_path / "nope.yaml")
