"""The `recovery:` config section: how the brain notices faults it must not trust, and recovers.

Owned by `mazebot.odometry_repair`, `mazebot.mapping.trust` and the governor's fault rules
(`mazebot.safety`).
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field


class RecoveryConfig(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    odom_slack_m: float = Field(
        0.05, ge=0, description="odometry step beyond max speed · Δt + this is a jump, m"
    )
    odom_slack_deg: float = Field(
        9.0, ge=0, description="odometry turn beyond max yaw rate · Δt + this is a jump, deg"
    )
    trust_tolerance_m: float = Field(
        0.15, ge=0, description="a return this far from every mapped wall contradicts the map, m"
    )
    trust_suspect_frac: float = Field(
        0.35, gt=0, le=1, description="share of contradicting returns that makes the pose suspect"
    )
    trust_min_returns: int = Field(
        40, ge=1, description="returns on mapped cells needed to judge a scan"
    )
    trust_lost_s: float = Field(
        2.0, ge=0, description="suspect this long (robot stopped): the map is lost, s"
    )
    trust_beam_stride: int = Field(4, ge=1, description="judge every n-th beam")
    lag_gap_factor: float = Field(
        1.5, gt=1, description="a tick later than this many ticks is late"
    )
    lag_hold_s: float = Field(
        2.0, ge=0, description="after a late tick, hold to the near speed this long, s"
    )
    bumper_stuck_s: float = Field(
        2.0, gt=0, description="a bumper pressed this long with a clear scan ahead is suspect, s"
    )
    map_lost_hold_s: float = Field(
        1.0, ge=0, description="stand still this long after declaring the map lost, s"
    )
