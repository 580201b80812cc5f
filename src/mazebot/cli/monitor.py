"""`mazebot monitor RUN_DIR`: replay a recorded run in the dashboard (play, pause, seek, speed).

A thin adapter: it loads the run's telemetry recording (a missing or damaged one is a RunError:
one line, exit code 2), binds the port (a port in use is a RunError too), prints the address and
serves until Ctrl-C.
"""

from __future__ import annotations

from pathlib import Path

import typer


def register(app: typer.Typer) -> None:
    """Add the `monitor` command to the top-level app."""

    @app.command("monitor")
    def monitor_cmd(
        run_dir: Path = typer.Argument(
            ..., help="A run's output directory (or its telemetry.jsonl)."
        ),
        port: int = typer.Option(8765, "--port", help="TCP port (0 picks a free one)."),
        host: str = typer.Option(
            "127.0.0.1", "--host", help="Address to listen on; 0.0.0.0 to share on the network."
        ),
    ) -> None:
        """Replay a recorded run in the dashboard at http://HOST:PORT/."""
        from mazebot.monitor.replay import ReplayServer
        from mazebot.monitor.server import bind_socket, display_url, serve_foreground
        from mazebot.record.telemetry_reader import read_telemetry

        recording = read_telemetry(run_dir)
        server = ReplayServer(recording)
        sock = bind_socket(host, port)
        bound_port = int(sock.getsockname()[1])
        note = "" if recording.complete else " (the recording is incomplete: the run was cut short)"
        typer.echo(
            f"replaying {recording.path} ({recording.n_frames} frames, "
            f"{recording.duration_s:.1f} s){note}"
        )
        typer.echo(f"dashboard: {display_url(host, bound_port)}  (Ctrl-C to stop)", err=False)
        serve_foreground(server.app, sock)
