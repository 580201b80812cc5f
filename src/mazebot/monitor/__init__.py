"""The dashboard: a live server for a run (`LiveServer`, a FrameSink) and a replay server.

`start_live(host, port)` serves http://host:port/ while a run goes; `ReplayServer(recording)`
serves the same page from a telemetry recording (`mazebot monitor RUN_DIR`). The front end is
plain JavaScript and canvas in `static/`, with no external assets.
"""

from mazebot.monitor.live import LiveServer, start_live

__all__ = ["LiveServer", "start_live"]
