// Console core: the dictionary, the update stream (Server-Sent Events), the telemetry
// browser, the event log and the plots' wiring. window.gnd exposes counters for the
// browser test (build/console_test) and for anyone curious in the developer tools.
'use strict';

const C = {
  dict: null, byName: {}, byMid: {}, latest: {}, rxWall: {}, interval: {}, dirty: new Set(), cards: {},
  token: new URLSearchParams(location.search).get('token'), imagesKept: 16, status: null, events: [], apps: new Set(),
  url(path) { return path; },  // the access token travels as a cookie set by the page load
  has(name) { return this.latest[name] !== undefined; },
  col(name, field) { const p = this.byName[name]; return p && p.idx[field] !== undefined ? p.cols[p.idx[field]] : undefined; },
  val(name, field) { const m = this.latest[name], p = this.byName[name]; if (!m || !p) return undefined; const i = p.idx[field]; return i === undefined ? undefined : m.v[i]; },
  note(text) { const e = $('cmd-error'); if (e) e.textContent = text; },
  async post(path, params) {
    try {
      const r = await fetch(path, { method: 'POST', headers: { 'X-Gnd-Console': '1', 'Content-Type': 'application/x-www-form-urlencoded' }, body: params.toString() });
      const j = await r.json().catch(() => ({}));
      return r.ok ? Object.assign({ ok: true }, j) : { ok: false, error: j.error || ('HTTP ' + r.status) };
    } catch (e) { return { ok: false, error: String(e) }; }
  },
};

// Counters the browser test reads.
// latencyMs: server receipt of the datagram to its value written on the page; arrivalMs: to
// its arrival in the page's script (the difference is the page's own drawing).
window.gnd = { ready: false, readyMs: null, received: {}, messages: 0, latencyMs: [], arrivalMs: [], errors: [], C };

function formatValue(col, v) {
  if (v === null || v === undefined) return '-';
  if (typeof v === 'string') return v;
  let s;
  if (col.f === 'float') {
    const a = Math.abs(v);
    s = a !== 0 && (a >= 1e7 || a < 1e-4) ? v.toExponential(4) : String(Number(v.toPrecision(7)));
  } else s = String(v);
  if (col.enum && col.enum[v] !== undefined) s += ' ' + col.enum[v];
  return s;
}

function matches(filter, name, cols) {
  if (!filter) return true;
  if (name.toLowerCase().includes(filter)) return true;
  return cols.some((c) => c.n.toLowerCase().includes(filter));
}

// ---- telemetry browser ------------------------------------------------------------------
function buildCard(p) {
  const card = el('div', 'pkt'); card.dataset.name = p.name;
  const head = el('div', 'ph'); head.appendChild(el('span', '', p.name)); const age = el('span', 'age', 'never'); head.appendChild(age);
  card.appendChild(head);
  const wrap = el('div'); wrap.style.maxHeight = '230px'; wrap.style.overflow = 'auto';
  const table = el('table'); const cells = [];
  p.cols.forEach((c, i) => {
    if (c.f === 'bulk') return;
    const tr = el('tr'); const n = el('td', 'name', c.n); n.title = c.d + ' (click to plot)';
    if (c.f !== 'text') n.addEventListener('click', () => addPlot(p.name + '.' + c.n));
    const v = el('td', 'val', '-'); const u = el('td', 'unit', c.u);
    tr.append(n, v, u); table.appendChild(tr); cells.push([i, v, c]);
  });
  wrap.appendChild(table); card.appendChild(wrap);
  C.cards[p.name] = { card, age, cells };
  return card;
}

function renderTelemetryList() {
  const box = $('tlm'), filter = $('tlm-filter').value.trim().toLowerCase(), all = $('tlm-all').checked;
  box.innerHTML = '';
  C.dict.packets.forEach((p) => {
    if (!all && !C.has(p.name)) return;
    if (!matches(filter, p.name, p.cols)) return;
    const c = C.cards[p.name] ? C.cards[p.name].card : buildCard(p);
    box.appendChild(c); C.dirty.add(p.name);
  });
}

function updateCard(name, nowMs) {
  const k = C.cards[name], m = C.latest[name]; if (!k || !m || !k.card.isConnected) return false;
  k.cells.forEach(([i, td, c]) => {
    const v = m.v[i]; td.textContent = formatValue(c, v);
    if (c.min !== undefined && typeof v === 'number') td.className = 'val' + (v > c.max ? ' lim-hi' : v < c.min ? ' lim-lo' : '');
  });
  return true;
}

function refreshAges(nowMs) {
  Object.keys(C.cards).forEach((name) => {
    const k = C.cards[name]; if (!k.card.isConnected || C.rxWall[name] === undefined) return;
    const ageS = (nowMs - C.rxWall[name]) / 1000, m = C.latest[name];
    const stale = ageS > Math.max(3, 3 * (C.interval[name] || 1));
    k.card.classList.toggle('stale', stale);
    k.age.textContent = 'x' + m.c + '  t=' + m.t.toFixed(2) + ' s  ' + (ageS < 10 ? ageS.toFixed(1) : Math.round(ageS)) + ' s ago';
  });
}

