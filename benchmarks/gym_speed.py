"""Gymnasium environment speed: steps per second of `mazebot/Explore-v0` under a random policy.

Target (issue 15): ≥ 1,000 steps/s for one environment with the `odom` mapper. Measures one
environment stepped in this process (`gymnasium.make`, wrappers included) and
`gymnasium.vector.AsyncVectorEnv` with 1 and 2 worker processes (steps/s counts environment
steps: a vector step of 2 environments is 2). Each episode is a fresh random contest maze
from its seed, stepped for `--steps` ticks with uniformly random actions (pre-drawn, so the
policy costs nothing); resets are not timed. Numba kernels are compiled by a warm-up first;
one numba thread per process. Usage:

    .venv/bin/python benchmarks/gym_speed.py [--seeds 1-3] [--steps 4800] [--mapper odom]
        [--envs 1,2] [--crop 64] [--no-governor] [--breakdown]

`--breakdown` also prints the CPU time per step of each part (simulator, mapper, map trust,
governor, ..., and the environment's own code), measured by timing each part's calls.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

from bench_common import parse_seeds

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import gymnasium as gym
import numpy as np

import mazebot.gym  # noqa: F401  (registers the environments)

ENV_ID = "mazebot/Explore-v0"


def one_env(kwargs: dict, seed: int, steps: int) -> tuple[float, float, int]:
    """(wall s, CPU s, steps) of `steps` random steps in one in-process environment."""
    env = gym.make(ENV_ID, **kwargs)
    env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(steps)]
    n = 0
    t0, c0 = time.perf_counter(), time.process_time()
    for a in actions:
        _, _, term, trunc, _ = env.step(a)
        n += 1
        if term or trunc:
            break
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    env.close()
    return wall, cpu, n


def vector_env(kwargs: dict, n_envs: int, seed: int, steps: int) -> tuple[float, int]:
    """(wall s, environment steps) of `steps` vector steps of `n_envs` worker processes."""
    envs = gym.vector.AsyncVectorEnv([lambda: gym.make(ENV_ID, **kwargs)] * n_envs)
    envs.reset(seed=seed)
    envs.action_space.seed(seed)
    actions = [envs.action_space.sample() for _ in range(steps)]
    envs.step(actions[0])  # workers warm (their numba kernels load from the cache)
    t0 = time.perf_counter()
    for a in actions[1:]:
        envs.step(a)
    wall = time.perf_counter() - t0
    envs.close()
    return wall, (steps - 1) * n_envs


def breakdown(kwargs: dict, seed: int, steps: int) -> None:
    """CPU µs per step of each part of a step, by timing every call of each part."""
    env = gym.make(ENV_ID, **kwargs).unwrapped
    env.reset(seed=seed)
    env.action_space.seed(seed)
    spent: dict[str, int] = {}

    def timed(obj: object, name: str, key: str) -> None:
        f = getattr(obj, name)

        def g(*a, **k):
            t = time.process_time_ns()
            try:
                return f(*a, **k)
            finally:
                spent[key] = spent.get(key, 0) + time.process_time_ns() - t

        setattr(obj, name, g)

    b = env.brain
    parts = [(env.sim, "step", "simulator"), (b.mapper, "update", "mapper"),
             (b.trust, "update", "map trust"), (b.repair, "update", "odometry repair"),
             (b.governor, "step", "governor"), (b.guard, "step", "fault guard"),
             (env, "_coverage", "coverage (reward)"), (env, "_obs", "observation")]  # fmt: skip
    for obj, name, key in parts:
        timed(obj, name, key)
    actions = [env.action_space.sample() for _ in range(steps)]
    t0 = time.process_time_ns()
    for a in actions:
        env.step(a)
    total = time.process_time_ns() - t0
    for key, ns in spent.items():
        print(f"  {key:18s} {ns / steps / 1000:6.1f} µs")
    rest = total - sum(spent.values())
    print(f"  {'the rest of step':18s} {rest / steps / 1000:6.1f} µs")
    print(f"  {'total':18s} {total / steps / 1000:6.1f} µs CPU per step")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=parse_seeds, default=parse_seeds("1-3"))
    ap.add_argument("--steps", type=int, default=4800, help="steps per episode (4800 = 480 s)")
    ap.add_argument("--mapper", default="odom")
    ap.add_argument("--envs", default="1,2", help="vector sizes to measure, e.g. 1,2")
    ap.add_argument("--crop", type=int, default=64, help="map_crop_cells (0: no map)")
    ap.add_argument("--no-governor", action="store_true")
    ap.add_argument("--breakdown", action="store_true", help="CPU time per part of a step")
    args = ap.parse_args()
    kwargs = {"mapper": args.mapper, "map_crop_cells": args.crop, "governor": not args.no_governor}
    one_env(kwargs, 0, 50)  # warm-up: compile (or load) the numba kernels
    print(f"load before: {os.getloadavg()[0]:.2f} (1 min average)")
    if args.breakdown:
        print(f"breakdown, seed {args.seeds[0]}, {args.steps} steps:")
        breakdown(kwargs, args.seeds[0], args.steps)
    rates, cpu_rates = [], []
    for seed in args.seeds:
        wall, cpu, n = one_env(kwargs, seed, args.steps)
        rates.append(n / wall)
        cpu_rates.append(n / cpu)
        print(f"1 env, seed {seed}: {n} steps, {n / wall:6.0f} steps/s wall, "
              f"{n / cpu:6.0f} steps/s CPU")  # fmt: skip
    print(f"1 env in process: median {statistics.median(rates):.0f} steps/s wall, "
          f"{statistics.median(cpu_rates):.0f} steps/s of CPU time")  # fmt: skip
    for n_envs in (int(v) for v in args.envs.split(",") if v):
        vr = []
        for seed in args.seeds:
            wall, n = vector_env(kwargs, n_envs, seed, args.steps)
            vr.append(n / wall)
            print(f"AsyncVectorEnv({n_envs}), seed {seed}: {n / wall:6.0f} env steps/s")
        print(f"AsyncVectorEnv({n_envs}): median {statistics.median(vr):.0f} env steps/s")
    print(f"load after: {os.getloadavg()[0]:.2f}; {platform.node()} {os.cpu_count()} cores, "
          f"python {platform.python_version()}, numpy {np.__version__}, "
          f"gymnasium {gym.__version__}; options {kwargs}")  # fmt: skip


if __name__ == "__main__":
    main()
