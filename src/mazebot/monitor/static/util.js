// mazebot monitor (ES module, no build step, no external assets):
// constants, decoding and small helpers.

export const $ = (id) => document.getElementById(id);
export const DIR_NAMES = ["E", "NE", "N", "NW", "W", "SW", "S", "SE"];

// ------------------------------------------------------------ decoding
export function b64bytes(text) {
  const bin = atob(text);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}
export async function inflate(bytes) {
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
  return new Int8Array(await new Response(stream).arrayBuffer());
}
export function decodeRanges(text) {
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

// ------------------------------------------------------------ panels
export const fmt = (v, d) => (v === null || v === undefined || Number.isNaN(v) ? "–" : Number(v).toFixed(d));
export const deg = (r) => (r * 180) / Math.PI;
export function gridDirection(yaw) {
  const a = ((yaw % (2 * Math.PI)) + 2 * Math.PI) % (2 * Math.PI);
  return Math.floor((a + Math.PI / 8) / (Math.PI / 4)) % 8;
}
export function mmss(t) {
  const s = Math.max(0, Math.floor(t));
  return String(Math.floor(s / 60)).padStart(2, "0") + ":" + String(s % 60).padStart(2, "0");
}
export function setText(id, text) { const e = $(id); if (e && e.textContent !== text) e.textContent = text; }
export function firstNumber(st, keys) {
  for (const k of keys) if (typeof st[k] === "number") return st[k];
  return undefined;
}
export function esc(s) {
  return String(s).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" })[c]);
}
