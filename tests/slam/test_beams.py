from __future__ import annotations

import numpy as np

from mazebot.msgs import LaserScan
from mazebot.slam.beams import prepare
from mazebot.slam.config import FilterConfig


def _scan(ranges: list[float], rmax: float = 10.0) -> LaserScan:
    r = np.array(ranges, dtype=np.float32)
    return LaserScan(0.0, 0.0, 0.0, 0.0, 0.45, rmax, r)  # all beams along +x


def test_beam_classes() -> None:
    cfg = FilterConfig(usable_range_m=5.0, resolution_m=0.05)
    b = prepare(_scan([1.0, np.nan, np.inf, -np.inf, 0.2, 7.0, 10.0, 4.0]), cfg)
    # hits: 1.0 and 4.0; free-only up to 5 m: inf, 7.0 (beyond usable), 10.0 (= range_max)
    assert sorted(np.round(b.map_x[b.map_hit], 3)) == [1.0, 4.0]
    assert list(np.round(b.map_x[~b.map_hit], 3)) == [5.0, 5.0, 5.0]
    assert sorted(np.round(b.match_x, 3)) == [1.0, 4.0]
    assert np.allclose(b.match_x - b.free_x, 0.05 * 1.4142)


def test_nan_beams_can_clear_free_space() -> None:
    cfg = FilterConfig(usable_range_m=5.0, nan_beams="free")
    b = prepare(_scan([np.nan, np.nan]), cfg)
    assert b.n_hits == 0 and len(b.map_x) == 2 and np.allclose(b.map_x, 5.0)


def test_all_nan_scan_gives_no_beams() -> None:
    b = prepare(_scan([np.nan] * 640), FilterConfig())
    assert len(b.map_x) == 0 and len(b.match_x) == 0


def test_subsampling_keeps_at_most_the_configured_beams() -> None:
    cfg = FilterConfig(match_beams=20, map_beams=100)
    b = prepare(_scan([2.0] * 640), cfg)
    assert len(b.match_x) == 20 and len(b.map_x) == 100
