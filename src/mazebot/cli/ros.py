"""`mazebot ros explore | sim | files`: the ROS 1 nodes (see mazebot.ros) and their launch files.

The nodes take ROS's own command-line arguments after the options: remappings
(`scan:=/kinect_scan`), private parameters (`_strategy:=frontier`) and `__name:=...`, as
`rosrun` and `roslaunch` pass them. A private parameter overrides the option of the same name.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from mazebot.config import load_config
from mazebot.plugins import DEFAULT_MAPPER, DEFAULT_STRATEGY, strategy_names

ROS_ARGS = {"allow_extra_args": True, "ignore_unknown_options": True}


def _ros_argv(ctx: typer.Context) -> list[str]:
    from mazebot.errors import ConfigError

    for a in ctx.args:
        if ":=" not in a:
            raise ConfigError(
                f"'{a}': not an option of this command nor a ROS argument (name:=value); see --help"
            )
    return [sys.argv[0], *ctx.args]


def register(app: typer.Typer) -> None:
    ros_app = typer.Typer(help="ROS 1 nodes: the explorer on a TurtleBot 2, the simulator as one.")
    app.add_typer(ros_app, name="ros")

    @ros_app.command("explore", context_settings=ROS_ARGS)
    def explore(
        ctx: typer.Context,
        strategy: Annotated[
            str | None,
            typer.Option(
                help=" | ".join(strategy_names()) + " (~strategy)", show_default=DEFAULT_STRATEGY
            ),
        ] = None,
        mapper: Annotated[
            str | None, typer.Option(help="slam | odom (~mapper)", show_default=DEFAULT_MAPPER)
        ] = None,
        seed: Annotated[
            int, typer.Option(help="seed of the strategy's and mapper's randomness (~seed)")
        ] = 0,
        map_dir: Annotated[
            str, typer.Option(help="folder the map is saved to; '' saves none (~map_dir)")
        ] = "map",
        time_limit: Annotated[
            float | None,
            typer.Option(
                help="s of robot time, then stop and save; 0: none (~time_limit)",
                show_default="contest.time_limit_s, 480",
            ),
        ] = None,
        return_home: Annotated[
            bool, typer.Option(help="drive back to the start when done (~return_home)")
        ] = False,
        config: Annotated[
            Path | None, typer.Option(help="YAML config file", show_default="built-in settings")
        ] = None,
    ) -> None:
        """Explore with a real (or Gazebo, or `mazebot ros sim`) TurtleBot 2: gmapping + explore_lite."""
        from mazebot.cli.run import check_names
        from mazebot.ros.explorer_node import run_explorer
        from mazebot.ros.params import ExploreSettings

        argv = _ros_argv(ctx)
        strategy, mapper = check_names(strategy, mapper)
        cfg = load_config(config)
        limit = cfg.contest.time_limit_s if time_limit is None else time_limit
        settings = ExploreSettings(
            strategy=strategy, mapper=mapper, seed=seed, map_dir=map_dir, time_limit=limit,
            return_home=return_home,
        )  # fmt: skip
        run_explorer(cfg, settings.check(), argv)

    @ros_app.command("sim", context_settings=ROS_ARGS)
    def sim(
        ctx: typer.Context,
        world: Annotated[
            Path | None,
            typer.Option(
                help="world file (.yaml or .world)",
                show_default="a random contest maze from --seed",
            ),
        ] = None,
        seed: Annotated[int, typer.Option(help="maze, start and noise seed")] = 0,
        speed: Annotated[float, typer.Option(help="robot seconds per wall second")] = 1.0,
        config: Annotated[
            Path | None, typer.Option(help="YAML config file", show_default="built-in settings")
        ] = None,
    ) -> None:
        """A simulated TurtleBot 2 (odom, scan, bumper, tf, /clock) driven by cmd_vel."""
        from mazebot.errors import ConfigError
        from mazebot.ros.sim_node import run_sim
        from mazebot.world.resolve import resolve_world

        if not speed > 0:
            raise ConfigError(f"--speed: must be a positive factor, got {speed}")
        argv = _ros_argv(ctx)
        cfg = load_config(config)
        notes: list[str] = []
        w = resolve_world(world, seed, radius_m=cfg.robot.radius_m, notes=notes)
        for note in notes:  # what the import of a Gazebo world left out or changed
            typer.echo(f"mazebot: warning: {world}: {note}", err=True)
        run_sim(w, cfg, seed, speed, argv)

    @ros_app.command("files")
    def files(
        directory: Annotated[Path, typer.Argument(help="folder to write the ROS package into")],
    ) -> None:
        """Write the launch files and the RViz config as a ROS package (`mazebot_ros`)."""
        from mazebot.ros.files import write_package

        written = write_package(directory)
        typer.echo(f"wrote the ROS package mazebot_ros to {directory}/: " + ", ".join(written))
        typer.echo(
            f"use it with: export ROS_PACKAGE_PATH={directory.resolve()}:$ROS_PACKAGE_PATH; "
            "roslaunch mazebot_ros sim_explore.launch (or explore.launch on a robot)"
        )
