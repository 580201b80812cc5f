"""`mazebot run`: one contest run in the simulator, with every output written to a directory.

With no options: a random contest maze from a fresh seed, the best strategy available, the
contest's 480 s, output to ./runs/<date-time>-<seed>/. Ctrl-C ends the run early and still
writes everything up to that moment.
"""

from __future__ import annotations

import datetime as _dt
import secrets
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from mazebot import heap
from mazebot.cli.common import check_out_dir
from mazebot.config import MazebotConfig, load_config, with_overrides
from mazebot.errors import ConfigError
from mazebot.msgs import Pose2D
from mazebot.plugins import (
    DEFAULT_MAPPER,
    DEFAULT_STRATEGY,
    check_mapper,
    check_strategy,
    mapper_names,
    strategy_names,
)
from mazebot.runner import Episode, RunResult, RunSpec, run_episode
from mazebot.world.resolve import resolve_world as resolve_world

console = Console()
END_REASONS = {
    "time": "time limit reached",
    "done": "maze explored (the strategy is done)",
    "interrupted": "interrupted (Ctrl-C)",
    "stopped": "stopped",
}


def parse_start(text: str | None) -> Pose2D | None:
    """`--start x,y,yaw_deg` → a pose (validated against the world by the caller)."""
    if text is None:
        return None
    from mazebot.world.model import pose_from_deg

    try:
        x, y, yaw = (float(v) for v in text.split(","))
    except ValueError:
        raise ConfigError(
            f"--start: expected 'x,y,yaw_deg' in metres and degrees, got '{text}'"
        ) from None
    return pose_from_deg(x, y, yaw)


def check_names(strategy: str | None, mapper: str | None) -> tuple[str, str]:
    """Defaults and validation of --strategy and --mapper (one-line errors)."""
    return (
        check_strategy(strategy or DEFAULT_STRATEGY, "--strategy"),
        check_mapper(mapper or DEFAULT_MAPPER, "--mapper"),
    )


def apply_time(config: MazebotConfig, time_s: float | None) -> MazebotConfig:
    """`--time` is an override of `contest.time_limit_s` (one limit for the loop, the governor,
    the strategies and the dashboard)."""
    if time_s is None:
        return config
    if time_s <= 0:
        raise ConfigError(f"--time: must be positive seconds of robot time, got {time_s}")
    return with_overrides(config, {"contest.time_limit_s": time_s}, "--time")


def apply_faults(config: MazebotConfig, faults: str | None) -> MazebotConfig:
    """`--faults PRESET|FILE` → the `faults:` section (a value ending in .yaml/.yml, holding a
    '/', or naming an existing file is a fault file, loaded now so a bad one fails before the
    run; anything else must be a preset)."""
    import numpy as np

    from mazebot.sim.faults import load_fault_file, preset_schedule

    if faults is None:
        return config
    if faults.endswith((".yaml", ".yml")) or "/" in faults or Path(faults).is_file():
        load_fault_file(faults)
        update: dict[str, Any] = {"faults.file": faults, "faults.preset": "none"}
    else:
        preset_schedule(faults, config.faults, 0.0, np.random.default_rng(0))  # checks the name
        update = {"faults.preset": faults, "faults.file": None}
    return with_overrides(config, update, "--faults")


def build_spec(
    world: Path | None,
    seed: int | None,
    strategy: str | None,
    mapper: str | None,
    time_s: float | None,
    config_path: Path | None,
    start: str | None = None,
    faults: str | None = None,
    notes: list[str] | None = None,
) -> RunSpec:
    """The run the options describe; a Gazebo world's import notes are appended to `notes`."""
    config: MazebotConfig = apply_faults(load_config(config_path), faults)
    seed = secrets.randbelow(2**31) if seed is None else seed
    strategy, mapper = check_names(strategy, mapper)
    config = apply_time(config, time_s)
    world_ = resolve_world(world, seed, parse_start(start), config.robot.radius_m, notes)
    return RunSpec(world_, config, strategy, mapper, seed)


def default_out(seed: int) -> Path:
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    return Path("runs") / f"{stamp}-{seed}"


def execute(
    spec: RunSpec,
    out: Path,
    sinks: list[Any],
    realtime: bool,
    speed: float,
    quiet: bool = False,
) -> RunResult:
    """Run, close the sinks, write every output to `out`; returns the result."""
    from mazebot.record.run_output import write_run

    with Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        TextColumn("{task.completed:>5.1f}/{task.total:.0f} s robot time"),
        TextColumn("coverage {task.fields[coverage]:.1%}"),
        TimeElapsedColumn(),
        console=console,
        disable=quiet,
        transient=False,
    ) as progress:
        task = progress.add_task(
            f"{spec.strategy}/{spec.mapper}", total=spec.duration_s, coverage=0.0
        )

        def on_tick(ep: Episode) -> None:
            if ep.sim.tick % 10 == 0:
                progress.update(task, completed=ep.t_s, coverage=ep.coverage)

        heap.settle()  # no full garbage collection of the set-up inside a tick
        result = run_episode(spec, sinks=sinks, realtime=realtime, speed=speed, on_tick=on_tick)
        progress.update(task, completed=result.robot_time_s, coverage=result.measures["coverage"])
    for sink in sinks:
        sink.close()
    write_run(result, out)
    m = result.measures
    if not quiet:
        console.print(
            f"{END_REASONS.get(result.end_reason, result.end_reason)}: coverage {m['coverage']:.3f}, wall recall {m['wall_recall']:.3f}, "
            f"precision {m['wall_precision']:.3f}, collisions {m['collisions']}, "
            f"violations {m['violations']}, ATE {m['ate_m']:.3f} m, "
            f"{result.wall_time_s:.1f} s wall"
        )
        f = result.faults
        if f.get("preset"):
            starts = sum(1 for n in f["log"] if n["phase"] == "start")
            console.print(f"faults {f['preset']}: {starts} injected (run.json 'faults' lists them)")
        for r in f.get("relocalisations", []):
            n = len(r.get("restarts", ()))
            again = f", the turn started again {n}× (moved during it)" if n else ""
            if r["accepted"]:
                console.print(
                    f"pose lost at {r['started_s']:.1f} s, re-localised in the same map at "
                    f"{r['t_s']:.1f} s ({r['reason'].removeprefix('re-localised: ')}{again})"
                )
        for lost in f.get("maps_lost", []):
            console.print(
                f"map lost at {lost['t_s']:.1f} s: {lost['reason']}; a new map was started"
            )
        console.print(
            f"wrote {out}/ (map.pgm, map.yaml, world.yaml, run.json, trajectory.csv, "
            "summary.png, telemetry.jsonl)"
        )
    return result


