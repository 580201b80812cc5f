"""mazebot's own 2D laser SLAM: a Rao-Blackwellized particle filter of the GMapping class.

* `filter.ParticleFilter` — the filter (odometry motion model, per-particle scan matching,
  improved proposal, selective resampling), pure and seeded;
* `tilemap` / `raycast` / `matcher` — numba kernels: copy-on-write tiled maps shared between
  particles, ray casting, the scan matcher;
* `offline.run_log` — a whole recorded log → a pose per scan + the best particle's map;
* `graph_offline.run_log_graph` — the graph back end over a whole log (`--backend graph`):
  `submaps` (local maps, likelihood fields), `correlative` (branch-and-bound loop-closure
  search), `posegraph` (GTSAM pose graph, robust loss, false-closure check), `graph_config`;
* `relations` — the relative-pose error of Kümmerle et al. 2009;
* `mapper` — the live `slam` mapper (Mapper protocol), listed in `mazebot.plugins`.
"""
