"""SLAM parameters (owned by mazebot.slam); every field documents its unit.

One filter config (`FilterConfig`), nested twice in `SlamConfig`: `offline` (`mazebot slam` on
a recorded log) and `live` (the `slam` mapper in the simulator and on the robot). The live
section has its own defaults (`LIVE_DEFAULTS`); a YAML `slam.live` mapping overrides them key by
key. Defaults were chosen by measurement on the Intel Research Lab and ACES logs and in the
simulator (see docs/benchmarks.md, section "SLAM").
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from mazebot.slam.graph_config import GraphConfig

MAX_TILES_A_SIDE = 512  # of the map a particle may cover: its tile table is this squared


class FilterConfig(BaseModel):
    """One particle filter's settings (`ParticleFilter`, `run_log`); the offline defaults."""

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)

    particles: int = Field(60, ge=1, le=1000, description="number of particles")
    threads: int = Field(
        0,
        ge=0,
        le=256,
        description="threads of the matching and map-update kernels (particles run in parallel; "
        "0 = one per core)",
    )
    resolution_m: float = Field(0.05, gt=0, description="map cell size, m")
    tile_cells: Literal[8, 16, 32, 64, 128] = Field(
        32, description="side of a copy-on-write map tile (a power of two), cells"
    )
    map_extent_m: float = Field(
        204.8, gt=0, description="side of the square the maps may cover, centred on the start, m"
    )
    linear_update_m: float = Field(
        0.5, ge=0, description="process a scan after this much travel since the last one, m"
    )
    angular_update_rad: float = Field(
        0.25, ge=0, description="... or after this much rotation since the last one, rad"
    )
    srr: float = Field(0.05, ge=0, description="translation σ per metre of translation, m/m")
    srt: float = Field(
        0.05,
        ge=0,
        description="rotation σ per metre of translation (gmapping 0.2; lower keeps the heading "
        "from drifting along featureless corridors), rad/m",
    )
    str_: float = Field(
        0.05, ge=0, alias="str", description="translation σ per radian of rotation, m/rad"
    )
    stt: float = Field(0.05, ge=0, description="rotation σ per radian of rotation, rad/rad")
    min_sigma_m: float = Field(0.005, gt=0, description="floor of the translation σ, m")
    min_sigma_rad: float = Field(0.005, gt=0, description="floor of the rotation σ, rad")
    heading_walk_rad_per_sqrt_s: float = Field(
        0.0,
        ge=0,
        description="the heading's random walk with time (a gyro's angle random walk): the "
        "rotation σ of an update is also at least this × √(time since the last one); 0 = the "
        "motion terms alone, rad/√s",
    )
    usable_range_m: float = Field(
        15.0, gt=0, description="beams longer than this clear free space up to it, no hit, m"
    )
    nan_beams: Literal["ignore", "free"] = Field(
        "ignore", description="NaN beams: ignored, or treated as 'no return' (clear free space)"
    )
    match_beams: int = Field(60, ge=3, description="at most this many beams used for matching")
    map_beams: int = Field(180, ge=3, description="at most this many beams folded into the maps")
    lstep_m: float = Field(0.05, gt=0, description="first translation step of the matcher, m")
    astep_rad: float = Field(0.05, gt=0, description="first rotation step of the matcher, rad")
    match_from: Literal["sample", "odometry"] = Field(
        "sample",
        description="start each particle's match at its motion-model sample (gmapping) or at "
        "its odometry prediction (Grisetti 2007; diversity then comes from the proposal)",
    )
    odometry_weight: float = Field(
        0.0,
        ge=0,
        description="weight of the odometry prior in the matcher's objective (score − "
        "w² · Mahalanobis² / 2 to the odometry prediction; 0 = pure scan matching), √score",
    )
    heading_weight_travel: float = Field(
        1.0,
        ge=0,
        description="on an update due to travel (not rotation), the heading's share of the "
        "odometry prior's weight (< 1: the walls in view correct the gyro's heading; a turn in "
        "place keeps the whole prior, as a young map cannot), 1",
    )
    max_correction_sigma: float = Field(
        4.0,
        gt=0,
        description="the matcher never moves a particle further than this many motion-model σ "
        "from its odometry prediction (per axis: x, y, yaw); guards against jumps, 1",
    )
    yaw_starts: int = Field(
        0, ge=0, le=20, description="headings tried each side of the start before climbing"
    )
    yaw_start_step_rad: float = Field(0.01, gt=0, description="spacing of those headings, rad")
    rescue_score_frac: float = Field(
        0.5,
        ge=0,
        le=1,
        description="a match scoring below this × beams (after a fast turn or a gap in the "
        "scans) is retried from the best heading of a scan over the whole correction box; "
        "0 = never, 1",
    )
    rescue_yaw_step_rad: float = Field(
        0.01, gt=0, description="spacing of the headings of that scan, rad"
    )
    point_to_line: bool = Field(
        True,
        description="measure a beam's miss as its distance to the wall line through the two "
        "nearest mean hit points (as point-to-plane ICP: a beam may slide along a wall), not "
        "to the nearest point",
    )
    far_face_cos: float | None = Field(
        None,
        ge=0,
        le=1,
        description="a beam does not match a cell whose hits came from beams pointing against "
        "it (mean hit direction · beam direction below −this): a thin wall's far face, seen for "
        "the first time, is not its near face; null = off, 1",
    )
    match_levels: int = Field(5, ge=1, le=12, description="step halvings of the matcher")
    box_steps: bool = Field(
        False,
        description="start the matcher's steps at no more than half the correction box (per "
        "axis: x y, yaw), so the halvings refine within it (a tight motion model leaves the "
        "fixed first steps outside the box)",
    )
    sigma_score_m: float = Field(0.05, gt=0, description="σ of the matcher's score kernel, m")
    sigma_lik_m: float = Field(0.075, gt=0, description="σ of the beam likelihood, m")
    null_lik: float = Field(
        -0.5, le=0, description="log-likelihood of a beam without a match, nats"
    )
    occ_threshold: float = Field(
        0.25, gt=0, lt=1, description="hits/visits above which a cell is occupied"
    )
    min_score_frac: float = Field(
        0.15, ge=0, le=1, description="keep the odometry pose when score < this × beams"
    )
    likelihood_gain: float = Field(
        0.08, gt=0, description="weight = gain × log-likelihood (beams are correlated), 1"
    )
    proposal: Literal["gaussian", "mode"] = Field(
        "mode",
        description="gaussian: draw from the Gaussian fitted around the match (improved "
        "proposal); mode: take the matched pose",
    )
    lattice_m: float = Field(0.02, gt=0, description="spacing of the proposal lattice, m")
    lattice_rad: float = Field(0.01, gt=0, description="spacing of the proposal lattice, rad")
    track: bool = Field(
        False,
        description="offline: match every scan between filter updates against the best "
        "particle's map and give the filter these scan-matched increments as odometry",
    )
    refine: Literal["none", "skipped", "all"] = Field(
        "skipped",
        description="offline: after the run, match the scans the filter skipped (or all) "
        "against the best particle's final map, starting from the odometry-composed pose",
    )
    refine_odometry_weight: float = Field(
        1.0,
        ge=0,
        description="weight of the odometry prior in that refinement (as `odometry_weight`, "
        "σ from the motion model over the odometry since the last processed scan), √score",
    )
    resample_threshold: float = Field(
        0.5, gt=0, le=1, description="resample when N_eff < this × particles"
    )
    heading_bias_window_s: float = Field(
        0.0,
        ge=0,
        description="live: learn the gyro's heading bias from the filter's heading over about "
        "this long and take it out of the odometry (`heading_bias`); 0 = off, s",
    )
    heading_bias_min_span_s: float = Field(
        30.0, ge=0, description="live: apply the learnt bias only after this much time, s"
    )
    heading_bias_max_radps: float = Field(
        0.01, ge=0, description="live: the learnt bias is clamped to ± this, rad/s"
    )
    compass_sigma_rad: float = Field(
        0.0,
        ge=0,
        description="live: σ of the heading read from the straight walls in view against their "
        "direction (modulo 90°) learnt from the first scans (`wall_compass`), folded into each "
        "particle's heading prior; 0 = off, rad",
    )
    compass_window_rad: float = Field(
        0.07,
        gt=0,
        le=0.3,
        description="live: straight wall pieces within this of the wall direction at the "
        "predicted heading are read, rad",
    )
    compass_kernel_rad: float = Field(
        0.012,
        gt=0,
        le=0.3,
        description="live: ... and their mode is found with a Gaussian kernel of this σ (about "
        "one straight piece's direction noise; a second direction a few σ off barely moves "
        "it), rad",
    )
    compass_min_support_m: float = Field(
        0.5, gt=0, description="live: a scan reads a heading only with this much wall in it, m"
    )
    compass_min_agree: float = Field(
        0.5,
        gt=0,
        le=1,
        description="live: the first scans' wall pieces must agree on one direction (mod 90°) "
        "by at least this share of their length, else the compass stays off, 1",
    )

    @model_validator(mode="after")
    def _bounded_maps(self) -> FilterConfig:
        tiles = self.map_extent_m / (self.resolution_m * self.tile_cells)
        if tiles > MAX_TILES_A_SIDE:
            raise ValueError(
                f"map_extent_m / (resolution_m × tile_cells) = {tiles:.0f} tiles a side; at most "
                f"{MAX_TILES_A_SIDE} (a larger cell or tile, or a smaller extent)"
            )
        return self


