"""The gym's rgb_array picture against the real dashboard's map view (headless Chromium).

A short `wander` run streams to the live dashboard; the environment replays the same episode
(its episode seed is the run's seed, so the same maze, start and noise; the run's commands are
sent with the governor off, so every tick is the run's) and renders the state of the run's last
frame. The page's map canvas and the picture must be the same image up to the canvas's
anti-aliasing on line and circle edges.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from scipy import ndimage
from test_dashboard_browser import ARTIFACTS, browser_page  # noqa: F401  (the Chromium page)

import mazebot.gym  # noqa: F401
from mazebot.monitor.live import LiveServer
from mazebot.runner import TRAJECTORY_COLUMNS, RunSpec, run_episode

pytestmark = pytest.mark.timeout(180)
CANVAS_PIXELS = """() => {
  const c = document.getElementById("map");
  return Array.from(c.getContext("2d").getImageData(0, 0, c.width, c.height).data);
}"""


def test_render_matches_the_dashboards_map_canvas(browser_page: Any, tmp_path: Path) -> None:  # noqa: F811
    env = gym.make("mazebot/Explore-v0", governor=False, render_mode="rgb_array").unwrapped
    _, info = env.reset(seed=5)
    spec = RunSpec(env.world, strategy="wander", mapper="odom", seed=info["episode_seed"],
                   time_s=20.0)  # fmt: skip
    live = LiveServer("127.0.0.1", 0, keep_open=True).start()
    try:
        result = run_episode(spec, sinks=[live])
        live.close()  # flush the last frame and its map
        cols = [TRAJECTORY_COLUMNS.index(c) for c in ("cmd_v_mps", "cmd_w_radps")]
        for v, w in result.trajectory[:-1, cols]:  # up to the last frame's tick
            env.step(np.array([v, w], dtype=np.float64))
        assert env.pose.x_m == pytest.approx(result.trajectory[-1, 7], abs=1e-9)
        page = browser_page
        page.goto(live.url)
        page.wait_for_function(
            "() => window.__mazebot.frames > 0 && window.__mazebot.mapDrawnVersion !== null",
            timeout=20000,
        )
        page.wait_for_timeout(500)  # the map's inflate and the next animation frame
        size = page.evaluate("() => document.getElementById('map').width")
        shown = np.array(page.evaluate(CANVAS_PIXELS), dtype=np.int16).reshape(size, size, 4)
    finally:
        live.stop()
    env.opts = env.opts.model_copy(update={"render_size_px": size})
    ours = env.render().astype(np.int16)
    diff = np.abs(shown[..., :3] - ours).max(axis=2)
    from PIL import Image

    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    Image.fromarray(shown[..., :3].astype(np.uint8)).save(ARTIFACTS / "gym-render-dashboard.png")
    Image.fromarray(ours.astype(np.uint8)).save(ARTIFACTS / "gym-render-gym.png")
    Image.fromarray(((diff > 24) * 255).astype(np.uint8)).save(ARTIFACTS / "gym-render-diff.png")
    close = float(np.mean(diff <= 24))
    assert close >= 0.97, f"only {close:.3f} of the pixels agree"
    # the map's cells: wherever the picture shows a map grey with 2 px of the same grey around
    # it (clear of the anti-aliased overlays), the page shows exactly that grey
    for grey in (242, 107, 17):
        inner = ndimage.binary_erosion(np.all(ours == grey, axis=2), np.ones((5, 5)))
        same = np.all(shown[..., :3] == grey, axis=2)[inner]
        assert inner.sum() > 500 and same.mean() >= 0.99, (grey, inner.sum(), same.mean())
