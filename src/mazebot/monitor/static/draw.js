// mazebot monitor (ES module, no build step, no external assets):
// the map raster, the world-to-canvas view and all canvas drawing.

import { S } from "./state.js";
import { $, b64bytes, gridDirection, inflate } from "./util.js";

// ------------------------------------------------------------ map raster
const mapLayer = document.createElement("canvas");
export function installMap(rec, cells) {
  const w = rec.width, h = rec.height;
  mapLayer.width = Math.max(w, 1);
  mapLayer.height = Math.max(h, 1);
  const ctx = mapLayer.getContext("2d");
  if (w > 0 && h > 0) {
    const img = ctx.createImageData(w, h);
    const px = img.data;
    for (let r = 0; r < h; r++) {
      const dst = (h - 1 - r) * w; // row 0 is the lowest y: flip
      for (let c = 0; c < w; c++) {
        const v = cells[r * w + c];
        let g;
        if (v < 0) g = 107;
        else if (v >= 100) g = 17;
        else g = Math.round(242 - (v / 100) * 225);
        const o = (dst + c) * 4;
        px[o] = g; px[o + 1] = g; px[o + 2] = g; px[o + 3] = 255;
      }
    }
    ctx.putImageData(img, 0, 0);
  }
  S.map = {
    res: rec.resolution_m, ox: rec.origin_x_m, oy: rec.origin_y_m, w: w, h: h,
    version: rec.map_version, t_s: rec.t_s,
  };
  S.mapVersion = rec.map_version;
  S.maps += 1;
  growView(rec.origin_x_m, rec.origin_y_m,
    rec.origin_x_m + w * rec.resolution_m, rec.origin_y_m + h * rec.resolution_m);
  schedule();
}
let mapChain = Promise.resolve();
export function onMap(rec) {
  const seq = ++S.mapSeq;
  mapChain = mapChain.then(async () => {
    try {
      const cells = rec.width * rec.height > 0 ? await inflate(b64bytes(rec.data)) : new Int8Array(0);
      if (seq > S.mapInstalledSeq) { S.mapInstalledSeq = seq; installMap(rec, cells); }
    } catch (err) { S.errors.push("map: " + err); }
  });
}

// ------------------------------------------------------------ view (world -> canvas)
export function growView(x0, y0, x1, y1) {
  const m = 0.4;
  const v = S.view;
  if (!v) { S.view = { x0: x0 - m, y0: y0 - m, x1: x1 + m, y1: y1 + m }; return; }
  v.x0 = Math.min(v.x0, x0 - m); v.y0 = Math.min(v.y0, y0 - m);
  v.x1 = Math.max(v.x1, x1 + m); v.y1 = Math.max(v.y1, y1 + m);
}
export function transform(canvas) {
  const v = S.view || { x0: -2.5, y0: -2.5, x1: 2.5, y1: 2.5 };
  const span = Math.max(v.x1 - v.x0, v.y1 - v.y0, 1.0);
  const scale = Math.min(canvas.width, canvas.height) / span;
  const cx = (v.x0 + v.x1) / 2, cy = (v.y0 + v.y1) / 2;
  return {
    scale: scale,
    px: (x) => canvas.width / 2 + (x - cx) * scale,
    py: (y) => canvas.height / 2 - (y - cy) * scale,
  };
}

// ------------------------------------------------------------ drawing
let scheduled = false;
export function schedule() {
  if (scheduled) return;
  scheduled = true;
  let done = false;
  const run = () => { if (done) return; done = true; scheduled = false; draw(); };
  requestAnimationFrame(run);
  setTimeout(run, 100); // in case animation frames are throttled (hidden tab)
}

function drawRobot(ctx, T, pose, fill, stroke, dashed) {
  const radius = S.header?.robot_radius_m ?? 0; // the run's config (telemetry header)
  const x = T.px(pose[0]), y = T.py(pose[1]), r = Math.max(radius * T.scale, 4);
  ctx.save();
  if (dashed) ctx.setLineDash([4, 3]);
  ctx.beginPath(); ctx.arc(x, y, r, 0, 2 * Math.PI);
  if (fill) { ctx.fillStyle = fill; ctx.fill(); }
  ctx.lineWidth = 2; ctx.strokeStyle = stroke; ctx.stroke();
  ctx.beginPath(); ctx.moveTo(x, y);
  ctx.lineTo(x + Math.cos(pose[2]) * r * 1.6, y - Math.sin(pose[2]) * r * 1.6);
  ctx.stroke();
  ctx.restore();
  return [x, y];
}

