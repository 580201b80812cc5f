// mazebot monitor (ES module, no build step, no external assets):
// the report's state table, scores, bumpers, run and safety panels.

import { S } from "./state.js";
import {
  $, deg, DIR_NAMES, esc, firstNumber, fmt, gridDirection, mmss, setText,
} from "./util.js";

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
export function renderPanels(f) {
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
  kvTable("strategy-table", st, ["perception_grid", "perception_grid_layout", "perception_codes", "neighbour_scores"]);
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
  // injected faults (simulation), maps declared lost, re-localisations (accepted of tried)
  const ex = f.extra || {};
  const fx = ex.faults;
  setText("faults-preset", fx ? String(fx.preset) : "none");
  const rows = {};
  if (fx) {
    (fx.active || []).forEach((a, i) => { rows[`active ${i + 1}`] = a; });
    (fx.recent || []).slice().reverse().forEach((n) => {
      rows[`${fmt(n.t_s, 1)} s ${n.kind} ${n.phase}`] = n.what;
    });
  }
  if (ex.maps_lost) rows["maps lost"] = ex.maps_lost;
  if (ex.relocalised) rows["re-localised"] = ex.relocalised;
  kvTable("faults-table", rows);
}
