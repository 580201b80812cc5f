"""The correlative search's runner-up: left-out squares, ambiguous and distinct matches."""

from __future__ import annotations

import numpy as np

from mazebot.slam.correlative import likelihood_field, precompute, runner_up, search

RES = 0.05


def _search(occ: np.ndarray, qx: np.ndarray, qy: np.ndarray, start: np.ndarray, least=0.5):
    stack = precompute(likelihood_field(occ, RES, 0.08), 5)
    pose, score = search(stack, 0.0, 0.0, RES, start, qx, qy, 30, 0.1, 0.01, least)
    return stack, pose, score


def test_the_left_out_square_is_never_returned() -> None:
    rng = np.random.default_rng(4)
    occ = rng.random((120, 120)) < 0.03
    qx, qy = rng.uniform(0.5, 4.0, 60), rng.uniform(0.5, 4.0, 60)
    start = np.array([0.5, 0.5, 0.0])
    stack, best, score = _search(occ, qx, qy, start, 0.0)
    u, v = (best[:2] - start[:2]) / RES
    for ex in (0, 3, 8):
        pose, sc = search(
            stack, 0.0, 0.0, RES, start, qx, qy, 30, 0.1, 0.01, 0.0, round(u), round(v), ex
        )
        assert sc >= 0 and sc <= score
        assert np.abs(pose[:2] - best[:2]).max() > ex * RES - 1e-9


def test_a_corridor_is_ambiguous_along_it_and_a_room_is_not() -> None:
    # a corridor 1.5 m wide and 6 m long, seen over 2 m of its walls
    occ = np.zeros((60, 160), dtype=bool)
    occ[15, :] = occ[45, :] = True
    qx = np.tile(np.linspace(0.0, 2.0, 30), 2)
    qy = np.repeat([-0.75, 0.75], 30)
    start = np.array([3.0, 1.5, 0.0])
    stack, best, score = _search(occ, qx, qy, start)
    assert score > 0.9
    args = (stack, (0.0, 0.0), RES, start, qx, qy, 30, 0.1, 0.01, best, score, 0.9, 0.5)
    assert runner_up(*args) >= 0.9 * score
    # the same walls closed by a cross wall: only one place fits
    occ[15:46, 100] = True
    qx2 = np.concatenate([qx, np.full(20, 2.0)])
    qy2 = np.concatenate([qy, np.linspace(-0.7, 0.7, 20)])
    start2 = np.array([3.0, 1.5 + 0.02, 0.0])
    stack, best, score = _search(occ, qx2, qy2, start2)
    assert score > 0.9
    assert np.allclose(best[:2], [3.0, 1.5], atol=0.06)
    args = (stack, (0.0, 0.0), RES, start2, qx2, qy2, 30, 0.1, 0.01, best, score, 0.9, 0.5)
    assert runner_up(*args) == -1.0
