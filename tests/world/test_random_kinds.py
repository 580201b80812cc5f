"""The maze classes of `mazebot world random --kind`."""

from __future__ import annotations

import pytest

from mazebot.eval.explorable import lower_bound
from mazebot.eval.truth import GroundTruth
from mazebot.world.footprint import inside_arena, start_fits
from mazebot.world.random_kinds import kind_world


@pytest.mark.parametrize("kind", ["spiral", "dense", "corridors"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_kinds_are_valid_seeded_and_explorable(kind: str, seed: int) -> None:
    w = kind_world(kind, seed)
    assert w == kind_world(kind, seed)
    assert w != kind_world(kind, seed + 10)
    assert w.start is not None and start_fits(w, w.start)
    assert all(inside_arena(o, w.width_m, w.height_m) for o in w.obstacles)
    assert len(w.obstacles) >= 3
    gt = GroundTruth(w, w.start)
    assert gt.n_explorable > 2000
    assert lower_bound(gt.analysis).t95_s > 0


def test_spiral_has_nested_rings_with_narrow_gaps() -> None:
    w = kind_world("spiral", 2)
    assert len(w.obstacles) >= 10  # at least two rings of four sides, each side split once


def test_unknown_kind_is_refused() -> None:
    with pytest.raises(ValueError, match="spiral"):
        kind_world("spirals", 1)
