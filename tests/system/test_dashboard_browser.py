"""The dashboard in a real browser (Playwright driving Debian's headless Chromium).

Live: a simulated run goes (the real run loop, paced at 2× real time) while the page is
loaded; the timer must advance, the robot marker move, a bumper cell light when the robot
runs into a box, and the map canvas show free and occupied cells. Replay: the page
driven from a recording of the `grid` strategy, with its pause and seek controls and the
strategy's own view (the perception grid). Screenshots go to tests/artifacts/
(ignored by git).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from mazebot.monitor.live import LiveServer
from mazebot.monitor.replay import ReplayServer
from mazebot.monitor.server import BackgroundServer
from mazebot.record.telemetry import TelemetryRecorder
from mazebot.record.telemetry_reader import read_telemetry
from mazebot.runner import RunResult, RunSpec, run_episode
from mazebot.world.io import world_from_dict

pytestmark = pytest.mark.timeout(180)
CHROMIUM = "/usr/bin/chromium"
REPO = Path(__file__).resolve().parents[2]
ARTIFACTS = REPO / "tests" / "artifacts"

# A box 0.6 m ahead of the start: within the Kinect's blind range (< 0.45 m) on approach, so
# the wandering robot drives into it and a bumper fires about 9-10 s in.
BUMP_WORLD = {
    "version": 1,
    "name": "bump-test",
    "arena": {"width": 4.87, "height": 4.87},
    "obstacles": [
        {"type": "box", "x": 1.75, "y": 2.4, "length": 0.3, "width": 1.2, "yaw_deg": 0},
        {"type": "cylinder", "x": 3.6, "y": 1.0, "radius": 0.25},
    ],
    "start": {"x": 1.0, "y": 2.4, "yaw_deg": 0},
}

MAP_PIXELS = """() => {
  const c = document.getElementById("map");
  const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
  let free = 0, occ = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (d[i] === 242 && d[i + 1] === 242 && d[i + 2] === 242) free++;
    else if (d[i] === 17 && d[i + 1] === 17 && d[i + 2] === 17) occ++;
  }
  return {free, occ};
}"""

STRATEGY_SHADES = """() => {
  const c = document.getElementById("strategy-view");
  const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
  let unexplored = 0, visited = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (d[i] === 50 && d[i + 1] === 50 && d[i + 2] === 50) unexplored++;
    else if (d[i] >= 128 && d[i] === d[i + 1] && d[i] === d[i + 2]) visited++;
  }
  return {unexplored, visited};
}"""

WATCH_BUMPERS = """() => {
  window.__lit = {any: 0, left: 0, center: 0, right: 0};
  for (const k of ["any", "left", "center", "right"]) {
    const el = document.getElementById("b-" + k);
    new MutationObserver(() => { if (el.classList.contains("on")) window.__lit[k]++; })
      .observe(el, {attributes: true, attributeFilter: ["class"]});
  }
}"""


@pytest.fixture
def browser_page(tmp_path: Path) -> Iterator[Any]:
    if not Path(CHROMIUM).exists():
        pytest.fail(f"{CHROMIUM} is missing: apt-get install chromium (the CI script does)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(
            str(tmp_path / "chromium-profile"),
            executable_path=CHROMIUM,
            headless=True,
            args=["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking"],
            viewport={"width": 1280, "height": 980},
        )
        page = ctx.new_page()
        errors: list[str] = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.errors = errors  # type: ignore[attr-defined]
        yield page
        ctx.close()


def timer_s(page: Any) -> int:
    mm, ss = page.inner_text("#timer").split(":")
    return int(mm) * 60 + int(ss)


def save_shot(page: Any, name: str) -> Path:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    path = ARTIFACTS / name
    page.screenshot(path=str(path), full_page=False)
    return path


def test_live_page_follows_a_simulated_run(browser_page: Any, tmp_path: Path) -> None:
    page = browser_page
    from mazebot.config import MazebotConfig, with_overrides

    # the governor now stops the robot short of the box (it never drives into what it has
    # seen), so the bumper the page must light is a stuck one, 6-8 s in
    faults = tmp_path / "faults.yaml"
    faults.write_text(
        "version: 1\nfaults:\n  - {kind: stuck_bumper, at_s: 6, duration_s: 2, bumper: center}\n"
    )
    cfg = with_overrides(MazebotConfig(), {"faults.file": str(faults)})
    world = world_from_dict(BUMP_WORLD, "bump-test")
    spec = RunSpec(world, cfg, "wander", "odom", seed=1, time_s=20.0)
    live = LiveServer("127.0.0.1", 0).start()
    recorder = TelemetryRecorder(tmp_path / "run")
    result: list[RunResult] = []

    def go() -> None:
        result.append(run_episode(spec, sinks=[live, recorder], realtime=True, speed=2.0))

    run = threading.Thread(target=go, daemon=True)
    try:
        run.start()
        page.goto(live.url)
        page.evaluate(WATCH_BUMPERS)
        page.wait_for_function("() => window.__mazebot.frames > 5", timeout=15000)
        t1, m1 = timer_s(page), page.evaluate("() => window.__mazebot.robot")
        page.wait_for_function(f"() => window.__mazebot.t_s >= {t1 + 2.5}", timeout=15000)
        t2, m2 = timer_s(page), page.evaluate("() => window.__mazebot.robot")
        assert t2 >= t1 + 2  # the contest timer advances
        moved_px = abs(m2["px"] - m1["px"]) + abs(m2["py"] - m1["py"])
        moved_m = abs(m2["x"] - m1["x"]) + abs(m2["y"] - m1["y"])
        assert moved_m > 0.1 and moved_px > 5  # the robot marker moves on the canvas
        canvas = page.locator("#map")
        assert canvas.get_attribute("data-robot-px") is not None
        # the stuck bumper, 6 s in: the "any" cell and the centre one light
        page.wait_for_function("() => window.__lit.any > 0", timeout=30000)
        lit = page.evaluate("() => window.__lit")
        assert lit["center"] > 0 and lit["left"] == 0  # and the side that was pressed
        px = page.evaluate(MAP_PIXELS)
        assert px["free"] > 2000 and px["occ"] > 20  # the map is drawn
        assert page.evaluate("() => window.__mazebot.mapDrawnVersion") is not None
        assert page.inner_text("#strategy") == "wander"
        assert page.inner_text("#coverage").endswith("%")
        save_shot(page, "dashboard_live.png")
        run.join(60)
        assert result and result[0].measures["faults_injected"] >= 1
        live.close()  # what `mazebot run` does at the end: the page hears "end"
        page.wait_for_function("() => window.__mazebot.ended === true", timeout=10000)
        assert page.errors == []  # type: ignore[attr-defined]
    finally:
        run.join(60)
        recorder.close()
        live.stop()


def test_replay_page_pauses_and_seeks(browser_page: Any, tmp_path: Path) -> None:
    page = browser_page
    world = world_from_dict(BUMP_WORLD, "bump-test")
    recorder = TelemetryRecorder(tmp_path)
    run_episode(
        RunSpec(world, strategy="grid", mapper="odom", seed=4, time_s=40.0), sinks=[recorder]
    )
    recorder.close()
    replay = ReplayServer(read_telemetry(tmp_path))
    bg = BackgroundServer(replay.app, "127.0.0.1", 0).start()
    try:
        page.goto(bg.url)
        page.wait_for_function("() => window.__mazebot.frames > 3", timeout=15000)
        assert page.is_visible("#replay")
        page.click("#play")  # it starts playing: this pauses
        page.wait_for_function(
            "() => window.__mazebot.playback && !window.__mazebot.playback.playing"
        )
        page.evaluate(
            """() => { const s = document.getElementById("seek"); s.value = "30";
                      s.dispatchEvent(new Event("input")); s.dispatchEvent(new Event("change")); }"""
        )
        page.wait_for_function("() => Math.abs(window.__mazebot.t_s - 30) < 0.11", timeout=10000)
        assert page.inner_text("#timer") == "00:30"
        assert page.evaluate(MAP_PIXELS)["free"] > 2000
        # the grid strategy's own view: the perception grid (visited cells are grey 128+),
        # the eight neighbours' codes and the report's state table from its telemetry
        shades = page.evaluate(STRATEGY_SHADES)
        assert shades["unexplored"] > 100 and shades["visited"] > 0
        scores = [page.inner_text(f"#s{i}") for i in range(8)]
        assert any(t in ("unexpl.", "blocked") or t.isdigit() for t in scores)
        assert page.inner_text("#gx") != "–" and page.inner_text("#gy") != "–"
        time.sleep(0.5)
        assert abs(page.evaluate("() => window.__mazebot.t_s") - 30) < 0.11  # paused stays put
        page.select_option("#speed", "8")
        page.click("#play")
        page.wait_for_function("() => window.__mazebot.t_s > 34", timeout=10000)
        save_shot(page, "dashboard_replay.png")
        assert page.errors == []  # type: ignore[attr-defined]
    finally:
        bg.stop()


def test_replay_page_shows_each_fault_and_the_governors_reaction(
    browser_page: Any, tmp_path: Path
) -> None:
    from mazebot.config import MazebotConfig, with_overrides

    page = browser_page
    faults = tmp_path / "faults.yaml"
    faults.write_text(
        "version: 1\nfaults:\n"
        "  - {kind: stuck_bumper, at_s: 3, duration_s: 6, bumper: left}\n"
        "  - {kind: dropout, at_s: 12, duration_s: 2}\n"
    )
    cfg = with_overrides(MazebotConfig(), {"faults.file": str(faults)})
    world = world_from_dict(BUMP_WORLD, "bump-test")
    recorder = TelemetryRecorder(tmp_path / "run")
    run_episode(RunSpec(world, cfg, "wander", "odom", seed=1, time_s=16.0), sinks=[recorder])
    recorder.close()
    bg = BackgroundServer(ReplayServer(read_telemetry(tmp_path / "run")).app, "127.0.0.1", 0)
    bg.start()

    def seek(t: float) -> None:
        page.evaluate(
            f"""() => {{ const s = document.getElementById("seek"); s.value = "{t}";
                      s.dispatchEvent(new Event("input")); s.dispatchEvent(new Event("change")); }}"""
        )
        page.wait_for_function(f"() => Math.abs(window.__mazebot.t_s - {t}) < 0.11", timeout=10000)

    try:
        page.goto(bg.url)
        page.wait_for_function("() => window.__mazebot.frames > 3", timeout=15000)
        page.click("#play")  # pause
        seek(6)
        assert page.inner_text("#faults-preset") == "faults.yaml"
        table = page.inner_text("#faults-table")
        assert "stuck_bumper start" in table and "left bumper stuck for 6.0 s" in table
        assert page.inner_text("#safety-state") in ("bumper", "bumper_stuck")
        seek(13)
        table = page.inner_text("#faults-table")
        assert "stuck_bumper end" in table and "dropout start" in table
        assert page.inner_text("#safety-state") == "stale_scan"
        save_shot(page, "dashboard_faults.png")
        assert page.errors == []  # type: ignore[attr-defined]
    finally:
        bg.stop()
