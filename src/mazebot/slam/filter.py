"""A Rao-Blackwellized particle filter for 2D laser SLAM (GMapping class).

`ParticleFilter.step(odom_pose, scan)` folds one scan in. The first scan that sees anything
builds the initial map (shared by all particles) at `initial_pose` (default the map-frame
origin: the map frame is then the base pose at the first scan). Later scans are processed only
after `linear_update_m` of travel or `angular_update_rad` of rotation since the last processed
one (others return False and change nothing). A processed scan: sample each particle's
odometry motion (gmapping's srr, srt, str, stt; the heading's σ at least its random walk over the
scan stamps' interval, `heading_walk_rad_per_sqrt_s`), match the scan against the particle's own map
(`matcher.match_all`: hill climbing, optionally with an odometry prior — its heading term
weighed by `heading_weight_travel` on an update due to travel rather than rotation — never
further than `max_correction_sigma` σ from the odometry prediction; then the matched pose or a
draw from the improved proposal), update the weights with the scan likelihood, resample (low variance) when
N_eff < threshold × N, and fold the scan into every particle's map. An absolute heading reading
given with a scan (the live mapper's wall compass) joins every particle's heading prior first
(`fuse_heading`). Randomness comes only from the Generator passed in.

The filter keeps every particle's ancestry, so `trajectory()` is the best particle's whole path
(one pose per processed scan), consistent with its map (`grid()`).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from mazebot.angles import wrap_angle
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import LaserScan, Pose2D
from mazebot.slam.beams import Beams, prepare
from mazebot.slam.config import FilterConfig
from mazebot.slam.matcher import Hypotheses, climb_steps, match_all, match_params, match_scan
from mazebot.slam.pose_rows import compose_rows
from mazebot.slam.raycast import integrate, scan_rays
from mazebot.slam.tilemap import TilePool, render

INTEGRATE_CHUNK = 8  # particles per map-update batch


def fuse_heading(
    prior: np.ndarray, sigma: np.ndarray, isig: np.ndarray, heading_rad: float,
    heading_sigma_rad: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """Each particle's heading prior (mean `prior[:, 2]`, weight `isig[:, 2]` in the climb,
    σ `sigma[:, 2]` in the proposal) combined with one absolute heading reading, as the product
    of two Gaussians (the reading's weight in the climb is 1 / its σ). New arrays."""
    p_odo = isig[:, 2] ** 2
    p_read = 1.0 / heading_sigma_rad**2
    prior, sigma, isig = prior.copy(), sigma.copy(), isig.copy()
    prior[:, 2] += p_read / (p_odo + p_read) * wrap_angle(heading_rad - prior[:, 2])
    isig[:, 2] = np.sqrt(p_odo + p_read)
    sigma[:, 2] = 1.0 / np.sqrt(1.0 / sigma[:, 2] ** 2 + p_read)
    return prior, sigma, isig


def motion_sigma(cfg: FilterConfig, delta: np.ndarray, dt_s: float = 0.0) -> np.ndarray:
    """σ (x, y, yaw) of the odometry motion model (gmapping's four terms) for one increment
    over `dt_s`; the heading's σ is also at least its random walk over that time."""
    trans = math.hypot(delta[0], delta[1])
    rot = abs(delta[2])
    walk = cfg.heading_walk_rad_per_sqrt_s * math.sqrt(max(dt_s, 0.0))
    return np.array(
        [
            max(cfg.srr * abs(delta[0]) + cfg.str_ * rot, cfg.min_sigma_m),
            max(cfg.srr * abs(delta[1]) + cfg.str_ * rot, cfg.min_sigma_m),
            max(cfg.stt * rot + cfg.srt * trans, cfg.min_sigma_rad, walk),
        ]
    )


class ParticleFilter:
    """The filter state; not thread-safe, one instance per run."""

    def __init__(
        self,
        cfg: FilterConfig,
        rng: np.random.Generator,
        mount: Pose2D,
        initial_pose: Pose2D | None = None,
    ):
        self.cfg = cfg
        self.rng = rng
        self.n = cfg.particles
        self.mount = np.array([mount.x_m, mount.y_m, mount.yaw_rad])
        self.pool = TilePool(self.n, cfg.resolution_m, cfg.tile_cells, cfg.map_extent_m)
        start = initial_pose or Pose2D()
        self.poses = np.tile(np.array([start.x_m, start.y_m, start.yaw_rad]), (self.n, 1))
        self.logw = np.zeros(self.n)
        self.path_score = np.zeros(self.n)  # accumulated log weight, inherited on resampling
        self.last_odom: Pose2D | None = None
        self.last_stamp_s: float | None = None  # the last processed scan's
        self._start = self.poses[0].copy()
        self.hist_poses: list[np.ndarray] = []
        self.hist_parent: list[np.ndarray] = []
        self.resamples = 0
        cores = nb.config.NUMBA_NUM_THREADS
        self._threads = min(cfg.threads, cores) if cfg.threads > 0 else cores
        self.map_version = 0
        self._grid: OccupancyGrid | None = None
        self._grid_version = -1
        self.match_params = match_params(cfg)

    @property
    def steps(self) -> int:
        return len(self.hist_poses)

    @property
    def best(self) -> int:
        return int(np.argmax(self.path_score))

    def best_pose(self) -> Pose2D:
        x, y, a = self.poses[self.best]
        return Pose2D(float(x), float(y), float(a))

    def due(self, odom_pose: Pose2D) -> bool:
        """Whether a scan at this odometry pose would be processed."""
        if self.last_odom is None:
            return True
        d = odom_pose.relative_to(self.last_odom)
        return (
            math.hypot(d.x_m, d.y_m) >= self.cfg.linear_update_m
            or abs(d.yaw_rad) >= self.cfg.angular_update_rad
        )

    def step(
        self, odom_pose: Pose2D, scan: LaserScan, heading_rad: float | None = None,
        heading_sigma_rad: float = 0.0,
    ) -> bool:  # fmt: skip
        """Fold one scan in when due; True when the filter processed it. `heading_rad`: an
        absolute heading reading for this scan (σ `heading_sigma_rad`), fused into every
        particle's heading prior before the match."""
        if not self.due(odom_pose):
            return False
        # numba's thread count is per calling thread: set it for this filter's kernels
        nb.set_num_threads(self._threads)
        beams = prepare(scan, self.cfg)
        if self.last_odom is None:
            if beams.n_hits == 0:
                return False  # wait for a scan that sees something to start the map
            self._integrate(beams, self.poses[:1])
            self.pool.share_from(0)
        else:
            d = odom_pose.relative_to(self.last_odom)
            dt_s = 0.0 if self.last_stamp_s is None else scan.stamp_s - self.last_stamp_s
            reading = None if heading_rad is None else (heading_rad, heading_sigma_rad)
            self._predict_and_correct(np.array([d.x_m, d.y_m, d.yaw_rad]), beams, dt_s, reading)
            self._integrate(beams, self.poses)
        self.last_odom = odom_pose
        self.last_stamp_s = scan.stamp_s
        return True

    def _predict_and_correct(
        self, delta: np.ndarray, beams: Beams, dt_s: float,
        heading: tuple[float, float] | None = None,
    ) -> None:  # fmt: skip
        cfg, n = self.cfg, self.n
        sig = motion_sigma(cfg, delta, dt_s)
        noisy = delta[None, :] + sig[None, :] * self.rng.standard_normal((n, 3))
        predicted = compose_rows(self.poses, noisy)
        prior = compose_rows(self.poses, np.repeat(delta[None, :], n, axis=0))
        sxy = max(sig[0], sig[1])
        sigma = np.repeat(np.array([[sxy, sxy, sig[2]]]), n, axis=0)
        normals = self.rng.standard_normal((n, 3))
        n_beams = len(beams.match_x)
        if n_beams >= 3:
            isig = cfg.odometry_weight / sigma
            if self._travelled(delta):
                isig[:, 2] *= cfg.heading_weight_travel
            bound = np.maximum(cfg.max_correction_sigma * sigma, np.abs(predicted - prior) + 1e-9)
            if heading is not None and heading[1] > 0.0:
                fused, sigma, isig = fuse_heading(prior, sigma, isig, *heading)
                bound[:, 2] += np.abs(fused[:, 2] - prior[:, 2])  # the odometry's stays inside
                prior = fused
            hyp = Hypotheses(
                prior if cfg.match_from == "odometry" else predicted, prior, sigma, normals, isig,
                bound,
            )  # fmt: skip
            poses, dlogw, _scores = match_all(
                self.pool.maps(), hyp, match_scan(self.mount, beams), self.match_params,
                climb_steps(cfg, n_beams, cfg.proposal == "gaussian"),
            )  # fmt: skip
        else:  # nothing to match against: odometry only, weights unchanged
            poses, dlogw = predicted, np.zeros(n)
        poses[:, 2] = wrap_angle(poses[:, 2])
        self.poses = poses
        self.logw += dlogw
        self.path_score += dlogw
        self.logw -= self.logw.max()
        w = np.exp(self.logw)
        w /= w.sum()
        parents = np.arange(n)
        if 1.0 / float(np.sum(w * w)) < cfg.resample_threshold * n:
            parents = self._low_variance(w)
            self.pool.resample(parents)
            self.poses = self.poses[parents]
            self.path_score = self.path_score[parents]
            self.logw = np.zeros(n)
            self.resamples += 1
        self.hist_poses.append(poses.copy())
        self.hist_parent.append(parents)

    def _travelled(self, delta: np.ndarray) -> bool:
        """Was this update due to travel rather than rotation (by the share of each threshold)?"""
        cfg = self.cfg
        trans = math.hypot(delta[0], delta[1]) / max(cfg.linear_update_m, 1e-9)
        return trans >= abs(delta[2]) / max(cfg.angular_update_rad, 1e-9)

    def _low_variance(self, w: np.ndarray) -> np.ndarray:
        u = (self.rng.random() + np.arange(self.n)) / self.n
        idx = np.searchsorted(np.cumsum(w), u)
        return np.minimum(idx, self.n - 1).astype(np.int64)

    def _integrate(self, beams: Beams, poses: np.ndarray) -> None:
        if len(beams.map_x) == 0:
            return
        c, s = np.cos(poses[:, 2:3]), np.sin(poses[:, 2:3])
        lx = poses[:, 0:1] + c * self.mount[0] - s * self.mount[1]
        ly = poses[:, 1:2] + s * self.mount[0] + c * self.mount[1]
        la = poses[:, 2:3] + self.mount[2]
        ex = lx + np.cos(la) * beams.map_x[None, :] - np.sin(la) * beams.map_y[None, :]
        ey = ly + np.sin(la) * beams.map_x[None, :] + np.cos(la) * beams.map_y[None, :]
        xs = np.concatenate([ex, lx], axis=1)
        ys = np.concatenate([ey, ly], axis=1)
        p = self.pool
        # a few particles at a time: the free tiles reserved ahead stay a small multiple of one
        # scan's footprint, however many particles there are
        for a in range(0, len(poses), INTEGRATE_CHUNK):
            b = a + INTEGRATE_CHUNK
            p.reserve(p.bound_tiles(xs[a:b], ys[a:b], np.arange(a, min(b, len(poses)))))
            integrate(p.writer(slice(a, b)), scan_rays(poses[a:b], self.mount, beams))
        self.map_version += 1

    def relocalise(self, pose: Pose2D, odom_pose: Pose2D) -> None:
        """Every particle takes the best one's map and `pose`, as at odometry `odom_pose` (a
        pose found by re-localisation: the next scan is matched from there)."""
        parents = np.full(self.n, self.best, dtype=np.int64)
        self.pool.resample(parents)
        self.poses = np.tile(np.array([pose.x_m, pose.y_m, pose.yaw_rad]), (self.n, 1))
        self.logw = np.zeros(self.n)
        self.path_score = np.zeros(self.n)
        self.hist_poses.append(self.poses.copy())
        self.hist_parent.append(parents)
        self.last_odom = odom_pose
        self.map_version += 1

    def trajectory(self) -> np.ndarray:
        """The best particle's pose at every processed scan, shape (steps + 1, 3); row 0 = start."""
        j = self.best
        out = np.zeros((len(self.hist_poses) + 1, 3))
        out[0] = self._start
        for k in range(len(self.hist_poses) - 1, -1, -1):
            i = int(self.hist_parent[k][j])
            out[k + 1] = self.hist_poses[k][i]
            j = i
        return out

    def grid(self) -> OccupancyGrid:
        """The best particle's map (cached until the map changes)."""
        if self._grid is None or self._grid_version != self.map_version:
            p = self.pool
            data, tx0, ty0 = render(p.tables[self.best], p.cells, p.tile, self.cfg.occ_threshold)
            span = p.tile * p.res
            self._grid = OccupancyGrid(
                p.res, p.origin_m + tx0 * span, p.origin_m + ty0 * span, data
            )
            self._grid_version = self.map_version
        return self._grid
