// mazebot monitor (ES module, no build step, no external assets):
// the page's state, shared by the modules; window.__mazebot exposes it to tests.

export const S = {
  mode: null, connected: false, ended: false, header: null,
  frames: 0, maps: 0, t_s: null, timer: "00:00",
  frame: null, scan: null, path: [],
  map: null, mapSeq: 0, mapInstalledSeq: 0, mapVersion: null, mapDrawnVersion: null,
  robot: null, bumpers: [false, false, false], view: null, playback: null,
  errors: [],
};
window.__mazebot = S;