def register(app: typer.Typer) -> None:
    @app.command("run")
    def run_cmd(
        world: Annotated[
            Path | None,
            typer.Option(
                help="world file (.yaml or Gazebo .world)",
                show_default="a random contest maze from --seed",
            ),
        ] = None,
        seed: Annotated[
            int | None,
            typer.Option(help="seed: random maze, start and noise", show_default="a fresh one"),
        ] = None,
        start: Annotated[
            str | None,
            typer.Option(
                help="start pose 'x,y,yaw_deg'",
                show_default="the world's, else a random free place",
            ),
        ] = None,
        strategy: Annotated[
            str | None,
            typer.Option(help=" | ".join(strategy_names()), show_default=DEFAULT_STRATEGY),
        ] = None,
        mapper: Annotated[
            str | None,
            typer.Option(help=" | ".join(mapper_names()), show_default=DEFAULT_MAPPER),
        ] = None,
        time: Annotated[
            float | None,
            typer.Option(
                "--time",
                help="robot seconds (overrides contest.time_limit_s)",
                show_default="contest.time_limit_s, 480",
            ),
        ] = None,
        out: Annotated[
            Path | None,
            typer.Option(help="output directory", show_default="runs/<date-time>-<seed>"),
        ] = None,
        realtime: Annotated[bool, typer.Option(help="pace the run at real time")] = False,
        config: Annotated[
            Path | None, typer.Option(help="YAML config file", show_default="built-in settings")
        ] = None,
        live: Annotated[bool, typer.Option(help="serve the live dashboard")] = False,
        host: Annotated[str, typer.Option(help="dashboard bind address")] = "127.0.0.1",
        port: Annotated[int, typer.Option(help="dashboard port")] = 8765,
        speed: Annotated[str, typer.Option(help="pace factor with --live: 1, 4, ... or max")] = "1",
        quiet: Annotated[
            bool,
            typer.Option(
                help="only the first line (seed, world, output): no progress bar, no summary"
            ),
        ] = False,
        force: Annotated[
            bool, typer.Option(help="write into an --out directory that holds files")
        ] = False,
        bag: Annotated[
            Path | None,
            typer.Option(
                help="also write the run as a ROS 1 bag to this file", show_default="no bag"
            ),
        ] = None,
        faults: Annotated[
            str | None,
            typer.Option(
                help="fault preset (veer, dropout, ghosts, odom-jump, stuck-bumper, kidnap, "
                "lag, all) or a fault file (.yaml)",
                show_default="no faults",
            ),
        ] = None,
    ) -> None:
        """Explore a maze in the simulator and write the map and the measures."""
        notes: list[str] = []
        spec = build_spec(world, seed, strategy, mapper, time, config, start, faults, notes)
        out_dir = out or default_out(spec.seed)
        check_out_dir(out_dir, force)
        for note in notes:  # what the import of a Gazebo world left out or changed
            typer.echo(f"mazebot: warning: {world}: {note}", err=True)
        sinks: list[Any] = []
        pace = 1.0 if realtime else 0.0
        if live:
            pace = parse_speed(speed)
        sinks.extend(make_sinks(spec, out_dir, live, host, port))
        if bag is not None:
            from mazebot.record.run_bag import BagRecorder

            sinks.append(BagRecorder(bag, spec.config.laser.mount_x_m))
        console.print(f"seed {spec.seed}, world {spec.world.name}, output {out_dir}")
        if not quiet:
            from mazebot.cli.kernels import COMPILE_NOTE, kernels_cold

            if kernels_cold():
                console.print(COMPILE_NOTE)
        execute(spec, out_dir, sinks, realtime=pace > 0, speed=pace or 1.0, quiet=quiet)


def parse_speed(text: str) -> float:
    if text == "max":
        return 0.0
    try:
        v = float(text)
    except ValueError:
        v = -1.0
    if v <= 0:
        raise ConfigError(f"--speed: expected a positive factor or 'max', got '{text}'")
    return v


def make_sinks(spec: RunSpec, out_dir: Path, live: bool, host: str, port: int) -> list[Any]:
    """The telemetry recorder (always: `mazebot monitor` replays it) and, with --live, the
    dashboard server. The server starts first so a busy port fails before any file is written."""
    from mazebot.monitor import start_live
    from mazebot.record.telemetry import TelemetryRecorder

    sinks: list[Any] = []
    if live:
        server = start_live(host, port)
        console.print(f"dashboard: {server.url}")
        sinks.append(server)
    meta = {"seed": spec.seed, "world": spec.world.name, "mapper": spec.mapper}
    if spec.config.faults.preset != "none" or spec.config.faults.file:
        meta["faults"] = spec.config.faults.file or spec.config.faults.preset
    sinks.insert(0, TelemetryRecorder(out_dir, meta=meta))
    return sinks
