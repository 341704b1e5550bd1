// Canvas drawing for the console: time plots (pause, zoom), the map from above and the
// height over time. Plain canvas code, no library. Loaded before panels.js and console.js.
'use strict';

const PALETTE = ['#4fb3ff', '#f0b43c', '#46c46e', '#ef5350', '#b388ff', '#4dd0e1', '#ff8a65', '#aed581', '#f48fb1', '#90a4ae'];

// Fixed-capacity ring of (t, v) samples: memory is bounded whatever the rate.
class Ring {
  constructor(capacity) { this.t = new Float64Array(capacity); this.v = new Float64Array(capacity); this.cap = capacity; this.n = 0; this.head = 0; this.total = 0; }
  push(t, v) { this.t[this.head] = t; this.v[this.head] = v; this.head = (this.head + 1) % this.cap; if (this.n < this.cap) this.n++; this.total++; }
  // Oldest first.
  forEach(fn) { const start = (this.head - this.n + this.cap) % this.cap; for (let i = 0; i < this.n; i++) { const k = (start + i) % this.cap; fn(this.t[k], this.v[k]); } }
  last() { if (!this.n) return null; const k = (this.head - 1 + this.cap) % this.cap; return [this.t[k], this.v[k]]; }
  clear() { this.n = 0; this.head = 0; }
}

// Sizes the canvas's backing store to its CSS width and its design height (the height
// attribute in index.html, kept in data-css-height) at the device pixel ratio.
function setupCanvas(canvas) {
  const ratio = window.devicePixelRatio || 1;
  if (!canvas.dataset.cssHeight) { canvas.dataset.cssHeight = String(canvas.height); canvas.style.height = canvas.height + 'px'; }
  const h = Number(canvas.dataset.cssHeight), w = canvas.clientWidth || canvas.width;
  const bw = Math.round(w * ratio), bh = Math.round(h * ratio);
  if (canvas.width !== bw) canvas.width = bw;
  if (canvas.height !== bh) canvas.height = bh;
  const ctx = canvas.getContext('2d');
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  return { ctx, w, h };
}

