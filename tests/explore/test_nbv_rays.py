"""The gain rays: walls stop them, the minimum range and given-up sides count nothing, every
cell counts once per start cell, and many start cells in one call count as each alone."""

from __future__ import annotations

import numpy as np

from mazebot.explore.nbv_looks import SECTORS
from mazebot.explore.nbv_rays import ray_cast, view_gains
from mazebot.msgs import Pose2D

FREE, OCC, UNK = 0, 1, 2
RAYS, N_STEPS, STEP = 72, 80, 0.5  # 40 cells of reach


def _corridor() -> np.ndarray:
    """A 21-row band, free on the left, unknown from column 20 on, start at (10, 5)."""
    state = np.full((21, 60), FREE, dtype=np.int8)
    state[:, 20:] = UNK
    return state


def ray_gains(*args: object) -> np.ndarray:
    return ray_cast(*args)[0]


def ray_cells(*args: object) -> np.ndarray:
    return ray_cast(*args)[1]


def _no_dud(state: np.ndarray) -> np.ndarray:
    return np.zeros(state.shape, dtype=np.int64)


def test_a_wall_stops_the_rays_behind_it() -> None:
    open_ = _corridor()
    walled = open_.copy()
    walled[:, 15] = OCC
    assert ray_gains(open_, _no_dud(open_), 10, 5, RAYS, N_STEPS, 0, STEP).sum() > 100
    assert ray_gains(walled, _no_dud(walled), 10, 5, RAYS, N_STEPS, 0, STEP).sum() == 0


def test_a_diagonal_wall_drawn_corner_to_corner_stops_the_rays() -> None:
    state = np.full((41, 41), FREE, dtype=np.int8)
    r, c = np.indices(state.shape)
    state[r + c > 31] = UNK  # unknown only beyond the diagonal
    state[r + c == 31] = OCC  # cells that touch only at their corners (the 45° ray steps
    assert ray_gains(state, _no_dud(state), 5, 5, RAYS, N_STEPS, 0, STEP).sum() == 0


def test_cells_nearer_than_the_minimum_range_count_nothing() -> None:
    state = _corridor()
    near = ray_cells(state, _no_dud(state), 10, 5, RAYS, N_STEPS, 0, STEP)
    far = ray_cells(state, _no_dud(state), 10, 5, RAYS, N_STEPS, 40, STEP)  # 20 cells
    rr, cc = np.nonzero(far)
    assert np.all(np.hypot(rr - 10, cc - 5) >= 19.5)
    assert near.sum() > far.sum() > 0


def test_each_cell_counts_once_and_the_mask_matches_the_gains() -> None:
    state = _corridor()
    gains = ray_gains(state, _no_dud(state), 10, 5, RAYS, N_STEPS, 0, STEP)
    cells = ray_cells(state, _no_dud(state), 10, 5, RAYS, N_STEPS, 0, STEP)
    assert gains.sum() == cells.sum()
    assert np.all(state[cells] == UNK)


def test_a_side_given_up_counts_nothing_from_that_side_only() -> None:
    state = _corridor()
    dud = np.full(state.shape, (1 << SECTORS) - 1 - 1, dtype=np.int64)  # every sector but 0
    from_west = ray_gains(state, dud, 10, 5, RAYS, N_STEPS, 0, STEP)
    assert from_west.sum() > 0
    k = np.flatnonzero(from_west)
    assert np.all(k < RAYS // SECTORS + 1)  # only the rays of sector 0 (east-pointing) count


def test_many_candidates_in_one_call_count_as_each_alone() -> None:
    state = _corridor()
    state[3, 25] = OCC
    cand = np.array([[10, 5], [10, 6], [4, 12], [10, 5], [17, 18]], dtype=np.int64)
    dud = _no_dud(state)
    together = view_gains(state, dud, cand, RAYS, N_STEPS, 4, STEP)
    alone = [ray_gains(state, dud, int(r), int(c), RAYS, N_STEPS, 4, STEP).sum() for r, c in cand]
    np.testing.assert_array_equal(together, alone)
    assert together[0] == together[3] > 0  # the same cell twice: the same gain, not less


def test_making_the_strategy_compiles_every_planning_kernel_a_run_calls() -> None:
    """No step of a run compiles: a run adds no signature to the kernels made ahead."""
    from mazebot.config import MazebotConfig
    from mazebot.explore import nbv_rays, nbv_tour
    from mazebot.plugins import make_strategy
    from mazebot.runner import RunSpec, run_episode
    from mazebot.world.model import Box, World

    make_strategy("nbv", MazebotConfig(), np.random.default_rng(0))
    kernels = (nbv_rays.view_gains, nbv_rays.ray_cast)
    kernels += (nbv_tour.best_path_by_first,)
    before = [list(k.signatures) for k in kernels]
    assert all(before)
    world = World(3.0, 3.0, (Box(1.5, 1.5, 1.2, 0.3, 0.0),), Pose2D(0.5, 0.5, 0.0), "small")
    run_episode(RunSpec(world, strategy="nbv", mapper="truth", seed=1, time_s=40))
    assert [list(k.signatures) for k in kernels] == before
