# The strategies benchmark of docs/benchmarks.md (issue 5), as a `mazebot bench` suite:
#   .venv/bin/mazebot bench benchmarks/suites/strategies.yaml --jobs 2
# Gazebo world paths are relative to this file (../../../shared = the shared folder beside the
# clone); benchmarks/strategies_bench.py builds the same sweep with MAZEBOT_SHARED honoured.
name: strategies
worlds:
  - random:1-20
  - {source: ../../../shared/worlds/gazebo, seeds: 1-3}
strategies: [grid, wall, wander]
mappers: [truth, odom]
time: 480
