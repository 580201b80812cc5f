"""Fault schedules: seeded presets within their documented severities, and fault files."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from mazebot.cli.run import apply_faults as with_faults
from mazebot.config import MazebotConfig
from mazebot.errors import ConfigError
from mazebot.faults_config import PRESETS, FaultsConfig
from mazebot.sim.faults import load_fault_file, preset_schedule, schedule_for

C = FaultsConfig()


def sched(name: str, seed: int = 1, duration_s: float = 480.0):
    return preset_schedule(name, C, duration_s, np.random.default_rng(seed))


def test_presets_are_seeded_and_differ_by_seed() -> None:
    for name in PRESETS:
        assert sched(name, 3) == sched(name, 3)
    assert sched("all", 1) != sched("all", 2)
    assert sched("none").events == ()


@pytest.mark.parametrize(
    ("name", "kinds"),
    [
        ("veer", {"veer"}),
        ("dropout", {"dropout", "nan_burst"}),
        ("ghosts", {"ghost"}),
        ("odom-jump", {"odom_jump", "odom_reset"}),
        ("stuck-bumper", {"stuck_bumper"}),
        ("kidnap", {"kidnap"}),
        ("lag", {"lag"}),
    ],
)
def test_each_preset_draws_only_its_faults(name: str, kinds: set[str]) -> None:
    events = [e for seed in range(1, 6) for e in sched(name, seed).events]
    assert events and {e.kind for e in events} == kinds
    assert all(C.first_s <= e.start_s < 480.0 for e in events if e.kind != "veer")
    starts = [e.start_s for e in sched(name, 1).events]
    assert starts == sorted(starts)


def test_severities_stay_in_their_documented_ranges() -> None:
    events = [e for seed in range(1, 30) for e in sched("all", seed).events]
    by = {k: [e for e in events if e.kind == k] for k in {e.kind for e in events}}
    assert set(by) == {
        "veer", "dropout", "nan_burst", "ghost", "odom_jump", "odom_reset", "stuck_bumper",
        "kidnap", "lag",
    }  # fmt: skip
    assert all(e.right_wheel_scale == 0.95 for e in by["veer"])
    assert all(0.5 <= e.duration_s <= 3.0 for e in by["dropout"])
    assert all(0.1 - 1e-9 <= e.to_frac - e.from_frac <= 0.5 + 1e-9 for e in by["nan_burst"])
    assert any(math.isinf(e.value) for e in by["nan_burst"])
    assert any(math.isnan(e.value) for e in by["nan_burst"])
    assert all(0.5 <= e.range_m <= 2.0 and 0.3 <= e.duration_s <= 2.0 for e in by["ghost"])
    assert all(0.3 <= math.hypot(e.dx_m, e.dy_m) <= 1.0 for e in by["odom_jump"])
    assert all(2.0 <= e.duration_s <= 8.0 and e.bumper in (0, 1, 2) for e in by["stuck_bumper"])
    assert all(0.3 <= e.distance_m <= 1.0 for e in by["kidnap"])
    assert all(abs(e.turn_rad) <= math.radians(30) + 1e-9 for e in by["kidnap"])
    assert all(2 <= e.bunch_ticks <= 5 for e in by["lag"])


def test_unknown_preset_is_one_line_naming_the_choices() -> None:
    with pytest.raises(ConfigError, match=r"unknown preset 'kidnapp' \(did you mean 'kidnap'"):
        with_faults(MazebotConfig(), "kidnapp")


def test_the_config_section_picks_a_preset_or_a_file(tmp_path: Path) -> None:
    cfg = with_faults(MazebotConfig(), "lag")
    assert cfg.faults.preset == "lag" and cfg.faults.file is None
    f = tmp_path / "f.yaml"
    f.write_text("version: 1\nfaults:\n  - {kind: kidnap, at_s: 5, distance_m: 0.4}\n")
    cfg = with_faults(cfg, str(f))
    assert cfg.faults.file == str(f) and cfg.faults.preset == "none"
    s = schedule_for(cfg.faults, 60.0, np.random.default_rng(0))
    assert [(e.kind, e.start_s, e.distance_m) for e in s.events] == [("kidnap", 5.0, 0.4)]


def test_a_fault_file_with_every_kind_loads(tmp_path: Path) -> None:
    f = tmp_path / "all.yaml"
    f.write_text(
        """version: 1
faults:
  - {kind: lag, at_s: 9, duration_s: 2, bunch_ticks: 4}
  - {kind: veer, at_s: 0, duration_s: 60, right_wheel_scale: 0.9, slip_yaw_deg: 2}
  - {kind: dropout, at_s: 1, duration_s: 1}
  - {kind: nan_burst, at_s: 2, duration_s: 1, from_frac: 0.2, to_frac: 0.4, value: inf}
  - {kind: ghost, at_s: 3, duration_s: 1, range_m: 0.8, bearing_deg: 10, radius_m: 0.05}
  - {kind: odom_jump, at_s: 4, dx_m: 0.5, dyaw_deg: 10}
  - {kind: odom_reset, at_s: 5}
  - {kind: stuck_bumper, at_s: 6, duration_s: 3, bumper: left}
  - {kind: kidnap, at_s: 7, distance_m: 0.6, direction_deg: 90, turn_deg: 20}
"""
    )
    s = load_fault_file(f)
    assert [e.kind for e in s.events][:3] == ["veer", "dropout", "nan_burst"]
    bumper = next(e for e in s.events if e.kind == "stuck_bumper")
    assert bumper.bumper == 0 and bumper.end_s == 9.0
    assert s.veer is not None and s.veer.right_wheel_scale == 0.9
    assert all(isinstance(d["what"], str) and d["what"] for d in s.as_list())


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("version: 1\nfaults:\n  - {kind: kidnap, at_s: 5, distnce_m: 1}\n",
         r"f.yaml: faults\[0\].distnce_m: Extra inputs are not permitted \(did you mean 'distance_m'"),
        ("version: 1\nfaults:\n  - {kind: stuck_bumper, at_s: 5, bumper: back}\n",
         r"f.yaml: faults\[0\].bumper: Input should be 'left', 'center' or 'right'"),
        ("version: 2\nfaults: []\n", r"f.yaml: version: Input should be 1"),
        ("version: 1\nfaults:\n  - {kind: teleport, at_s: 5}\n", r"f.yaml: faults\[0\].kind"),
        ("version: 1\nfaults:\n  - {kind: nan_burst, at_s: 1, from_frac: 0.5, to_frac: 0.2}\n",
         r"faults\[0\]: to_frac must be above from_frac"),
        ("[1, 2", r"f.yaml: not valid YAML"),
        ("- 1\n", r"f.yaml: a fault file is a mapping"),
    ],
)  # fmt: skip
def test_bad_fault_files_are_one_line_errors(tmp_path: Path, text: str, message: str) -> None:
    f = tmp_path / "f.yaml"
    f.write_text(text)
    with pytest.raises(ConfigError, match=message) as err:
        with_faults(MazebotConfig(), str(f))
    assert "\n" not in str(err.value)


def test_a_missing_fault_file_names_it(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"nope.yaml: cannot read fault file"):
        with_faults(MazebotConfig(), str(tmp_path / "nope.yaml"))
