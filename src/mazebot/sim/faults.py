"""Faults a real TurtleBot 2 meets, as seeded schedules: presets and fault files.

A `FaultSchedule` is a tuple of `FaultEvent`s (what, when, how long, how severe) plus the veer
that lasts the whole run. `schedule_for(config, duration_s, rng)` draws the schedule of the
configured preset (or loads the configured file); the same generator seed gives the same
schedule. `mazebot.sim.fault_injector` applies a schedule to the simulator's output. Pure: no
I/O apart from `load_fault_file`, no clock.

Event kinds (fault files use them; presets draw them with the severities of `FaultsConfig`):

| kind | what | fields |
|---|---|---|
| `veer` | a wheel imbalance and heading slip on contact | right_wheel_scale, slip_yaw_deg |
| `dropout` | no scan arrives | duration_s |
| `nan_burst` | a block of beams reads NaN (or inf) | duration_s, from_frac, to_frac, value |
| `ghost` | a small phantom disc in front of the robot | duration_s, range_m, bearing_deg, radius_m |
| `odom_jump` | odometry jumps (rotates about its origin, then shifts) | dx_m, dy_m, dyaw_deg |
| `odom_reset` | odometry restarts at zero (a base reboot) | |
| `stuck_bumper` | a bumper reads pressed with nothing there | duration_s, bumper |
| `kidnap` | the robot is lifted and put down elsewhere | distance_m, direction_deg, turn_deg |
| `lag` | the brain runs every k-th tick, its input bunched | duration_s, bunch_ticks |
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from mazebot.errors import ConfigError, did_you_mean
from mazebot.faults_config import PRESETS, FaultsConfig

KINDS = (
    "veer", "dropout", "nan_burst", "ghost", "odom_jump", "odom_reset", "stuck_bumper",
    "kidnap", "lag",
)  # fmt: skip
BUMPERS = ("left", "center", "right")


@dataclass(frozen=True, slots=True)
class FaultEvent:
    """One fault. `duration_s` 0 = instantaneous (a jump, a reset, a kidnap)."""

    kind: str
    start_s: float
    duration_s: float = 0.0
    # veer
    right_wheel_scale: float = 1.0
    slip_yaw_rad: float = 0.0
    # nan_burst
    from_frac: float = 0.0
    to_frac: float = 1.0
    value: float = math.nan
    # ghost (placed relative to the laser when it appears)
    range_m: float = 1.0
    bearing_rad: float = 0.0
    radius_m: float = 0.05
    # odom_jump
    dx_m: float = 0.0
    dy_m: float = 0.0
    dyaw_rad: float = 0.0
    # stuck_bumper
    bumper: int = 1
    # kidnap
    distance_m: float = 0.5
    direction_rad: float = 0.0
    turn_rad: float = 0.0
    # lag
    bunch_ticks: int = 3

    @property
    def end_s(self) -> float:
        return self.start_s + self.duration_s

    def describe(self) -> str:
        """One line for telemetry and the dashboard."""
        k = self.kind
        if k == "veer":
            return f"right wheel ×{self.right_wheel_scale:g}, slip σ {math.degrees(self.slip_yaw_rad):.1f}°"
        if k == "nan_burst":
            v = "inf" if math.isinf(self.value) else "NaN"
            return f"{v} over beams {self.from_frac:.0%}–{self.to_frac:.0%} for {self.duration_s:.1f} s"
        if k == "ghost":
            return (
                f"phantom r {self.radius_m:.2f} m at {self.range_m:.2f} m, "
                f"{math.degrees(self.bearing_rad):+.0f}° for {self.duration_s:.1f} s"
            )
        if k == "odom_jump":
            return (
                f"odometry jumps ({self.dx_m:+.2f}, {self.dy_m:+.2f}) m, "
                f"{math.degrees(self.dyaw_rad):+.0f}°"
            )
        if k == "odom_reset":
            return "odometry reset to zero"
        if k == "stuck_bumper":
            return f"{BUMPERS[self.bumper]} bumper stuck for {self.duration_s:.1f} s"
        if k == "kidnap":
            return (
                f"lifted {self.distance_m:.2f} m toward {math.degrees(self.direction_rad):+.0f}°, "
                f"turned {math.degrees(self.turn_rad):+.0f}°"
            )
        if k == "lag":
            return f"brain runs every {self.bunch_ticks} ticks for {self.duration_s:.1f} s"
        return f"no scan for {self.duration_s:.1f} s"


@dataclass(frozen=True, slots=True)
class FaultSchedule:
    name: str
    events: tuple[FaultEvent, ...] = ()

    @property
    def veer(self) -> FaultEvent | None:
        return next((e for e in self.events if e.kind == "veer"), None)

    def as_list(self) -> list[dict[str, Any]]:
        """The schedule for run.json: kind, start, duration and the one-line description."""
        return [
            {
                "kind": e.kind,
                "start_s": round(e.start_s, 3),
                "duration_s": round(e.duration_s, 3),
                "what": e.describe(),
            }
            for e in self.events
        ]


NO_FAULTS = FaultSchedule("none")


# -- presets -------------------------------------------------------------------------------
def _times(rng: np.random.Generator, first_s: float, gap_s: float, end_s: float) -> list[float]:
    out, t = [], first_s
    while True:
        t += float(rng.exponential(gap_s))
        if t >= end_s:
            return out
        out.append(t)


def _u(rng: np.random.Generator, lo_hi: tuple[float, float]) -> float:
    return float(rng.uniform(lo_hi[0], lo_hi[1]))


def _draw(kind: str, t: float, c: FaultsConfig, rng: np.random.Generator) -> FaultEvent:
    """One event of `kind` at `t` with the configured severities."""
    deg = math.radians
    if kind == "dropout":
        return FaultEvent(kind, t, _u(rng, c.dropout_s))
    if kind == "nan_burst":
        w = _u(rng, c.burst_width_frac)
        lo = float(rng.uniform(0.0, 1.0 - w))
        value = math.nan if rng.random() < 0.7 else math.inf
        return FaultEvent(kind, t, _u(rng, c.burst_s), from_frac=lo, to_frac=lo + w, value=value)
    if kind == "ghost":
        return FaultEvent(
            kind, t, _u(rng, c.ghost_s), range_m=_u(rng, c.ghost_range_m),
            bearing_rad=float(rng.uniform(-0.45, 0.45)), radius_m=_u(rng, c.ghost_radius_m),
        )  # fmt: skip
    if kind == "odom_jump":
        if rng.random() < c.odom_reset_frac:
            return FaultEvent("odom_reset", t)
        d, a = _u(rng, c.odom_jump_m), float(rng.uniform(-math.pi, math.pi))
        yaw = float(rng.uniform(-1.0, 1.0)) * deg(c.odom_jump_yaw_deg)
        return FaultEvent(kind, t, dx_m=d * math.cos(a), dy_m=d * math.sin(a), dyaw_rad=yaw)
    if kind == "stuck_bumper":
        return FaultEvent(kind, t, _u(rng, c.stuck_bumper_s), bumper=int(rng.integers(0, 3)))
    if kind == "kidnap":
        return FaultEvent(
            kind, t, distance_m=_u(rng, c.kidnap_m),
            direction_rad=float(rng.uniform(-math.pi, math.pi)),
            turn_rad=float(rng.uniform(-1.0, 1.0)) * deg(c.kidnap_yaw_deg),
        )  # fmt: skip
    if kind == "lag":
        lo, hi = c.lag_bunch_ticks
        return FaultEvent(kind, t, _u(rng, c.lag_s), bunch_ticks=int(rng.integers(lo, hi + 1)))
    raise ValueError(kind)


def _veer(c: FaultsConfig, duration_s: float) -> FaultEvent:
    return FaultEvent(
        "veer", 0.0, duration_s, right_wheel_scale=c.veer_right_wheel_scale,
        slip_yaw_rad=math.radians(c.veer_slip_yaw_deg),
    )  # fmt: skip


_PRESET_KINDS: dict[str, tuple[tuple[str, str], ...]] = {
    "dropout": (("dropout", "dropout_gap_s"), ("nan_burst", "burst_gap_s")),
    "ghosts": (("ghost", "ghost_gap_s"),),
    "odom-jump": (("odom_jump", "odom_jump_gap_s"),),
    "stuck-bumper": (("stuck_bumper", "stuck_bumper_gap_s"),),
    "kidnap": (("kidnap", "kidnap_gap_s"),),
    "lag": (("lag", "lag_gap_s"),),
}
_MIX = ("dropout", "nan_burst", "ghost", "odom_jump", "stuck_bumper", "kidnap", "lag")


def preset_schedule(
    name: str, config: FaultsConfig, duration_s: float, rng: np.random.Generator
) -> FaultSchedule:
    """The seeded schedule of preset `name` over a run of `duration_s`."""
    if name not in PRESETS:
        raise ConfigError(
            f"--faults: unknown preset '{name}'{did_you_mean(name, PRESETS)}; choose one of "
            f"{', '.join(PRESETS)} or pass a fault file (.yaml)"
        )
    events: list[FaultEvent] = []
    if name in ("veer", "all"):
        events.append(_veer(config, duration_s))
    if name == "all":
        for t in _times(rng, config.first_s, config.all_gap_s, duration_s):
            events.append(_draw(_MIX[int(rng.integers(0, len(_MIX)))], t, config, rng))
    for kind, gap_field in _PRESET_KINDS.get(name, ()):
        gap = float(getattr(config, gap_field))
        events.extend(
            _draw(kind, t, config, rng) for t in _times(rng, config.first_s, gap, duration_s)
        )
    events.sort(key=lambda e: e.start_s)
    return FaultSchedule(name, tuple(events))


# -- fault files ---------------------------------------------------------------------------
class _FileEvent(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    kind: Literal[
        "veer", "dropout", "nan_burst", "ghost", "odom_jump", "odom_reset", "stuck_bumper",
        "kidnap", "lag",
    ]  # fmt: skip
    at_s: float = Field(ge=0)
    duration_s: float = Field(0.0, ge=0)
    right_wheel_scale: float = Field(0.95, gt=0)
    slip_yaw_deg: float = Field(0.0, ge=0)
    from_frac: float = Field(0.0, ge=0, le=1)
    to_frac: float = Field(1.0, ge=0, le=1)
    value: Literal["nan", "inf"] = "nan"
    range_m: float = Field(1.0, gt=0)
    bearing_deg: float = 0.0
    radius_m: float = Field(0.05, gt=0)
    dx_m: float = 0.0
    dy_m: float = 0.0
    dyaw_deg: float = 0.0
    bumper: Literal["left", "center", "right"] = "center"
    distance_m: float = Field(0.5, ge=0)
    direction_deg: float = 0.0
    turn_deg: float = 0.0
    bunch_ticks: int = Field(3, ge=1)

    def event(self) -> FaultEvent:
        r = math.radians
        return FaultEvent(
            self.kind, self.at_s, self.duration_s, self.right_wheel_scale, r(self.slip_yaw_deg),
            self.from_frac, self.to_frac, math.inf if self.value == "inf" else math.nan,
            self.range_m, r(self.bearing_deg), self.radius_m, self.dx_m, self.dy_m,
            r(self.dyaw_deg), BUMPERS.index(self.bumper), self.distance_m,
            r(self.direction_deg), r(self.turn_deg), self.bunch_ticks,
        )  # fmt: skip


class _FaultFile(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    version: Literal[1]
    faults: list[_FileEvent]


def fault_schedule_from_dict(data: Any, source: str) -> FaultSchedule:
    """A fault file's contents (already parsed) → a schedule; one-line ConfigError if bad."""
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: a fault file is a mapping with 'version: 1' and 'faults:'")
    try:
        f = _FaultFile.model_validate(data)
    except ValidationError as err:
        e = err.errors()[0]
        loc = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in e["loc"]).lstrip(".")
        hint = ""
        if e["type"] == "extra_forbidden":
            hint = did_you_mean(str(e["loc"][-1]), _FileEvent.model_fields)
        raise ConfigError(f"{source}: {loc}: {e['msg']}{hint}") from None
    for i, ev in enumerate(f.faults):
        if ev.kind == "nan_burst" and ev.to_frac <= ev.from_frac:
            raise ConfigError(f"{source}: faults[{i}]: to_frac must be above from_frac")
    events = sorted((ev.event() for ev in f.faults), key=lambda e: e.start_s)
    return FaultSchedule(Path(source).name, tuple(events))


def load_fault_file(path: str | Path) -> FaultSchedule:
    p = Path(path)
    try:
        data = yaml.safe_load(p.read_text())
    except OSError as err:
        raise ConfigError(
            f"{p}: cannot read fault file ({err.strerror}); pass a YAML file"
        ) from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark else ""
        raise ConfigError(f"{p}: not valid YAML{where}; fix the syntax") from None
    return fault_schedule_from_dict(data, str(p))


def schedule_for(
    config: FaultsConfig, duration_s: float, rng: np.random.Generator
) -> FaultSchedule:
    """The run's schedule: the file if one is configured, else the preset's seeded draw."""
    if config.file:
        return load_fault_file(config.file)
    return preset_schedule(config.preset, config, duration_s, rng)