// ---- plots --------------------------------------------------------------------------------
function addPlot(spec) {
  // The longest dictionary packet name that prefixes the spec: "AUTONOMY.STATUS.estimate_m[0]".
  let name = null, field = null;
  for (let i = spec.indexOf('.'); i > 0; i = spec.indexOf('.', i + 1)) { if (C.byName[spec.slice(0, i).toUpperCase()]) { name = spec.slice(0, i).toUpperCase(); field = spec.slice(i + 1); } }
  const col = name ? C.col(name, field) : undefined;
  if (!col || col.f === 'text' || col.f === 'bulk') { $('plot-add').setCustomValidity('not a numeric PACKET.field'); $('plot-add').reportValidity(); return null; }
  const s = C.plot.add(name + '.' + field, name + '.' + field, col.u);
  if (!s) return null;
  s.name = name; s.index = C.byName[name].idx[field]; s.startCount = window.gnd.received[C.byName[name].mid] || 0;
  renderChips();
  return s;
}

function renderChips() {
  const box = $('plot-series'); box.innerHTML = '';
  C.plot.series.forEach((s) => { const c = el('span', 'chip', s.label + (s.unit ? ' [' + s.unit + ']' : '') + '  ×'); c.style.color = s.color; c.title = 'remove'; c.addEventListener('click', () => { C.plot.remove(s.key); renderChips(); }); box.appendChild(c); });
}

// ---- events -------------------------------------------------------------------------------
function eventShown(e) { const app = $('ev-app').value, sev = $('ev-sev').value; return (!app || e.app === app) && (!sev || e.sev === sev); }
function eventLine(e) { const li = el('li', 'sev-' + e.sev, e.t.toFixed(3).padStart(9) + '  ' + e.sev.padEnd(8) + ' ' + e.app.padEnd(10) + String(e.id).padStart(3) + '  ' + e.text); li.title = li.textContent; return li; }
function addEvent(e, bulk) {
  C.events.push(e); if (C.events.length > 1000) C.events.shift();
  if (!C.apps.has(e.app)) { C.apps.add(e.app); const o = el('option', '', e.app); o.value = e.app; $('ev-app').appendChild(o); }
  if (bulk || !eventShown(e)) return;
  const ol = $('ev-list'), atEnd = ol.scrollTop + ol.clientHeight >= ol.scrollHeight - 4;
  ol.appendChild(eventLine(e)); while (ol.children.length > 500) ol.firstChild.remove();
  if (atEnd) ol.scrollTop = ol.scrollHeight;
}
function renderEvents() { const ol = $('ev-list'); ol.innerHTML = ''; C.events.filter(eventShown).slice(-500).forEach((e) => ol.appendChild(eventLine(e))); ol.scrollTop = ol.scrollHeight; }

// ---- stream ---------------------------------------------------------------------------------
function onTelemetry(m) {
  const p = C.byMid[m.m]; if (!p) return;
  const nowMs = Date.now();
  if (C.rxWall[p.name] !== undefined) { const dt = (nowMs - C.rxWall[p.name]) / 1000; C.interval[p.name] = C.interval[p.name] ? 0.9 * C.interval[p.name] + 0.1 * dt : dt; }
  C.latest[p.name] = m; C.rxWall[p.name] = nowMs; C.dirty.add(p.name); C.pendingRx[p.name] = m.rx;
  window.gnd.received[m.m] = (window.gnd.received[m.m] || 0) + 1;
  if (C.status && C.status.mode === 'live') { const a = window.gnd.arrivalMs; a.push(nowMs - m.rx); if (a.length > 5000) a.shift(); }
  if (!C.cards[p.name]) C.listDirty = true;
  C.plot.series.forEach((s) => { if (s.name === p.name) { const v = m.v[s.index]; C.plot.push(s, m.t, typeof v === 'number' ? v : Number(v)); } });
  Panels.onTelemetry(p.name, m);
}

function onMessage(m) {
  window.gnd.messages++;
  switch (m.k) {
    case 't': onTelemetry(m); break;
    case 'e': addEvent(m, false); break;
    case 'i': Panels.addImage(m); break;
    case 'c': Panels.logCommand(m); break;
    case 's': onStatus(m); break;
    case 'r': resetAll(); break;
    default: break;
  }
}

