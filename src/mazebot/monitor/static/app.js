// mazebot monitor: the page's entry point (ES module, no build step, no external assets).
// Receives telemetry records over /ws (format: docs/telemetry.md) and hands them to the
// drawing and panel modules; window.__mazebot exposes the page's state for tests.

import { S } from "./state.js";
import { draw, growView, onMap, schedule } from "./draw.js";
import { renderPanels } from "./panels.js";
import { $, decodeRanges, mmss, setText } from "./util.js";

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
    case "hello": // a (re)connection: start from a clean page
      resetRun();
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

function resetRun() {
  S.frame = null; S.scan = null; S.path = []; S.map = null; S.view = null;
  S.mapVersion = null; S.mapDrawnVersion = null; S.mapInstalledSeq = S.mapSeq;
  S.robot = null; S.playback = null; S.ended = false;
  setText("note", "");
  schedule();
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
document.addEventListener("keydown", (e) => {
  if (S.mode !== "replay" || !S.playback || ["SELECT", "BUTTON", "INPUT"].includes(e.target.tagName)) return;
  if (e.key === " ") { e.preventDefault(); $("play").click(); }
  else if (e.key === "ArrowLeft" || e.key === "ArrowRight") {
    e.preventDefault();
    const t = S.playback.t_s + (e.key === "ArrowLeft" ? -5 : 5);
    send({ cmd: "seek", t_s: Math.max(0, Math.min(S.playback.duration_s, t)) });
  }
});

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
