"""The pose graph: chain + closures, and a deliberately wrong closure against the robust loss."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.slam.posegraph import PoseGraph


def _square(n_side: int = 10, step_m: float = 0.5) -> np.ndarray:
    """True poses around a square, back to the start (4 · n_side + 1 poses)."""
    out = [np.zeros(3)]
    for side in range(4):
        for k in range(n_side):
            p = out[-1].copy()
            p[0] += step_m * math.cos(p[2])
            p[1] += step_m * math.sin(p[2])
            if k == n_side - 1:
                p[2] = (p[2] + math.pi / 2 + math.pi) % (2 * math.pi) - math.pi
            out.append(p)
        del side
    return np.array(out)


def _rel(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return np.array(
        [c * dx + s * dy, -s * dx + c * dy, (b[2] - a[2] + math.pi) % (2 * math.pi) - math.pi]
    )


def _graph(truth: np.ndarray, loss: str, reject_chi2: float = 16.0) -> PoseGraph:
    """Chain edges with a heading bias (drift) and one correct closure end → start."""
    g = PoseGraph((0.04, 0.04, 0.012), (0.05, 0.05, 0.01), loss, 1.0, reject_chi2)
    g.add_node(truth[0])
    for i in range(1, len(truth)):
        m = _rel(truth[i - 1], truth[i])
        m[2] += 0.01  # drift: 0.01 rad per edge
        g.add_node(g.predict(m), m)
    g.add_closure(0, len(truth) - 1, _rel(truth[0], truth[-1]), 0.9)
    g.add_closure(5, len(truth) - 6, _rel(truth[5], truth[-6]), 0.9)
    g.update(full=True)
    return g


def _ate(est: np.ndarray, truth: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum((est[:, :2] - truth[:, :2]) ** 2, axis=1))))


def test_closures_remove_the_drift() -> None:
    truth = _square()
    g = _graph(truth, "cauchy")
    open_loop = np.array([g.estimate(k) for k in range(g.n)])
    est, kept = g.finish()
    assert kept.all()
    assert _ate(est, truth) < 0.1 < _ate(open_loop, truth)


@pytest.mark.parametrize("loss", ["cauchy", "huber"])
def test_a_wrong_closure_is_rejected_by_the_robust_loss(loss: str) -> None:
    """A closure 3 m and 60° off ties the middle of one side to the middle of the opposite one:
    with a robust loss the map stays as good as without it and the closure is dropped; with a
    plain quadratic loss the same closure bends the map by metres."""
    truth = _square()
    good = _graph(truth, loss).finish()[0]
    wrong = _rel(truth[5], truth[25]) + np.array([3.0, 0.0, math.radians(60)])
    robust = _graph(truth, loss)
    robust.add_closure(5, 25, wrong, 0.9)
    est, kept = robust.finish()
    assert _ate(est, truth) < _ate(good, truth) + 0.05
    assert kept.tolist() == [True, True, False]
    plain = _graph(truth, "none", 1e9)
    plain.add_closure(5, 25, wrong, 0.9)
    assert _ate(plain.finish()[0], truth) > 0.5
