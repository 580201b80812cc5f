"""`mazebot.heap.settle`: the set-up's garbage collected, the survivors out of later scans."""

from __future__ import annotations

import gc
import weakref

from mazebot import heap


class _Node:
    def __init__(self) -> None:
        self.other: _Node | None = None


def test_settle_collects_the_set_ups_cycles_and_freezes_the_survivors() -> None:
    a, b = _Node(), _Node()
    a.other, b.other = b, a  # a cycle only the cycle collector frees
    gone = weakref.ref(a)
    kept = _Node()
    del a, b
    try:
        heap.settle()
        assert gone() is None  # collected before the freeze
        assert gc.get_freeze_count() > 0
        assert not any(o is kept for o in gc.get_objects())  # frozen: out of every generation
    finally:
        gc.unfreeze()
    assert any(o is kept for o in gc.get_objects())