function niceStep(span, target) {
  const raw = span / Math.max(1, target), p = Math.pow(10, Math.floor(Math.log10(raw))), m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

function fmtTick(v, step) { const d = Math.max(0, -Math.floor(Math.log10(step))); return v.toFixed(Math.min(6, d)); }

// Axes with ticks; returns the mapping functions.
function drawAxes(ctx, box, x0, x1, y0, y1, xLabel) {
  const { l, t, w, h } = box;
  ctx.strokeStyle = '#2a333d'; ctx.fillStyle = '#8592a0'; ctx.lineWidth = 1; ctx.font = '11px sans-serif';
  const sx = (x) => l + (x - x0) / (x1 - x0) * w, sy = (y) => t + h - (y - y0) / (y1 - y0) * h;
  const xs = niceStep(x1 - x0, w / 80), ys = niceStep(y1 - y0, h / 40);
  ctx.beginPath();
  for (let x = Math.ceil(x0 / xs) * xs; x <= x1; x += xs) { ctx.moveTo(sx(x), t); ctx.lineTo(sx(x), t + h); ctx.fillText(fmtTick(x, xs), sx(x) - 10, t + h + 12); }
  for (let y = Math.ceil(y0 / ys) * ys; y <= y1; y += ys) { ctx.moveTo(l, sy(y)); ctx.lineTo(l + w, sy(y)); ctx.fillText(fmtTick(y, ys), 2, sy(y) + 4); }
  ctx.stroke();
  if (xLabel) ctx.fillText(xLabel, l + w - ctx.measureText(xLabel).width, t + h + 24);
  return { sx, sy };
}

// Live time plot of any numeric fields: last N seconds, pause, drag to zoom, double-click to reset.
class TimePlot {
  constructor(canvas, capacity) {
    this.canvas = canvas; this.capacity = capacity || 40000; this.series = []; this.windowS = 30; this.paused = false;
    this.zoom = null; this.latestT = 0; this.dirty = true; this.drag = null;
    canvas.addEventListener('mousedown', (e) => { this.drag = { x0: e.offsetX, x1: e.offsetX }; });
    canvas.addEventListener('mousemove', (e) => { if (this.drag) { this.drag.x1 = e.offsetX; this.dirty = true; } });
    canvas.addEventListener('mouseup', () => { this.finishDrag(); });
    canvas.addEventListener('dblclick', () => { this.zoom = null; this.dirty = true; });
    canvas.addEventListener('wheel', (e) => { e.preventDefault(); this.windowS = Math.min(600, Math.max(2, this.windowS * (e.deltaY > 0 ? 1.25 : 0.8))); this.dirty = true; if (this.onWindow) this.onWindow(this.windowS); }, { passive: false });
  }
  finishDrag() {
    if (!this.drag || !this.lastMap) { this.drag = null; return; }
    const a = Math.min(this.drag.x0, this.drag.x1), b = Math.max(this.drag.x0, this.drag.x1);
    if (b - a > 5) { const { x0, x1, box } = this.lastMap; const f = (px) => x0 + (px - box.l) / box.w * (x1 - x0); this.zoom = [f(a), f(b)]; }
    this.drag = null; this.dirty = true;
  }
  has(key) { return this.series.some((s) => s.key === key); }
  add(key, label, unit) {
    if (this.has(key)) return null;
    const s = { key, label, unit, color: PALETTE[this.series.length % PALETTE.length], ring: new Ring(this.capacity) };
    this.series.push(s); this.dirty = true; return s;
  }
  remove(key) { this.series = this.series.filter((s) => s.key !== key); this.dirty = true; }
  clear() { this.series.forEach((s) => s.ring.clear()); this.dirty = true; }
  push(s, t, v) { s.ring.push(t, v); if (t > this.latestT) this.latestT = t; if (!this.paused) this.dirty = true; }
  points() { return this.series.reduce((n, s) => n + s.ring.total, 0); }
  draw() {
    if (!this.dirty) return; this.dirty = false;
    const { ctx, w, h } = setupCanvas(this.canvas);
    ctx.clearRect(0, 0, w, h);
    const box = { l: 52, t: 8, w: w - 62, h: h - 36 };
    let x1 = this.paused && this.frozenT !== undefined ? this.frozenT : this.latestT, x0 = x1 - this.windowS;
    if (this.zoom) [x0, x1] = this.zoom;
    let y0 = Infinity, y1 = -Infinity;
    this.series.forEach((s) => s.ring.forEach((t, v) => { if (t >= x0 && t <= x1 && Number.isFinite(v)) { if (v < y0) y0 = v; if (v > y1) y1 = v; } }));
    if (!Number.isFinite(y0)) { y0 = 0; y1 = 1; }
    if (y1 - y0 < 1e-9) { y0 -= 0.5; y1 += 0.5; }
    const pad = (y1 - y0) * 0.06; y0 -= pad; y1 += pad;
    const { sx, sy } = drawAxes(ctx, box, x0, x1, y0, y1, 'mission time, s' + (this.zoom ? '  (zoomed: double-click to reset)' : '') + (this.paused ? '  PAUSED' : ''));
    this.lastMap = { x0, x1, box };
    ctx.save(); ctx.beginPath(); ctx.rect(box.l, box.t, box.w, box.h); ctx.clip();
    this.series.forEach((s) => {
      ctx.strokeStyle = s.color; ctx.lineWidth = 1.5; ctx.beginPath(); let started = false;
      s.ring.forEach((t, v) => { if (t < x0 - 1 || t > x1 + 1 || !Number.isFinite(v)) return; const X = sx(t), Y = sy(v); if (!started) { ctx.moveTo(X, Y); started = true; } else ctx.lineTo(X, Y); });
      ctx.stroke();
    });
    ctx.restore();
    if (this.drag) { ctx.fillStyle = 'rgba(79,179,255,0.15)'; ctx.fillRect(Math.min(this.drag.x0, this.drag.x1), box.t, Math.abs(this.drag.x1 - this.drag.x0), box.h); }
    if (!this.series.length) { ctx.fillStyle = '#8592a0'; ctx.fillText('click a field name in Telemetry, or type PACKET.field above', box.l + 10, box.t + 20); }
  }
}

// The map from above (world x right, y up): track, raw waypoints, the refined estimate with
// its covariance ellipse (2 sigma) and the final estimate.
class MapView {
  constructor(canvas) { this.canvas = canvas; this.track = new Ring(20000); this.waypoints = new Ring(4000); this.estimate = null; this.cov = null; this.final = null; this.dirty = true; }
  clear() { this.track.clear(); this.waypoints.clear(); this.estimate = this.cov = this.final = null; this.dirty = true; }
  draw() {
    if (!this.dirty) return; this.dirty = false;
    const { ctx, w, h } = setupCanvas(this.canvas);
    ctx.clearRect(0, 0, w, h);
    let xs = [], ys = [];
    this.track.forEach((x, y) => { xs.push(x); ys.push(y); });
    this.waypoints.forEach((x, y) => { xs.push(x); ys.push(y); });
    if (this.estimate) { xs.push(this.estimate[0]); ys.push(this.estimate[1]); }
    if (!xs.length) { xs = [-1, 1]; ys = [-1, 1]; }
    let x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
    const box = { l: 44, t: 8, w: w - 54, h: h - 36 };
    const span = Math.max(x1 - x0, (y1 - y0) * box.w / box.h, 0.5) * 1.15, cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    x0 = cx - span / 2; x1 = cx + span / 2; const yspan = span * box.h / box.w; y0 = cy - yspan / 2; y1 = cy + yspan / 2;
    const { sx, sy } = drawAxes(ctx, box, x0, x1, y0, y1, 'world x, m (y up)');
    const scale = box.w / span;
    ctx.strokeStyle = '#4fb3ff'; ctx.lineWidth = 1.5; ctx.beginPath(); let first = true;
    this.track.forEach((x, y) => { if (first) { ctx.moveTo(sx(x), sy(y)); first = false; } else ctx.lineTo(sx(x), sy(y)); });
    ctx.stroke();
    ctx.fillStyle = 'rgba(240,180,60,0.75)';
    this.waypoints.forEach((x, y) => { ctx.fillRect(sx(x) - 1.5, sy(y) - 1.5, 3, 3); });
    if (this.estimate && this.cov) {
      const [a, b, c] = this.cov, tr = a + c, det = a * c - b * b, disc = Math.sqrt(Math.max(0, tr * tr / 4 - det));
      const l1 = tr / 2 + disc, l2 = Math.max(0, tr / 2 - disc), ang = 0.5 * Math.atan2(2 * b, a - c);
      ctx.strokeStyle = '#46c46e'; ctx.lineWidth = 1.5; ctx.beginPath();
      ctx.ellipse(sx(this.estimate[0]), sy(this.estimate[1]), Math.max(2, 2 * Math.sqrt(l1) * scale), Math.max(2, 2 * Math.sqrt(l2) * scale), -ang, 0, 2 * Math.PI);  // canvas y points down
      ctx.stroke();
    }
    if (this.estimate) { ctx.fillStyle = '#46c46e'; ctx.beginPath(); ctx.arc(sx(this.estimate[0]), sy(this.estimate[1]), 4, 0, 2 * Math.PI); ctx.fill(); }
    if (this.final) { ctx.strokeStyle = '#ef5350'; ctx.lineWidth = 2; const X = sx(this.final[0]), Y = sy(this.final[1]); ctx.beginPath(); ctx.moveTo(X - 6, Y - 6); ctx.lineTo(X + 6, Y + 6); ctx.moveTo(X - 6, Y + 6); ctx.lineTo(X + 6, Y - 6); ctx.stroke(); }
    const now = this.track.last();
    if (now) { ctx.fillStyle = '#ffffff'; ctx.beginPath(); ctx.arc(sx(now[0]), sy(now[1]), 4, 0, 2 * Math.PI); ctx.fill(); }
    if (this.estimate) this.drawInset(ctx, box);
    ctx.fillStyle = '#8592a0'; ctx.font = '11px sans-serif';
    ctx.fillText('track ' + this.track.n + '  waypoints ' + this.waypoints.n + (this.estimate ? '  estimate (' + this.estimate[0].toFixed(3) + ', ' + this.estimate[1].toFixed(3) + ') m, 2σ ellipse' : ''), box.l + 6, box.t + 14);
  }
}

// The target close up (0.3 m across, centred on the estimate): raw waypoints, the 2-sigma
// ellipse, the final estimate and the track near it, in the map's lower right corner.
MapView.prototype.drawInset = function (ctx, box) {
  const size = Math.min(170, box.h * 0.55), l = box.l + box.w - size - 6, t = box.t + box.h - size - 6, span = 0.3;
  const [ex, ey] = this.estimate, k = size / span;
  const X = (x) => l + size / 2 + (x - ex) * k, Y = (y) => t + size / 2 - (y - ey) * k;
  ctx.save();
  ctx.fillStyle = 'rgba(8,12,16,0.92)'; ctx.strokeStyle = '#3a4653'; ctx.fillRect(l, t, size, size); ctx.strokeRect(l, t, size, size);
  ctx.beginPath(); ctx.rect(l, t, size, size); ctx.clip();
  ctx.strokeStyle = '#1f2a35'; ctx.beginPath();
  for (let g = -0.15; g <= 0.151; g += 0.05) { ctx.moveTo(X(ex + g), t); ctx.lineTo(X(ex + g), t + size); ctx.moveTo(l, Y(ey + g)); ctx.lineTo(l + size, Y(ey + g)); }
  ctx.stroke();
  ctx.strokeStyle = 'rgba(79,179,255,0.6)'; ctx.beginPath(); let first = true;
  this.track.forEach((x, y) => { if (Math.abs(x - ex) > span || Math.abs(y - ey) > span) { first = true; return; } if (first) { ctx.moveTo(X(x), Y(y)); first = false; } else ctx.lineTo(X(x), Y(y)); });
  ctx.stroke();
  ctx.fillStyle = 'rgba(240,180,60,0.9)'; this.waypoints.forEach((x, y) => ctx.fillRect(X(x) - 2, Y(y) - 2, 4, 4));
  if (this.cov) {
    const [a, b, c] = this.cov, tr = a + c, det = a * c - b * b, disc = Math.sqrt(Math.max(0, tr * tr / 4 - det));
    const l1 = tr / 2 + disc, l2 = Math.max(0, tr / 2 - disc), ang = 0.5 * Math.atan2(2 * b, a - c);
    ctx.strokeStyle = '#46c46e'; ctx.lineWidth = 1.5; ctx.beginPath();
    ctx.ellipse(X(ex), Y(ey), Math.max(1.5, 2 * Math.sqrt(l1) * k), Math.max(1.5, 2 * Math.sqrt(l2) * k), -ang, 0, 2 * Math.PI); ctx.stroke();
  }
  ctx.fillStyle = '#46c46e'; ctx.beginPath(); ctx.arc(X(ex), Y(ey), 3, 0, 2 * Math.PI); ctx.fill();
  if (this.final) { ctx.strokeStyle = '#ef5350'; ctx.lineWidth = 2; const fx = X(this.final[0]), fy = Y(this.final[1]); ctx.beginPath(); ctx.moveTo(fx - 5, fy - 5); ctx.lineTo(fx + 5, fy + 5); ctx.moveTo(fx - 5, fy + 5); ctx.lineTo(fx + 5, fy - 5); ctx.stroke(); }
  ctx.fillStyle = '#8592a0'; ctx.font = '10px sans-serif'; ctx.fillText('target, 5 cm grid', l + 4, t + 12);
  ctx.restore();
};

// Height over time: vehicle z, raw waypoint z and the estimate's z.
class HeightPlot {
  constructor(canvas) { this.canvas = canvas; this.z = new Ring(30000); this.wz = new Ring(4000); this.ez = new Ring(4000); this.dirty = true; }
  clear() { this.z.clear(); this.wz.clear(); this.ez.clear(); this.dirty = true; }
  draw() {
    if (!this.dirty) return; this.dirty = false;
    const { ctx, w, h } = setupCanvas(this.canvas);
    ctx.clearRect(0, 0, w, h);
    let t0 = Infinity, t1 = -Infinity, z0 = 0, z1 = 0.5;
    [this.z, this.wz, this.ez].forEach((r) => r.forEach((t, z) => { t0 = Math.min(t0, t); t1 = Math.max(t1, t); z0 = Math.min(z0, z); z1 = Math.max(z1, z); }));
    if (!Number.isFinite(t0)) { t0 = 0; t1 = 10; }
    if (t1 - t0 < 1) t1 = t0 + 1;
    const box = { l: 44, t: 6, w: w - 54, h: h - 32 };
    const { sx, sy } = drawAxes(ctx, box, t0, t1, z0, z1 * 1.08, 'mission time, s   (z, m)');
    ctx.strokeStyle = '#4fb3ff'; ctx.lineWidth = 1.5; ctx.beginPath(); let first = true;
    this.z.forEach((t, z) => { if (first) { ctx.moveTo(sx(t), sy(z)); first = false; } else ctx.lineTo(sx(t), sy(z)); });
    ctx.stroke();
    ctx.fillStyle = 'rgba(240,180,60,0.8)'; this.wz.forEach((t, z) => ctx.fillRect(sx(t) - 1.5, sy(z) - 1.5, 3, 3));
    ctx.strokeStyle = '#46c46e'; ctx.beginPath(); first = true;
    this.ez.forEach((t, z) => { if (first) { ctx.moveTo(sx(t), sy(z)); first = false; } else ctx.lineTo(sx(t), sy(z)); });
    ctx.stroke();
  }
}
