"""The bump layer of the one obstacle memory: where a bumper closed, for the governor and the
strategies alike.

Each contact point is kept once, in both frames it is asked for:

- the **odometry frame** (`array`): the governor blocks on it and `wander` turns away from it;
  odometry is the frame that moves only with the wheels, so seconds-old contacts stay beside
  the robot where it felt them whatever the mapper does;
- the **map frame** at the moment of contact (`map_array`): the planning strategies (`nbv`,
  `explore_lite`, `wall`) plan round it on the map. The map pose of that tick is the mapper's
  best knowledge of where the contact lies in the map; transforming odometry copies by a later
  map←odom correction would move an old contact with all the odometry drift since, and a
  kidnapped robot's contacts (re-localised in the same map) with the robot. A new map (the old
  one lost) makes every map copy meaningless: `new_map` drops them (the odometry copies stay).

Each point also says whom it is for (`kind`, a bit mask): `PRESSED`, a bumper really closed
(the governor's), and `SHOWN`, a press the strategy was shown (the Brain hides a bumper judged
stuck, `mazebot.safety_faults`, and shows a press where the governor's ``blocked`` rule stopped
short of a contact, `mazebot.safety`). A plain press is both.

The bumper geometry is here once (`BUMPER_SPANS_RAD`, `contact_points`). Retention: the newest
`max_points` of each kind, none older than `horizon_s`; a contact a later scan sees through by
more than `SEEN_THROUGH_M` (a stuck bumper's phantom) is forgotten by the governor and
flagged for the strategies. The per-strategy parameters (max age, max points, whether a point
seen through still counts, what a strategy chose to forget) are query parameters
(`mazebot.explore.bumps.BumpView`). Pure: no I/O, no clock.
"""

from __future__ import annotations

import math

import numpy as np

from mazebot.msgs import LaserScan, Pose2D, wrap_angle

# contact angle from the heading covered by each bumper (gazebo_ros_kobuki):
# LEFT (30°, 90°], CENTER [−30°, 30°], RIGHT [−90°, −30°); nothing behind
BUMPER_SPANS_RAD = (
    (math.radians(30.0), math.radians(90.0)),
    (math.radians(-30.0), math.radians(30.0)),
    (math.radians(-90.0), math.radians(-30.0)),
)
CONTACT_SAMPLES = 3  # contact points per pressed bumper, spread over its span
CONTACT_OUT_M = 0.02  # contact points this far outside the robot's edge
SEEN_THROUGH_M = 0.3  # a return this far beyond a contact point: nothing is there
PRESSED = 1  # a bumper closed (the governor's contacts)
SHOWN = 2  # the strategy was shown the press (the strategies' contacts)
SEEN_THROUGH = 4  # a flag: a later scan saw past the point (kept only for who asks for it)
TOUCHED = 8  # a flag: a bumper really closed there (kept when retention drops PRESSED)
_KINDS = PRESSED | SHOWN

Bumpers = tuple[bool, bool, bool]


def contact_points(pose: Pose2D, bumpers: Bumpers, radius_m: float) -> list[tuple[float, float]]:
    """Where a pressed bumper may have touched something, in the pose's frame: for each pressed
    bumper, `CONTACT_SAMPLES` points over the middle of its span (the contact is somewhere on
    it), `CONTACT_OUT_M` outside the edge."""
    r = radius_m + CONTACT_OUT_M
    out: list[tuple[float, float]] = []
    for pressed, (lo, hi) in zip(bumpers, BUMPER_SPANS_RAD, strict=True):
        if not pressed:
            continue
        step = (hi - lo) / CONTACT_SAMPLES
        for k in range(CONTACT_SAMPLES):
            a = pose.yaw_rad + lo + (k + 0.5) * step
            out.append((pose.x_m + r * math.cos(a), pose.y_m + r * math.sin(a)))
    return out


