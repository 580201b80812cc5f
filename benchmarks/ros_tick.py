"""The ROS explorer's per-tick work (SLAM update + strategy + governor) under `rosbag play --clock`.

Starts a roscore of its own (free port), sets `/use_sim_time`, starts `mazebot ros explore
--mapper slam`, plays a bag into it at real rate, stops the node with Ctrl-C and reads the
tick-time distribution the node saves in `explore.json`. The node must keep up with 10 Hz:
the work of a tick has to stay well under its 100 ms. Bags: `run` (a 480 s contest run of the
simulator, recorded with `mazebot run --bag`: Kinect-like 640-beam scans) and `intel` (the
Intel Research Lab bag, a real robot's 180-beam laser; needs the shared data). Usage:

    .venv/bin/python benchmarks/ros_tick.py [--bag run|intel|FILE] [--seconds 480] [--seed 4]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

MAZEBOT = [sys.executable, "-m", "mazebot"]
INTEL = Path(os.environ.get("MAZEBOT_SHARED", Path(__file__).resolve().parents[2] / "shared"))


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_port(port: int, timeout_s: float = 30.0) -> None:
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.2)
    raise SystemExit("roscore did not start")


def make_run_bag(d: Path, seconds: float, seed: int) -> Path:
    bag = d / "run.bag"
    subprocess.run([*MAZEBOT, "run", "--seed", str(seed), "--time", str(seconds), "--out",
                    str(d / "run"), "--bag", str(bag), "--quiet"], check=True)  # fmt: skip
    return bag


def measure(bag: Path, seconds: float, d: Path, strategy: str) -> dict:
    port = free_port()
    env = {**os.environ, "ROS_MASTER_URI": f"http://127.0.0.1:{port}", "ROS_HOME": str(d),
           "ROS_IP": "127.0.0.1", "NUMBA_NUM_THREADS": "1", "PYTHONUNBUFFERED": "1"}  # fmt: skip
    core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)  # fmt: skip
    try:
        wait_port(port)
        time.sleep(1.0)
        subprocess.run(["rosparam", "set", "/use_sim_time", "true"], env=env, check=True)
        log = open(d / "explore.log", "w")  # noqa: SIM115 - closed below
        node = subprocess.Popen([*MAZEBOT, "ros", "explore", "--mapper", "slam", "--strategy",
                                 strategy, "--map-dir", str(d / "map"), "_time_limit:=0"],
                                env=env, stdout=log, stderr=subprocess.STDOUT,
                                start_new_session=True)  # fmt: skip
        deadline = time.time() + 60
        while "mazebot explorer:" not in (d / "explore.log").read_text():
            if time.time() > deadline:
                raise SystemExit("the explorer did not start: " + (d / "explore.log").read_text())
            time.sleep(0.2)
        topics = ["--topics", "/scan", "/odom", "/tf", "/tf_static", "/mobile_base/events/bumper"]
        t0 = time.perf_counter()
        subprocess.run(["rosbag", "play", "--clock", "-q", "-u", str(seconds), str(bag), *topics],
                       env=env, check=True, stdout=subprocess.DEVNULL)  # fmt: skip
        played_s = time.perf_counter() - t0
        os.killpg(node.pid, signal.SIGINT)
        node.wait(timeout=120)
        log.close()
    finally:
        os.killpg(core.pid, signal.SIGINT)
        core.wait(timeout=30)
    report = json.loads((d / "map" / "explore.json").read_text())
    ticks = report.pop("tick_work_ms")
    over = sum(1 for t in ticks if t > 100.0)
    return {
        "bag": str(bag), "played_wall_s": round(played_s, 1), "robot_time_s": report["robot_time_s"],
        "ticks": len(ticks), "expected_ticks": int(report["robot_time_s"] / 0.1),
        "over_100ms": over, "late_ticks": report["late_ticks"], **report["tick_work"],
        "sense": report["sense_work"],
    }  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bag", default="run", help="run | intel | a bag file")
    ap.add_argument("--seconds", type=float, default=480.0, help="seconds of the bag to play")
    ap.add_argument("--seed", type=int, default=4, help="seed of the recorded run (--bag run)")
    ap.add_argument("--strategy", default="frontier")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="ros_tick_") as tmp:
        d = Path(tmp)
        if args.bag == "run":
            bag = make_run_bag(d, args.seconds, args.seed)
        elif args.bag == "intel":
            bag = INTEL / "data" / "slam" / "intel.bag"
        else:
            bag = Path(args.bag)
        if not bag.is_file():
            raise SystemExit(f"{bag}: no such bag")
        r = measure(bag, args.seconds, d, args.strategy)
    load = os.getloadavg()
    print(json.dumps(r))
    print(
        f"\n{platform.node()} {os.cpu_count()} cores, load {load[0]:.1f} {load[1]:.1f} {load[2]:.1f}"
    )
    print(f"{args.bag}: {r['ticks']} ticks of {r['expected_ticks']} in {r['robot_time_s']} s; work "
          f"mean {r['mean_ms']} ms, p50 {r['p50_ms']}, p90 {r['p90_ms']}, p99 {r['p99_ms']}, "
          f"max {r['max_ms']} ms; {r['over_100ms']} over 100 ms, {r['late_ticks']} late; of it "
          f"the SLAM update: mean {r['sense']['mean_ms']} ms, p99 {r['sense']['p99_ms']} ms")  # fmt: skip


if __name__ == "__main__":
    main()
