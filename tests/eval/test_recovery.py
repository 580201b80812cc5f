"""Recovery after faults: delays measured from each isolated fault's end."""

from __future__ import annotations

import numpy as np
import pytest

from mazebot.eval.recovery import recovery_delays

T = np.round(np.arange(0.0, 60.0, 0.1), 1)


def still_between(a: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    v = np.where((a <= T) & (b > T), 0.0, 0.1)
    return v, np.zeros_like(v)


def test_the_delay_is_from_the_fault_end_to_the_first_moving_tick() -> None:
    v, w = still_between(10.0, 14.0)
    sched = [{"kind": "dropout", "start_s": 10.0, "duration_s": 2.0}]
    assert recovery_delays(sched, T, v, w, 60.0) == [pytest.approx(2.0)]


def test_turning_in_place_counts_as_moving() -> None:
    v, _ = still_between(10.0, 30.0)
    w = np.where(T >= 12.5, 0.5, 0.0)
    sched = [{"kind": "kidnap", "start_s": 11.0, "duration_s": 0.0}]
    assert recovery_delays(sched, T, v, w, 60.0) == [pytest.approx(1.5)]


def test_overlapping_faults_the_veer_and_the_run_end_are_not_judged() -> None:
    v, w = still_between(0.0, 60.0)
    sched = [
        {"kind": "veer", "start_s": 0.0, "duration_s": 60.0},
        {"kind": "lag", "start_s": 10.0, "duration_s": 3.0},
        {"kind": "ghost", "start_s": 14.0, "duration_s": 1.0},  # within 5 s of the lag's end
        {"kind": "dropout", "start_s": 57.0, "duration_s": 1.0},  # too near the end
        {"kind": "stuck_bumper", "start_s": 30.0, "duration_s": 2.0},
    ]
    # the ghost (lag not judged: the ghost starts within 5 s of its end) and the bumper; the
    # base never moves again, so each delay runs to the end of the run
    assert recovery_delays(sched, T, v, w, 60.0) == [pytest.approx(45.0), pytest.approx(28.0)]
