"""The `faults:` config section: which faults a simulated run meets, and how severe they are.

`preset` names a seeded schedule (`mazebot.sim.faults.PRESETS`); `file` a fault file instead.
The severity fields are the documented ranges every preset draws from (uniform unless said
otherwise); event times form a Poisson process with the given mean gap, starting after
`first_s`. Owned by mazebot.sim.faults.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

PRESETS = (
    "none", "veer", "dropout", "ghosts", "odom-jump", "stuck-bumper", "kidnap", "lag", "all",
)  # fmt: skip
Preset = Literal[
    "none", "veer", "dropout", "ghosts", "odom-jump", "stuck-bumper", "kidnap", "lag", "all",
]  # fmt: skip


class FaultsConfig(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    preset: Preset = Field("none", description="a seeded fault schedule, or none")
    file: str | None = Field(None, description="a fault file (YAML) instead of a preset")
    first_s: float = Field(10.0, ge=0, description="no random fault before this robot time, s")
    # veer: the report's §4.3 (the whole run)
    veer_right_wheel_scale: float = Field(
        0.95, gt=0, description="true/commanded right-wheel travel under `veer` (0.995 normal)"
    )
    veer_slip_yaw_deg: float = Field(
        3.0, ge=0, description="σ of the heading slip per tick in contact under `veer`, deg"
    )
    # dropout: the scan stops arriving; NaN/inf bursts over part of the scan
    dropout_gap_s: float = Field(20.0, gt=0, description="mean time between dropouts, s")
    dropout_s: tuple[float, float] = Field((0.5, 3.0), description="dropout length range, s")
    burst_gap_s: float = Field(15.0, gt=0, description="mean time between NaN/inf bursts, s")
    burst_s: tuple[float, float] = Field((0.3, 1.5), description="burst length range, s")
    burst_width_frac: tuple[float, float] = Field(
        (0.1, 0.5), description="share of the beams a burst covers (one contiguous block)"
    )
    # ghosts: short spurious returns (a leg, a cable)
    ghost_gap_s: float = Field(8.0, gt=0, description="mean time between ghosts, s")
    ghost_s: tuple[float, float] = Field((0.3, 2.0), description="ghost lifetime range, s")
    ghost_range_m: tuple[float, float] = Field(
        (0.5, 2.0), description="ghost distance from the laser when it appears, m"
    )
    ghost_radius_m: tuple[float, float] = Field((0.03, 0.08), description="ghost radius, m")
    # odom-jump: an odometry jump, or a reset to zero as after a base reboot
    odom_jump_gap_s: float = Field(60.0, gt=0, description="mean time between jumps, s")
    odom_jump_m: tuple[float, float] = Field((0.3, 1.0), description="jump size range, m")
    odom_jump_yaw_deg: float = Field(30.0, ge=0, description="jump heading range ±, deg")
    odom_reset_frac: float = Field(
        0.5, ge=0, le=1, description="share of the jumps that are resets to zero"
    )
    # stuck-bumper: pressed with nothing there
    stuck_bumper_gap_s: float = Field(40.0, gt=0, description="mean time between sticks, s")
    stuck_bumper_s: tuple[float, float] = Field((2.0, 8.0), description="stuck length range, s")
    # kidnap: picked up and put down (odometry does not see it)
    kidnap_gap_s: float = Field(120.0, gt=0, description="mean time between kidnaps, s")
    kidnap_m: tuple[float, float] = Field((0.3, 1.0), description="displacement range, m")
    kidnap_yaw_deg: float = Field(30.0, ge=0, description="heading change range ±, deg")
    # lag: ticks that arrive late or bunched, as on a loaded laptop
    lag_gap_s: float = Field(30.0, gt=0, description="mean time between lag spells, s")
    lag_s: tuple[float, float] = Field((2.0, 10.0), description="lag spell length range, s")
    lag_bunch_ticks: tuple[int, int] = Field(
        (2, 5), description="the brain runs every k-th tick in a spell (k in this range)"
    )
    # all: a random mix
    all_gap_s: float = Field(15.0, gt=0, description="mean time between faults under `all`, s")
