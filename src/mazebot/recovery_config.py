"""The `recovery:` config section: how the brain notices faults it must not trust, and recovers.

Owned by `mazebot.odometry_repair`, `mazebot.mapping.trust`, `mazebot.relocalise` and the
governor's fault rules (`mazebot.safety`).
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
    trust_suspect_mixed_frac: float = Field(
        0.15,
        gt=0,
        le=1,
        description="…or this share of the judged returns seen through mapped walls, with at "
        "least trust_suspect_mixed_on_free of those on mapped cells on free space",
    )
    trust_suspect_mixed_on_free: float = Field(
        0.08, ge=0, le=1, description="the on-free share that mixed evidence needs"
    )
    trust_min_returns: int = Field(
        40, ge=1, description="returns on mapped cells needed to judge a scan"
    )
    trust_lost_s: float = Field(
        2.0, ge=0, description="suspect this long (robot stopped): the map is lost, s"
    )
    trust_beam_stride: int = Field(4, ge=1, description="judge every n-th beam")
    trust_through_margin_m: float = Field(
        0.3,
        ge=0,
        description="a ray crossing a mapped wall this far before its end: seen through, m",
    )
    trust_doubt_returns: int = Field(
        5, ge=1, description="contradicting returns (either kind) in one scan that raise doubt"
    )
    trust_doubt_frac: float = Field(
        0.05, gt=0, le=1, description="…making up this share of its judged returns"
    )
    trust_doubt_hold_s: float = Field(
        2.0, ge=0, description="doubt lasts this long after the last doubtful scan, s"
    )
    scan_jump: bool = Field(
        True,
        description="judge each scan against the last one moved by the odometry (off only where "
        "scans and odometry are not paired at one instant; the ROS node pairs them by stamp)",
    )
    jump_residual_m: float = Field(
        0.06,
        gt=0,
        description="a scan whose points lie this far (median) from the last scan's, moved by "
        "the odometry between them: the robot was moved, the pose is lost, m",
    )
    jump_min_points: int = Field(
        20, ge=1, description="points of a scan inside the last one's view needed to judge it"
    )
    lag_gap_factor: float = Field(
        1.5, gt=1, description="a tick later than this many ticks is late"
    )
    lag_hold_s: float = Field(
        2.0, ge=0, description="after a late tick, hold to the near speed this long, s"
    )
    bumper_stuck_s: float = Field(
        2.0, gt=0, description="a bumper pressed this long with a clear scan ahead is suspect, s"
    )
    bumper_stuck_moved_m: float = Field(
        0.05,
        gt=0,
        description="a bumper still pressed after the robot moved this far is suspect, m",
    )
    map_lost_hold_s: float = Field(
        1.0, ge=0, description="stand still this long after declaring the map lost, s"
    )
    reloc_in_place_m: float = Field(
        0.1,
        ge=0,
        description="a re-localisation landing this near the pose it started from confirms the "
        "pose: the map is what is wrong there, m",
    )
    reloc_in_place_deg: float = Field(5.0, ge=0, description="…and within this heading, deg")
    map_repair_s: float = Field(
        20.0,
        ge=0,
        description="after a re-localisation confirmed the pose, contradictions only raise doubt "
        "this long (the mapper redraws the part the map holds wrong), s",
    )
    reloc_enabled: bool = Field(
        True, description="on a lost map, try to re-localise in it before starting a new one"
    )
    reloc_turn_deg: float = Field(
        360.0, gt=0, le=720, description="turn in place this far to gather the scans, deg"
    )
    reloc_turn_radps: float = Field(
        0.6, gt=0, description="yaw rate of that turn, rad/s (the Kinect sees 60° at a time)"
    )
    reloc_max_restarts: int = Field(
        3,
        ge=0,
        description="moved again during the turn (the scan check fires; with it off, an "
        "odometry jump): start it again from there at most this often, then the attempt fails",
    )
    reloc_window_m: float = Field(
        1.5, gt=0, description="search this far around the pose the map was lost at, m"
    )
    reloc_sigma_m: float = Field(
        0.08, gt=0, description="width of the likelihood field the scans are scored on, m"
    )
    reloc_min_score: float = Field(
        0.4, gt=0, le=1, description="mean field value at the best pose needed to accept it"
    )
    reloc_max_ambiguity: float = Field(
        0.85,
        gt=0,
        le=1,
        description="accept only when the best distinct other pose scores under this share",
    )
    reloc_max_contradicting: float = Field(
        0.1, ge=0, le=1, description="share of points on mapped free space allowed at the pose"
    )
    reloc_min_points: int = Field(
        60, ge=1, description="distinct returns (0.05 m cells) needed to search at all"
    )
