"""`kernels_cold` reads numba's real cache index: cold before the first call, warm after."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

import pytest

from mazebot.cli import kernels


def test_cold_until_the_kernel_compiled_once(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "tiny_kernel.py").write_text(
        "import numba\n\n@numba.njit(cache=True)\ndef plus_one(x):\n    return x + 1\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    mod = importlib.import_module("tiny_kernel")
    try:
        monkeypatch.setattr(kernels, "_representatives", lambda: [mod.plus_one])
        assert kernels.kernels_cold()
        assert mod.plus_one(1) == 2  # compiles and writes the cache beside the source
        assert list((tmp_path / "__pycache__").glob("tiny_kernel.plus_one-*.nbi"))
        assert not kernels.kernels_cold()
    finally:
        sys.modules.pop("tiny_kernel", None)


def test_an_unreadable_cache_counts_as_warm(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(kernels, "_representatives", lambda: [object()])  # no numba internals
    assert not kernels.kernels_cold()


def test_the_real_kernels_have_a_cache() -> None:
    for k in kernels._representatives():
        assert k._cache._cache_file._index_path.endswith(".nbi")