class ContactLayer:
    """Contact points, each in the odometry and the map frame, with when and for whom."""

    def __init__(self, radius_m: float, horizon_s: float = math.inf, max_points: int = 200):
        self.radius_m = radius_m
        self.horizon_s = horizon_s
        self.max_points = max_points
        self.reset()

    def reset(self) -> None:
        self._xy = np.zeros((0, 2))  # odometry frame
        self._mxy = np.zeros((0, 2))  # map frame, at the tick of contact
        self._t = np.zeros(0)
        self._kind = np.zeros(0, dtype=np.uint8)
        self._cache: dict[tuple[int, bool], tuple[np.ndarray, ...]] = {}
        self.version = 0  # stepped on every change (callers may cache what they derive)
        self._folded_t_s = -math.inf

    def __len__(self) -> int:
        return len(self._t)

    def _changed(self) -> None:
        self._cache = {}
        self.version += 1

    def observe(
        self,
        odom_pose: Pose2D,
        map_pose: Pose2D,
        pressed: Bumpers,
        shown: Bumpers,
        scan: LaserScan | None,
        scan_is_new: bool,
        t_s: float,
    ) -> None:
        """Fold in one tick, once (a second call for the same `t_s` does nothing): with no
        bumper pressed, forget what a new scan sees through; then a contact where a bumper is
        pressed or shown pressed."""
        if t_s == self._folded_t_s:
            return
        self._folded_t_s = t_s
        if not any(pressed) and scan is not None and scan_is_new:
            self.forget_seen_through(scan, odom_pose)
        if any(pressed) or any(shown):
            self.add(odom_pose, pressed, t_s, map_pose, shown)

    def add(
        self,
        pose: Pose2D,
        bumpers: Bumpers,
        t_s: float,
        map_pose: Pose2D | None = None,
        shown: Bumpers | None = None,
    ) -> None:
        """Remember where the bumpers touched (`contact_points`; `pose` in the odometry frame,
        `map_pose` the same instant in the map frame, default the same), `bumpers` pressed and
        `shown` to the strategy (default: as pressed); forget what retention says."""
        if not all(math.isfinite(v) for v in (pose.x_m, pose.y_m, pose.yaw_rad)):
            return  # a broken odometry reading places nothing
        mp = pose if map_pose is None else map_pose
        sh = bumpers if shown is None else shown
        both = tuple(a or b for a, b in zip(bumpers, sh, strict=True))
        xy, mxy, kind = [], [], []
        for k in range(3):
            if not both[k]:
                continue
            one = tuple(i == k for i in range(3))
            xy += contact_points(pose, one, self.radius_m)  # type: ignore[arg-type]
            mxy += contact_points(mp, one, self.radius_m)  # type: ignore[arg-type]
            kind += [(PRESSED | TOUCHED) * bumpers[k] | SHOWN * sh[k]] * CONTACT_SAMPLES
        self._xy = np.concatenate([self._xy, np.asarray(xy, dtype=np.float64).reshape(-1, 2)])
        self._mxy = np.concatenate([self._mxy, np.asarray(mxy, dtype=np.float64).reshape(-1, 2)])
        self._t = np.concatenate([self._t, np.full(len(xy), t_s)])
        self._kind = np.concatenate([self._kind, np.asarray(kind, dtype=np.uint8)])
        young = t_s - self._t < self.horizon_s
        for bit in (PRESSED, SHOWN):  # a row past one kind's retention is left to the other's
            idx = np.flatnonzero(self._kind & bit)
            over = idx[: max(len(idx) - self.max_points, 0)]
            old = np.concatenate([over, idx[~young[idx]]]).astype(np.int64)
            self._kind[old] &= np.uint8(~bit & 0xFF)
        self._select((self._kind & _KINDS) > 0)

    def _select(self, keep: np.ndarray) -> None:
        self._xy, self._mxy, self._t = self._xy[keep], self._mxy[keep], self._t[keep]
        self._kind = self._kind[keep]
        self._changed()

    def _of(self, kind: int, seen_through: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        key = (kind, seen_through)
        if key not in self._cache:
            m = (self._kind & kind) > 0
            if not seen_through:
                m &= (self._kind & SEEN_THROUGH) == 0
            self._cache[key] = (self._xy[m], self._mxy[m], self._t[m], self._kind[m])
        return self._cache[key]

    def points(self, kind: int = PRESSED) -> tuple[tuple[float, float], ...]:
        """The contact points of `kind` (x, y; odometry frame), oldest first."""
        return tuple((float(x), float(y)) for x, y in self.array(kind))

    def array(self, kind: int = PRESSED, seen_through: bool = False) -> np.ndarray:
        """The contact points of `kind`, odometry frame, shape (n, 2), oldest first (do not
        modify: it is kept); those a scan saw through only with `seen_through`."""
        return self._of(kind, seen_through)[0]

    def map_array(self, kind: int = SHOWN, seen_through: bool = False) -> np.ndarray:
        """As `array`, in the map frame of the tick of contact."""
        return self._of(kind, seen_through)[1]

    def times(self, kind: int = PRESSED, seen_through: bool = False) -> np.ndarray:
        """When each contact point of `kind` was remembered, s (as `array`'s rows)."""
        return self._of(kind, seen_through)[2]

    def touched(self, kind: int = SHOWN, seen_through: bool = False) -> np.ndarray:
        """Whether a bumper really closed at each contact point of `kind` (as `array`'s rows):
        False for a press only shown to the strategy (the governor's `blocked` rule stopped
        the robot short of it)."""
        return (self._of(kind, seen_through)[3] & TOUCHED) > 0

    def new_map(self) -> None:
        """The map was replaced: the map-frame copies are meaningless. The strategies' points
        are forgotten; the governor's stay (odometry frame)."""
        self._kind = self._kind & np.uint8(~SHOWN & 0xFF)
        self._select((self._kind & _KINDS) > 0)

    def forget_seen_through(self, scan: LaserScan, pose: Pose2D) -> None:
        """Forget contact points the scan (taken at `pose`, odometry frame) sees past by more
        than `SEEN_THROUGH_M` (a stuck bumper's phantom contacts: nothing is there): the
        governor's at once, the strategies' are flagged `SEEN_THROUGH` (a strategy's view
        says whether it still counts them: `nbv` and `wall` do, as their own lists did)."""
        if not len(self._t):
            return
        b = self._xy
        dx, dy = b[:, 0] - pose.x_m, b[:, 1] - pose.y_m
        d = np.hypot(dx, dy)
        rel = wrap_angle(np.arctan2(dy, dx) - pose.yaw_rad)
        i = np.round((rel - scan.angle_min) / scan.angle_increment)
        inside = (i >= 0) & (i < len(scan.ranges))
        r = np.full(len(b), np.nan)
        r[inside] = np.asarray(scan.ranges)[i[inside].astype(np.int64)]
        past = np.isfinite(r) & (r > d + SEEN_THROUGH_M)
        if past.any():
            self._kind[past] = (self._kind[past] & np.uint8(SHOWN)) | np.uint8(SEEN_THROUGH)
            self._select((self._kind & _KINDS) > 0)