function drawPoints(ctx, T, pts, color, width, close) {
  if (!Array.isArray(pts) || pts.length === 0) return;
  ctx.beginPath();
  let first = true;
  for (const p of pts) {
    if (!Array.isArray(p) || p.length < 2) continue;
    if (first) { ctx.moveTo(T.px(p[0]), T.py(p[1])); first = false; }
    else ctx.lineTo(T.px(p[0]), T.py(p[1]));
  }
  if (close) ctx.closePath();
  ctx.strokeStyle = color; ctx.lineWidth = width; ctx.stroke();
}

function drawStrategyOverlay(ctx, T, st) {
  // a frontier strategy's view: frontiers ([x, y] or [x, y, size], or clusters of points),
  // its planned path and goal
  if (Array.isArray(st.frontiers)) {
    ctx.fillStyle = "rgba(182, 92, 255, 0.75)";
    for (const fr of st.frontiers) {
      const pts = Array.isArray(fr) && Array.isArray(fr[0]) ? fr : [fr];
      for (const p of pts) {
        if (!Array.isArray(p) || p.length < 2) continue;
        const r = typeof p[2] === "number" ? Math.max(3, Math.min(12, 4 * Math.sqrt(p[2]) + 2)) : 3;
        ctx.beginPath(); ctx.arc(T.px(p[0]), T.py(p[1]), r, 0, 2 * Math.PI); ctx.fill();
      }
    }
  }
  if (Array.isArray(st.path)) drawPoints(ctx, T, st.path, "#5fd38a", 2, false);
  if (Array.isArray(st.goal) && st.goal.length >= 2) {
    const gx = T.px(st.goal[0]), gy = T.py(st.goal[1]);
    ctx.strokeStyle = "#5fd38a"; ctx.lineWidth = 3;
    ctx.beginPath(); ctx.moveTo(gx - 7, gy - 7); ctx.lineTo(gx + 7, gy + 7);
    ctx.moveTo(gx + 7, gy - 7); ctx.lineTo(gx - 7, gy + 7); ctx.stroke();
  }
}

function drawMapLayer(ctx, T) {
  const m = S.map;
  if (!m || m.w <= 0 || m.h <= 0) return false;
  ctx.imageSmoothingEnabled = false;
  const x = T.px(m.ox), y = T.py(m.oy + m.h * m.res);
  ctx.drawImage(mapLayer, x, y, m.w * m.res * T.scale, m.h * m.res * T.scale);
  return true;
}

function drawMap() {
  const canvas = $("map");
  const ctx = canvas.getContext("2d");
  ctx.fillStyle = "#20242a";
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  const T = transform(canvas);
  if (drawMapLayer(ctx, T)) S.mapDrawnVersion = S.map.version;
  // 1 m grid lines
  ctx.strokeStyle = "rgba(40, 199, 250, 0.10)"; ctx.lineWidth = 1;
  const v = S.view;
  if (v) {
    ctx.beginPath();
    for (let gx = Math.ceil(v.x0); gx <= v.x1; gx++) { ctx.moveTo(T.px(gx), 0); ctx.lineTo(T.px(gx), canvas.height); }
    for (let gy = Math.ceil(v.y0); gy <= v.y1; gy++) { ctx.moveTo(0, T.py(gy)); ctx.lineTo(canvas.width, T.py(gy)); }
    ctx.stroke();
  }
  drawPoints(ctx, T, S.path, "#28c7fa", 2, false);
  const f = S.frame;
  if (!f) return;
  const st = f.strategy_state || {};
  drawStrategyOverlay(ctx, T, st);
  const pose = f.pose;
  if (S.scan && pose) {
    const sc = S.scan;
    const mount = S.header?.laser_mount_x_m ?? 0; // the run's config (telemetry header)
    const lx = pose[0] + Math.cos(pose[2]) * mount;
    const ly = pose[1] + Math.sin(pose[2]) * mount;
    ctx.strokeStyle = "rgba(255, 77, 77, 0.35)"; ctx.lineWidth = 1;
    ctx.beginPath();
    const n = sc.ranges.length, step = Math.max(1, Math.floor(n / 64));
    for (let i = 0; i < n; i += step) {
      const r = sc.ranges[i];
      if (!(r > 0)) continue;
      const a = pose[2] + sc.angle_min + i * sc.angle_increment;
      ctx.moveTo(T.px(lx), T.py(ly));
      ctx.lineTo(T.px(lx + r * Math.cos(a)), T.py(ly + r * Math.sin(a)));
    }
    ctx.stroke();
    ctx.fillStyle = "#ff4d4d";
    for (let i = 0; i < n; i++) {
      const r = sc.ranges[i];
      if (!(r > 0)) continue;
      const a = pose[2] + sc.angle_min + i * sc.angle_increment;
      ctx.fillRect(T.px(lx + r * Math.cos(a)) - 1, T.py(ly + r * Math.sin(a)) - 1, 2, 2);
    }
  }
  if (f.true_pose) drawRobot(ctx, T, f.true_pose, null, "#ffd21f", true);
  if (pose) {
    const any = f.bumpers && f.bumpers.some(Boolean);
    const xy = drawRobot(ctx, T, pose, any ? "rgba(255,193,7,0.8)" : "rgba(40,199,250,0.55)", "#ffffff", false);
    S.robot = { x: pose[0], y: pose[1], yaw: pose[2], px: xy[0], py: xy[1] };
    canvas.dataset.robotPx = xy[0].toFixed(1);
    canvas.dataset.robotPy = xy[1].toFixed(1);
  }
}