# The live mapper's settings where they differ from the offline ones, measured in the simulator
# (docs/benchmarks.md, "SLAM in the simulator"): fewer particles on one thread (leaves the other
# core to the simulator or the robot's nodes), updates every 0.1 m / 0.1 rad, the Gaussian
# proposal from the odometry prediction with the odometry prior, no point-to-line (ATE 0.029 vs
# 0.039 m over 20 mazes), and the motion noise scaled to the TurtleBot's wheel + gyro odometry
# (0.3 × srr, str and the translation floor), far better than a Radish log's. The heading model
# is the gyro's (0.2 × srt and stt, floor 0.0008 rad: a looser one let each particle's heading
# walk with its own map during fast turns), its slow bias learnt from the filter and taken out
# of the odometry, and the climber's steps started inside that tight correction box (third
# session; docs/benchmarks.md, "Live mapper, third session"). On an update due to travel the
# heading keeps 0.3 of the prior's weight (fourth session: with all of it the filter followed
# the gyro's heading in spiral 1 and corridors 7; a turn in place keeps it all). The heading's σ
# is at least the gyro's random walk over the update's time, 0.002 rad/√s (fifth session: at the
# contest's 0.1 m/s an update of 0.1 m takes 1 s, and the distance terms alone gave half the
# gyro's walk; sixth session: ATE 0.024 -> 0.015 m on contest 1-10, 0.071 -> 0.050 m on spirals
# 1-10; docs/benchmarks.md, "Sixth session: the live mapper's heading walks with time").
LIVE_DEFAULTS: dict[str, Any] = {
    "particles": 30,
    "threads": 1,
    "point_to_line": False,
    "linear_update_m": 0.1,
    "angular_update_rad": 0.1,
    "proposal": "gaussian",
    "match_from": "odometry",
    "odometry_weight": 1.0,
    "srr": 0.015,
    "srt": 0.01,
    "str_": 0.015,
    "stt": 0.01,
    "min_sigma_m": 0.0015,
    "min_sigma_rad": 0.0008,
    "box_steps": True,
    "heading_weight_travel": 0.3,
    "heading_walk_rad_per_sqrt_s": 0.002,
    "heading_bias_window_s": 120.0,
    "compass_sigma_rad": 0.006,
    "far_face_cos": 0.5,
}


class SlamConfig(BaseModel):
    """`offline`: `mazebot slam` (its `--particles` overrides `offline.particles`); `live`: the
    `slam` mapper of `mazebot run` and `mazebot ros explore`."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    offline: FilterConfig = FilterConfig()
    live: FilterConfig = FilterConfig(**LIVE_DEFAULTS)
    backend: Literal["rbpf", "graph"] = Field(
        "graph",
        description="offline (`mazebot slam`): the pose graph with loop closures (section "
        "`graph`; it shares `offline`'s matcher and map settings; more accurate on all three "
        "public logs, docs/benchmarks.md issue 14), or the particle filter",
    )
    graph: GraphConfig = GraphConfig()

    @model_validator(mode="before")
    @classmethod
    def _live_defaults(cls, data: Any) -> Any:
        """A partial `live:` mapping overrides the live defaults, not the offline ones."""
        if isinstance(data, dict) and isinstance(data.get("live"), dict):
            live = data["live"]
            defaults = {
                k: v for k, v in LIVE_DEFAULTS.items() if not (k == "str_" and "str" in live)
            }
            return {**data, "live": {**defaults, **live}}
        return data
