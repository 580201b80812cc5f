// mazebot monitor: the page. Plain JS + canvas, no external assets.
// Receives telemetry records over /ws (format: docs/telemetry.md) and draws them.
// window.__mazebot exposes the page's state for tests and for the curious.
"use strict";

(function () {
  const $ = (id) => document.getElementById(id);
  const LASER_MOUNT_X_M = -0.087; // Kinect 0.087 m behind the base centre (DESIGN.md)
  const ROBOT_RADIUS_M = 0.178;
  const DIR_NAMES = ["E", "NE", "N", "NW", "W", "SW", "S", "SE"];

  const S = {
    mode: null, connected: false, ended: false, header: null,
    frames: 0, maps: 0, t_s: null, timer: "00:00",
    frame: null, scan: null, path: [],
    map: null, mapSeq: 0, mapInstalledSeq: 0, mapVersion: null, mapDrawnVersion: null,
    robot: null, bumpers: [false, false, false], view: null, playback: null,
    errors: [],
  };
  window.__mazebot = S;

  // ------------------------------------------------------------ decoding
  function b64bytes(text) {
    const bin = atob(text);
    const out = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
    return out;
  }
  async function inflate(bytes) {
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
    return new Int8Array(await new Response(stream).arrayBuffer());
  }
  function decodeRanges(text) {
    const b = b64bytes(text);
    const dv = new DataView(b.buffer);
    const n = b.length >> 1;
    const out = new Float32Array(n);
    for (let i = 0; i < n; i++) {
      const mm = dv.getUint16(2 * i, true);
      out[i] = mm === 0 ? NaN : mm / 1000;
    }
    return out;
  }

  // ------------------------------------------------------------ map raster
  const mapLayer = document.createElement("canvas");
  function installMap(rec, cells) {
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
  function onMap(rec) {
    const seq = ++S.mapSeq;
    mapChain = mapChain.then(async () => {
      try {
        const cells = rec.width * rec.height > 0 ? await inflate(b64bytes(rec.data)) : new Int8Array(0);
        if (seq > S.mapInstalledSeq) { S.mapInstalledSeq = seq; installMap(rec, cells); }
      } catch (err) { S.errors.push("map: " + err); }
    });
  }

  // ------------------------------------------------------------ view (world -> canvas)
  function growView(x0, y0, x1, y1) {
    const m = 0.4;
    const v = S.view;
    if (!v) { S.view = { x0: x0 - m, y0: y0 - m, x1: x1 + m, y1: y1 + m }; return; }
    v.x0 = Math.min(v.x0, x0 - m); v.y0 = Math.min(v.y0, y0 - m);
    v.x1 = Math.max(v.x1, x1 + m); v.y1 = Math.max(v.y1, y1 + m);
  }
  function transform(canvas) {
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
  function schedule() {
    if (scheduled) return;
    scheduled = true;
    let done = false;
    const run = () => { if (done) return; done = true; scheduled = false; draw(); };
    requestAnimationFrame(run);
    setTimeout(run, 100); // in case animation frames are throttled (hidden tab)
  }

  function drawRobot(ctx, T, pose, fill, stroke, dashed) {
    const x = T.px(pose[0]), y = T.py(pose[1]), r = Math.max(ROBOT_RADIUS_M * T.scale, 4);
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

  function drawMap() {
    const canvas = $("map");
    const ctx = canvas.getContext("2d");
    ctx.fillStyle = "#20242a";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    const T = transform(canvas);
    const m = S.map;
    if (m && m.w > 0 && m.h > 0) {
      ctx.imageSmoothingEnabled = false;
      const x = T.px(m.ox), y = T.py(m.oy + m.h * m.res);
      ctx.drawImage(mapLayer, x, y, m.w * m.res * T.scale, m.h * m.res * T.scale);
      S.mapDrawnVersion = m.version;
    }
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
    if (Array.isArray(st.frontiers)) {
      ctx.fillStyle = "#b65cff";
      for (const fr of st.frontiers) {
        const pts = Array.isArray(fr) && Array.isArray(fr[0]) ? fr : [fr];
        for (const p of pts) {
          if (Array.isArray(p) && p.length >= 2) ctx.fillRect(T.px(p[0]) - 2, T.py(p[1]) - 2, 4, 4);
        }
      }
    }
    if (Array.isArray(st.path)) drawPoints(ctx, T, st.path, "#5fd38a", 2, false);
    const pose = f.pose;
    if (S.scan && pose) {
      const sc = S.scan;
      const lx = pose[0] + Math.cos(pose[2]) * LASER_MOUNT_X_M;
      const ly = pose[1] + Math.sin(pose[2]) * LASER_MOUNT_X_M;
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
      ctx.fillStyle = "#777"; ctx.font = "13px sans-serif";
      ctx.fillText("no perception grid from this strategy", 20, canvas.height / 2);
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

  function draw() {
    drawMap();
    drawStrategy();
  }

  // ------------------------------------------------------------ panels
  const fmt = (v, d) => (v === null || v === undefined || Number.isNaN(v) ? "–" : Number(v).toFixed(d));
  const deg = (r) => (r * 180) / Math.PI;
  function gridDirection(yaw) {
    const a = ((yaw % (2 * Math.PI)) + 2 * Math.PI) % (2 * Math.PI);
    return Math.floor((a + Math.PI / 8) / (Math.PI / 4)) % 8;
  }
  function mmss(t) {
    const s = Math.max(0, Math.floor(t));
    return String(Math.floor(s / 60)).padStart(2, "0") + ":" + String(s % 60).padStart(2, "0");
  }
  function setText(id, text) { const e = $(id); if (e && e.textContent !== text) e.textContent = text; }
  function firstNumber(st, keys) {
    for (const k of keys) if (typeof st[k] === "number") return st[k];
    return undefined;
  }
  function scanStats(sc, fovDeg) {
    if (!sc) return { front: null, all: null, amin: null, amax: null };
    let front = Infinity, all = Infinity;
    const half = ((fovDeg / 2) * Math.PI) / 180;
    for (let i = 0; i < sc.ranges.length; i++) {
      const r = sc.ranges[i];
      if (!(r > 0)) continue;
      if (r < all) all = r;
      const a = sc.angle_min + i * sc.angle_increment;
      if (Math.abs(a) <= half && r < front) front = r;
    }
    return {
      front: Number.isFinite(front) ? front : null,
      all: Number.isFinite(all) ? all : null,
      amin: sc.angle_min,
      amax: sc.angle_min + (sc.ranges.length - 1) * sc.angle_increment,
    };
  }
  function kvTable(id, obj, skip) {
    const rows = [];
    for (const [k, v] of Object.entries(obj || {})) {
      if (skip && skip.includes(k)) continue;
      let text;
      if (typeof v === "number") text = Number.isInteger(v) ? String(v) : v.toFixed(3);
      else if (v === null) text = "–";
      else if (typeof v === "object") { text = JSON.stringify(v); if (text.length > 80) text = text.slice(0, 77) + "…"; }
      else text = String(v);
      rows.push(`<tr><td>${esc(k)}</td><td>${esc(text)}</td></tr>`);
    }
    const html = rows.join("");
    const el = $(id);
    if (el.dataset.html !== html) { el.innerHTML = html; el.dataset.html = html; }
  }
  function esc(s) {
    return String(s).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" })[c]);
  }

  function renderPanels(f) {
    const st = f.strategy_state || {};
    setText("strategy", f.strategy); setText("status", f.status);
    // the contest timer
    S.t_s = f.t_s; S.timer = mmss(f.t_s);
    const timer = $("timer");
    setText("timer", S.timer); timer.dataset.tS = String(f.t_s);
    setText("run-time", `${mmss(f.t_s)} / ${mmss(f.time_limit_s)}`);
    // the report's state table
    const p = f.pose;
    const px = firstNumber(st, ["posX"]) ?? p[0], py = firstNumber(st, ["posY"]) ?? p[1];
    const yaw = firstNumber(st, ["yaw"]) ?? p[2];
    setText("posx", fmt(px, 3)); setText("posy", fmt(py, 3)); setText("yaw", fmt(deg(yaw), 1) + "°");
    const rc = Array.isArray(st.robot_cell) ? st.robot_cell : null;
    setText("gx", rc ? String(rc[0]) : "–"); setText("gy", rc ? String(rc[1]) : "–");
    const gd = Number.isInteger(st.direction) ? st.direction : gridDirection(yaw);
    setText("gd", `${gd} (${DIR_NAMES[gd]})`);
    setText("lv", fmt(f.cmd[0], 3) + " m/s"); setText("av", fmt(f.cmd[1], 3) + " rad/s");
    const fov = firstNumber(st, ["desiredAngle", "fov_deg"]) ?? 25;
    const ss = scanStats(S.scan, fov);
    const front = firstNumber(st, ["minLaserDist", "min_front_m", "front_m"]) ?? ss.front;
    setText("md", front === null || front === undefined ? "–" : fmt(front, 3) + " m");
    setText("fov", fmt(fov, 1) + "°");
    setText("mina", ss.amin === null ? "–" : fmt(deg(ss.amin), 1) + "°");
    setText("maxa", ss.amax === null ? "–" : fmt(deg(ss.amax), 1) + "°");
    const bm = st.bumper_maneuver ?? st.bumper_mode ?? (f.status === "bumper" ? "active" : 0);
    setText("bm", String(bm));
    const umd = firstNumber(st, ["all_min", "all_min_m"]) ?? ss.all;
    setText("umd", umd === null || umd === undefined ? "–" : fmt(umd, 3) + " m");
    // bumpers, lit while pressed
    S.bumpers = f.bumpers.slice();
    const ids = ["b-left", "b-center", "b-right"];
    ids.forEach((id, i) => $(id).classList.toggle("on", !!f.bumpers[i]));
    $("b-any").classList.toggle("on", f.bumpers.some(Boolean));
    // scores (the 8 neighbours) and the facing direction
    const sc = Array.isArray(st.neighbour_scores) ? st.neighbour_scores : null;
    const codes = st.perception_codes || null;
    let best = -1;
    if (sc && !codes) sc.forEach((v, i) => { if (typeof v === "number" && (best < 0 || v > sc[best])) best = i; });
    for (let i = 0; i < 8; i++) {
      const cell = $("s" + i);
      const v = sc ? sc[i] : null;
      let text = String(i), good = false, blocked = false;
      if (v !== null && v !== undefined) {
        if (codes && v === codes.unexplored) { text = "unexpl."; good = true; }
        else if (codes && v === codes.blocked) { text = "blocked"; blocked = true; }
        else text = typeof v === "number" ? (Number.isInteger(v) ? String(v) : v.toFixed(2)) : String(v);
      }
      setText("s" + i, text);
      cell.classList.toggle("best", good || (sc !== null && i === best));
      cell.classList.toggle("blocked", blocked);
      cell.classList.toggle("facing", i === gd);
    }
    setText("sv-mode", st.mode !== undefined ? String(st.mode) : "");
    kvTable("strategy-table", st, ["perception_grid", "perception_grid_layout", "perception_codes", "neighbour_scores", "frontiers", "path"]);
    // run: coverage and the speed rule (simulation only)
    setText("coverage", f.coverage === null ? "n/a (robot)" : (100 * f.coverage).toFixed(1) + " %");
    const rule = $("speed-rule");
    if (f.violation === null) { setText("speed-rule", "n/a (robot)"); rule.className = ""; }
    else {
      setText("speed-rule", (f.violation ? "VIOLATION now" : "ok") + ` · ${f.violation_ticks} violating ticks`);
      rule.className = f.violation ? "bad" : f.violation_ticks > 0 ? "" : "ok";
    }
    setText("bumps", String(f.bumps));
    setText("edge", f.min_obstacle_edge_m === null ? "n/a" : fmt(f.min_obstacle_edge_m, 3) + " m");
    $("legend-true").classList.toggle("hidden", !f.true_pose);
    // the safety governor
    const sf = f.safety_state || {};
    const ss2 = $("safety-state");
    setText("safety-state", sf.state !== undefined ? String(sf.state) : "–");
    ss2.dataset.state = sf.state !== undefined ? String(sf.state) : "";
    kvTable("safety-table", sf, ["state"]);
  }

  // ------------------------------------------------------------ messages
  function onFrame(f) {
    S.frames += 1;
    S.frame = f;
    if (f.scan) {
      S.scan = {
        angle_min: f.scan.angle_min, angle_increment: f.scan.angle_increment,
        ranges: decodeRanges(f.scan.ranges_mm), stamp_s: f.scan.stamp_s,
      };
    }
    if (f.pose) growView(f.pose[0], f.pose[1], f.pose[0], f.pose[1]);
    renderPanels(f);
    if (S.mode === "replay" && S.playback && !seeking) {
      $("seek").value = String(f.t_s);
      setText("ptime", `${mmss(f.t_s)} / ${mmss(S.playback.duration_s)}`);
    }
    schedule();
  }

  function onMessage(ev) {
    // a message holds one record or several as JSON lines (the live server batches)
    for (const line of String(ev.data).split("\n")) {
      if (!line) continue;
      let rec;
      try { rec = JSON.parse(line); } catch (err) { S.errors.push("bad message"); continue; }
      onRecord(rec);
    }
  }

  function onRecord(rec) {
    switch (rec.type) {
      case "hello":
        S.mode = rec.mode; S.ended = !!rec.ended;
        setText("mode", rec.mode === "replay" ? "replay" : "live");
        if (rec.mode === "replay") setupReplay(rec);
        break;
      case "header": S.header = rec; break;
      case "map": onMap(rec); break;
      case "path":
        if (rec.from === 0) S.path = [];
        S.path.length = Math.min(S.path.length, rec.from);
        for (const p of rec.points) S.path.push(p);
        schedule();
        break;
      case "frame": onFrame(rec); break;
      case "end": S.ended = true; setText("note", "run ended"); break;
      case "playback": onPlayback(rec); break;
      case "error": S.errors.push(rec.message); setText("note", rec.message); break;
      default: break; // unknown records are ignored (later format versions)
    }
  }

  // ------------------------------------------------------------ replay controls
  let ws = null, seeking = false;
  function send(obj) { if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(obj)); }
  function setupReplay(hello) {
    $("replay").classList.remove("hidden");
    $("seek").max = String(hello.duration_s);
    const sel = $("speed");
    sel.innerHTML = hello.speeds.map((s) => `<option value="${s}">${s}×</option>`).join("");
    sel.value = "1";
  }
  function onPlayback(pb) {
    S.playback = pb;
    setText("play", pb.playing ? "❚❚" : "▶");
    $("speed").value = String(pb.speed);
    if (!seeking) $("seek").value = String(pb.t_s);
    setText("ptime", `${mmss(pb.t_s)} / ${mmss(pb.duration_s)}`);
  }
  $("play").addEventListener("click", () => send({ cmd: S.playback && S.playback.playing ? "pause" : "play" }));
  $("speed").addEventListener("change", (e) => send({ cmd: "speed", speed: Number(e.target.value) }));
  $("seek").addEventListener("input", (e) => { seeking = true; send({ cmd: "seek", t_s: Number(e.target.value) }); });
  $("seek").addEventListener("change", () => { seeking = false; });

  // ------------------------------------------------------------ connection
  let retry = 500;
  function connect() {
    const proto = location.protocol === "https:" ? "wss:" : "ws:";
    ws = new WebSocket(`${proto}//${location.host}/ws`);
    const conn = $("conn");
    ws.onopen = () => { S.connected = true; retry = 500; conn.dataset.state = "open"; conn.textContent = "connected"; };
    ws.onmessage = onMessage;
    ws.onclose = () => {
      S.connected = false; conn.dataset.state = "closed";
      conn.textContent = S.ended ? "run ended" : "disconnected";
      retry = Math.min(retry * 2, 5000);
      setTimeout(connect, retry);
    };
  }
  draw();
  connect();
})();
