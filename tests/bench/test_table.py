from __future__ import annotations

import math
import random
from typing import Any

from mazebot.bench.table import csv_table, markdown_table, quantile, summarize, worst_rows


def _row(i: int, strategy: str = "wall", cls: str = "random", **kw: Any) -> dict[str, Any]:
    base = {"key": f"k{i:03d}|{strategy}", "status": "ok", "world_class": cls,
            "strategy": strategy, "mapper": "odom", "coverage": 0.5 + i / 100,
            "t95_s": None if i % 2 else 100.0 + i, "collisions": i % 3, "violations": 0,
            "max_penetration_m": 0.0, "longest_stuck_s": 1.0, "stuck_s": 0.0, "wall_s": 1.0}  # fmt: skip
    return base | kw


def test_quantile_interpolates_and_keeps_infinity() -> None:
    assert quantile([1, 2, 3, 4], 0.5) == 2.5
    assert quantile([1, 2, 3, 4, 5], 0.1) == 1.4
    assert quantile([1, math.inf], 0.5) == math.inf
    assert quantile([math.inf, math.inf], 0.5) == math.inf
    assert math.isnan(quantile([], 0.5))


def test_t95_median_is_unreached_when_fewer_than_half_reach() -> None:
    rows = [_row(i) for i in range(5)]  # t95 reached by i = 0, 2, 4
    g = summarize(rows)
    assert g["t95_reached"] == 3 and g["t95_median_s"] == 104.0 and g["t95_max_s"] == math.inf
    g = summarize([_row(i) for i in (1, 2, 3)])
    assert g["t95_median_s"] == math.inf
    assert "| — / — / — (1) |" in markdown_table([_row(i) for i in (1, 2, 3)])


def test_table_does_not_depend_on_row_order_nor_wall_time() -> None:
    rows = [_row(i, s, c) for i in range(6) for s in ("wall", "wander") for c in ("random", "gz")]
    shuffled = rows[:]
    random.Random(3).shuffle(shuffled)
    slower = [r | {"wall_s": 9.0} for r in shuffled]
    assert markdown_table(rows) == markdown_table(slower)
    assert csv_table(rows) == csv_table(shuffled)
    lines = markdown_table(rows).splitlines()
    assert len(lines) == 2 + 2 * 2 + 2  # two classes and 'all', per strategy
    assert lines[-1].startswith("| all | wander | odom | 12 |")


def test_failed_runs_are_counted_not_measured() -> None:
    rows = [_row(1), _row(2, status="failed", coverage=None)]
    g = summarize(rows)
    assert g["runs"] == 2 and g["failed"] == 1 and g["coverage_median"] == 0.51


def test_bound_column_appears_with_the_bound() -> None:
    rows = [_row(0, bound_t95_s=50.0), _row(2, bound_t95_s=51.0)]
    g = summarize(rows)
    assert g["t95_over_bound_median"] == (100 / 50 + 102 / 51) / 2
    assert "t95 / bound" in markdown_table(rows)
    assert "t95 / bound" not in markdown_table([_row(0)])


def test_worst_rows_lowest_coverage_first() -> None:
    rows = [_row(i) for i in (5, 1, 3)] + [_row(0, status="failed")]
    assert [r["key"] for r in worst_rows(rows, 2)] == ["k001|wall", "k003|wall"]