function onStatus(s) {
  C.status = s;
  const live = s.mode === 'live', lastRx = Math.max(0, ...Object.values(C.rxWall)), fresh = Date.now() - lastRx < 3000;
  const pill = $('link'); pill.className = 'pill ' + (fresh ? 'ok' : 'bad');
  pill.textContent = (live ? 'LIVE' : 'REPLAY') + (fresh ? '' : ' - no telemetry for ' + (lastRx ? ((Date.now() - lastRx) / 1000).toFixed(0) + ' s' : 'ever'));
  pill.title = s.link;
  $('stats').textContent = s.datagrams + ' datagrams, ' + s.images + ' images, drops: stream ' + (s.drops || 0) + ' (queue ' + s.queue + '/' + s.queue_cap + ', all consoles ' + s.drops_total + '), socket ' + s.kernel_drops + ', server ' + (s.rss_kb / 1024).toFixed(0) + ' MiB';
  $('stats').style.color = s.drops || s.kernel_drops ? 'var(--warn)' : '';
  if (!s.commanding) { ['btn-abort', 'btn-hold', 'cmd-send'].forEach((id) => { $(id).disabled = true; $(id).title = 'replay: commanding is off'; }); }
  Panels.onStatus(s);
}

function resetAll() {
  C.latest = {}; C.rxWall = {}; C.events = []; C.plot.clear(); C.map.clear(); C.height.clear(); Panels.clearImages();
  Panels.phaseHistory = []; $('phase-history').innerHTML = ''; renderEvents(); C.listDirty = true;
}

function frame() {
  const nowMs = Date.now();
  if (C.listDirty) { C.listDirty = false; renderTelemetryList(); }
  C.dirty.forEach((name) => {
    if (updateCard(name, nowMs) && C.pendingRx[name] !== undefined && C.status && C.status.mode === 'live') {
      const lat = nowMs - C.pendingRx[name], a = window.gnd.latencyMs; a.push(lat); if (a.length > 5000) a.shift();
    }
    delete C.pendingRx[name];
  });
  C.dirty.clear();
  C.plot.draw(); C.map.draw(); C.height.draw();
  if (!C.lastSlow || nowMs - C.lastSlow > 250) { C.lastSlow = nowMs; refreshAges(nowMs); Panels.renderMission(); }
  requestAnimationFrame(frame);
}

async function start() {
  const [dict, snap] = await Promise.all([fetch('/api/dict').then((r) => r.json()), fetch('/api/snapshot').then((r) => r.json())]);
  performance.mark('gnd-dict');
  C.dict = dict; C.pendingRx = {};
  dict.packets.forEach((p) => { p.idx = {}; p.cols.forEach((c, i) => { p.idx[c.n] = i; }); C.byName[p.name] = p; C.byMid[p.mid] = p; });
  // The plot picker's list of every numeric field: built when the browser is idle.
  setTimeout(() => {
    const fl = $('field-list'), frag = document.createDocumentFragment();
    dict.packets.forEach((p) => p.cols.forEach((c) => { if (c.f !== 'text' && c.f !== 'bulk') { const o = document.createElement('option'); o.value = p.name + '.' + c.n; frag.appendChild(o); } }));
    fl.appendChild(frag);
  }, 300);
  C.plot = new TimePlot($('plot')); C.map = new MapView($('map')); C.height = new HeightPlot($('height'));
  C.plot.onWindow = (w) => { $('plot-window').value = Math.round(w); };
  Panels.init(C);
  $('plot-add').addEventListener('change', (e) => { e.target.setCustomValidity(''); if (addPlot(e.target.value.trim())) e.target.value = ''; });
  $('plot-window').addEventListener('change', (e) => { C.plot.windowS = Math.max(2, Number(e.target.value) || 30); C.plot.dirty = true; });
  $('plot-pause').addEventListener('click', (e) => { C.plot.paused = !C.plot.paused; C.plot.frozenT = C.plot.latestT; e.target.textContent = C.plot.paused ? 'resume' : 'pause'; C.plot.dirty = true; });
  $('plot-clear').addEventListener('click', () => C.plot.clear());
  $('tlm-filter').addEventListener('input', renderTelemetryList); $('tlm-all').addEventListener('change', renderTelemetryList);
  $('ev-app').addEventListener('change', renderEvents); $('ev-sev').addEventListener('change', renderEvents);
  performance.mark('gnd-init');
  onStatus(snap.status);
  snap.state.latest.forEach(onTelemetry); snap.state.events.forEach((e) => addEvent(e, true)); renderEvents();
  snap.state.images.forEach((i) => Panels.addImage(i)); snap.commands.forEach((c) => Panels.logCommand(c));
  C.pendingRx = {};
  const es = new EventSource('/api/stream');
  es.onmessage = (ev) => { try { onMessage(JSON.parse(ev.data)); } catch (e) { window.gnd.errors.push(String(e)); throw e; } };
  es.onopen = () => { if (!window.gnd.ready) { window.gnd.ready = true; window.gnd.readyMs = performance.now(); } };  // ms since navigation start
  es.onerror = () => { $('link').className = 'pill bad'; $('link').textContent = 'disconnected - retrying'; };
  C.listDirty = true;
  requestAnimationFrame(frame);
}

start().catch((e) => { window.gnd.errors.push(String(e)); console.error('console start failed', e); });
