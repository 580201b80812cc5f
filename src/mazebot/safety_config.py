"""Safety governor parameters (owned by mazebot.safety)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field


class SafetyConfig(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    scan_timeout_s: float = Field(0.5, gt=0, description="stop when no scan for this long, s")
    odom_jump_m: float = Field(0.5, gt=0, description="an odometry step larger than this stops, m")
    odom_jump_hold_s: float = Field(
        0.5, ge=0, description="stay stopped this long after an odometry jump, s"
    )
    nan_scan_stop_s: float = Field(
        5.0,
        ge=0,
        description="an all-NaN scan blocks forward motion at once; after this long a full stop, s",
    )
    near_margin_m: float = Field(
        0.04,
        ge=0,
        description="extra clearance for map/odometry error before the near-obstacle limit, m",
    )
    unconfirmed_margin_m: float = Field(
        0.04,
        ge=0,
        description="more clearance again to a map wall that neither the scan nor a return of "
        "the last memory_s confirms (seen long ago: it carries the mapper's drift since), m",
    )
    horizon_ticks: int = Field(
        2, ge=1, description="ticks of travel at max speed looked ahead along the motion"
    )
    speed_margin_frac: float = Field(
        0.01,
        ge=0,
        lt=1,
        description="commanded limits sit this fraction under the rule's (the simulated base "
        "never overshoots a command; a right wheel k× faster drives (1 + k)/2 × it)",
    )
    contact_margin_m: float = Field(
        0.01,
        ge=0,
        description=(
            "no motion that would bring the edge this near a remembered return or contact, m "
            "(the nearest of many noisy returns reads 2-3 cm short already: with 0.03 gaps "
            "under ≈ 0.47 m were refused)"
        ),
    )
    map_pass_m: float = Field(
        0.20,
        gt=0,
        description=(
            "no motion brings the centre nearer than this to an occupied map cell's centre; "
            "the planners route no nearer (nbv: its lethal distance), m"
        ),
    )
    contact_memory_s: float = Field(
        30.0,
        ge=0,
        description="contacts and scan returns this recent (and the scan) block motion, s",
    )
    memory_s: float = Field(
        30.0, ge=0, description="scan returns remembered in the odometry frame this long, s"
    )
    memory_stride: int = Field(4, ge=1, description="remember every n-th beam")
    memory_clear_margin_m: float | None = Field(
        0.10,
        ge=0,
        description=(
            "a remembered return is forgotten when every beam of a new scan within "
            "memory_clear_width_m of it measured a return this much beyond it (a ghost, a leg: "
            "later beams pass through it; a real surface keeps ending them), m (null: never)"
        ),
    )
    memory_clear_width_m: float = Field(
        0.03, ge=0, description="sideways half-width of the beams that must pass a return, m"
    )
    unknown_is_obstacle: bool = Field(
        True, description="unknown map cells near the robot count as possible obstacles"
    )
    seen_s: float = Field(
        30.0,
        ge=0,
        description="unknown map cells that a beam crossed this recently do not count, s (0: off)",
    )
    seen_size_m: float = Field(
        24.0, gt=0, le=50, description="side of the raster of crossed cells, odometry frame, m"
    )
    seen_resolution_m: float = Field(0.05, gt=0, description="cell of that raster, m")
    seen_reach_m: float = Field(
        3.0, gt=0, description="beams mark the cells they cross up to this far from the laser, m"
    )
    nan_beam_is_near: bool = Field(
        True, description="a NaN beam counts as an obstacle at range_min (it is closer than that)"
    )