function drawStrategy() {
  const canvas = $("strategy-view");
  const ctx = canvas.getContext("2d");
  ctx.fillStyle = "#202020";
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  const st = (S.frame && S.frame.strategy_state) || {};
  const g = st.perception_grid;
  if (!Array.isArray(g) || g.length === 0 || !Array.isArray(g[0])) {
    // no perception grid: the map with what the strategy plans (frontiers, path, goal)
    if (Array.isArray(st.frontiers) || Array.isArray(st.path)) {
      const T = transform(canvas);
      drawMapLayer(ctx, T);
      drawStrategyOverlay(ctx, T, st);
      if (S.frame && S.frame.pose) drawRobot(ctx, T, S.frame.pose, "rgba(40,199,250,0.55)", "#fff", false);
    } else {
      ctx.fillStyle = "#777"; ctx.font = "13px sans-serif";
      ctx.fillText("this strategy shows its state in the table", 20, canvas.height / 2);
    }
    return;
  }
  // cells[grid_x][grid_y] (explore/perception_grid.py): x to the right, y up, as the map
  const n = g.length, m = g[0].length;
  const codes = st.perception_codes || {};
  const unexplored = typeof codes.unexplored === "number" ? codes.unexplored : -1;
  const blocked = typeof codes.blocked === "number" ? codes.blocked : -2;
  const cs = Math.min(canvas.width / n, canvas.height / m);
  // the report's shading: unexplored dark grey, blocked black, visited brighter per visit
  for (let gx = 0; gx < n; gx++) {
    for (let gy = 0; gy < m; gy++) {
      const v = g[gx][gy];
      let col;
      if (v === unexplored || v === null) col = "rgb(50,50,50)";
      else if (v === blocked || v < 0) col = "rgb(0,0,0)";
      else { const b = Math.min(255, 128 + 20 * Math.max(0, v - 1)); col = `rgb(${b},${b},${b})`; }
      ctx.fillStyle = col;
      ctx.fillRect(gx * cs, (m - 1 - gy) * cs, cs - 1, cs - 1);
    }
  }
  const rc = st.robot_cell;
  if (Array.isArray(rc) && rc.length >= 2) {
    const cx = (rc[0] + 0.5) * cs, cy = (m - 1 - rc[1] + 0.5) * cs;
    ctx.strokeStyle = "#28c7fa"; ctx.lineWidth = 2;
    ctx.strokeRect(rc[0] * cs + 1, (m - 1 - rc[1]) * cs + 1, cs - 3, cs - 3);
    const d = Number.isInteger(st.direction) ? st.direction : gridDirection(S.frame.pose[2]);
    const a = (d * Math.PI) / 4;
    ctx.beginPath(); ctx.moveTo(cx, cy);
    ctx.lineTo(cx + Math.cos(a) * cs, cy - Math.sin(a) * cs); ctx.stroke();
  }
}

export function draw() {
  drawMap();
  drawStrategy();
}
