// Console panels: mission, camera, commanding (form, tables, abort/hold), replay bar.
// Each panel reads telemetry by dictionary names through the core (console.js).
'use strict';

const $ = (id) => document.getElementById(id);
function el(tag, cls, text) { const e = document.createElement(tag); if (cls) e.className = cls; if (text !== undefined) e.textContent = text; return e; }

const Panels = {
  init(C) {
    this.C = C;
    this.phaseHistory = [];
    this.visionPrev = null;
    this.images = [];
    this.camPinned = false;
    this.initCommanding(C);
    this.initCamera(C);
    this.initReplay(C);
  },

  // ---- mission ------------------------------------------------------------------------
  // A value with its dictionary label; a field without labels borrows those of the same
  // field in `also` (AUTONOMY.HK's mode reads with AUTONOMY.STATUS's list).
  label(pkt, field, also) {
    const C = this.C, v = C.val(pkt, field); if (v === undefined) return undefined;
    let col = C.col(pkt, field); if ((!col || !col.enum) && also) col = C.col(also, field);
    return col && col.enum && col.enum[v] !== undefined ? col.enum[v] : String(v);
  },
  bitsText(pkt, field) {
    const C = this.C, v = C.val(pkt, field), col = C.col(pkt, field);
    if (v === undefined || !col || !col.bits) return undefined;
    const on = Object.keys(col.bits).filter((b) => (Number(v) >> Number(b)) & 1).map((b) => col.bits[b]);
    return on.length ? on.join(', ') : 'none';
  },
  notePhase(mode, t) {
    const last = this.phaseHistory[this.phaseHistory.length - 1];
    if (mode === undefined || (last && last.mode === mode)) return;
    this.phaseHistory.push({ mode, t });
    if (this.phaseHistory.length > 200) this.phaseHistory.shift();
    const ol = $('phase-history'); ol.innerHTML = '';
    this.phaseHistory.forEach((p) => { ol.appendChild(el('li', '', p.t.toFixed(1) + ' s  ' + p.mode)); });
    ol.scrollTop = ol.scrollHeight;
  },
  onTelemetry(name, msg) {
    const C = this.C;
    if (name === 'AUTONOMY.STATUS' || name === 'AUTONOMY.HK') this.notePhase(this.label(name, 'mode', 'AUTONOMY.STATUS'), msg.t);
    if (name === 'POSE.STATE') {
      const x = C.val(name, 'position_m[0]'), y = C.val(name, 'position_m[1]'), z = C.val(name, 'position_m[2]');
      if (x !== undefined) { C.map.track.push(x, y); C.height.z.push(msg.t, z); C.map.dirty = C.height.dirty = true; }
    }
    if (name === 'VISION.WAYPOINT' && C.val(name, 'valid') === 1) {
      C.map.waypoints.push(C.val(name, 'waypoint_m[0]'), C.val(name, 'waypoint_m[1]'));
      C.height.wz.push(msg.t, C.val(name, 'waypoint_m[2]')); C.map.dirty = C.height.dirty = true;
    }
    if (name === 'AUTONOMY.STATUS') {
      const e = [0, 1, 2].map((i) => C.val(name, 'estimate_m[' + i + ']')), f = [0, 1, 2].map((i) => C.val(name, 'final_m[' + i + ']'));
      if (C.val(name, 'waypoints') > 0) { C.map.estimate = e; C.map.cov = [0, 1, 2].map((i) => C.val(name, 'cov_xy_m2[' + i + ']')); C.height.ez.push(msg.t, e[2]); }
      const flags = C.val(name, 'flags'), col = C.col(name, 'flags');
      const finalBit = col && col.bits ? Object.keys(col.bits).find((b) => /final estimate/.test(col.bits[b])) : undefined;
      if (finalBit !== undefined && (flags >> Number(finalBit)) & 1) C.map.final = f;
      C.map.dirty = C.height.dirty = true;
    }
  },
  renderMission() {
    const C = this.C, rows = [];
    const add = (k, v) => { if (v !== undefined && v !== null && v !== '') rows.push([k, v]); };
    const st = C.has('AUTONOMY.STATUS') ? 'AUTONOMY.STATUS' : 'AUTONOMY.HK';
    const mode = this.label(st, 'mode', 'AUTONOMY.STATUS');
    $('phase').textContent = mode || '-';
    $('phase').className = 'phase' + (/abort|emergency/.test(mode || '') ? ' alarm' : /motors_off|ingress_done/.test(mode || '') ? ' done' : '');
    const tin = C.val('AUTONOMY.STATUS', 'time_in_mode_s');
    $('phase-time').textContent = tin !== undefined ? 'for ' + tin.toFixed(1) + ' s' : '';
    add('mission', this.label('AUTONOMY.STATUS', 'mission'));
    add('outcome', this.label(st, 'outcome', 'AUTONOMY.STATUS'));
    add('flags', this.bitsText('AUTONOMY.STATUS', 'flags'));
    const wr = C.val('AUTONOMY.HK', 'waypoints_received'), wi = C.val('AUTONOMY.HK', 'waypoints_ignored');
    if (wr !== undefined) add('waypoints received / ignored', wr + ' / ' + wi);
    add('waypoints used (status)', C.val('AUTONOMY.STATUS', 'waypoints'));
    const why = ['too_old', 'no_size', 'out_of_range', 'unsteady', 'fast', 'aside', 'vantage_full']
      .map((r) => [r, C.val('AUTONOMY.HK', 'waypoints_' + r)]).filter((p) => p[1]).map((p) => p[0] + ' ' + p[1]);
    if (wr !== undefined) add('ignored because', why.length ? why.join(', ') : 'none');
    const armed = C.val('TOUCHDOWN.STATUS', 'armed'), fired = C.val('TOUCHDOWN.STATUS', 'fired');
    if (armed !== undefined) add('touchdown monitor', (armed ? 'ARMED' : 'disarmed') + (fired ? ', FIRED' : '') + (C.val('TOUCHDOWN.STATUS', 'motor_cut') ? ', motors cut' : ''));
    else if (C.has('TOUCHDOWN.HK')) add('touchdown detections / arms', C.val('TOUCHDOWN.HK', 'detections') + ' / ' + C.val('TOUCHDOWN.HK', 'arm_count'));
    const fl = C.val('AUTONOMY.STATUS', 'flags'), flc = C.col('AUTONOMY.STATUS', 'flags');
    const mb = flc && flc.bits ? Object.keys(flc.bits).find((b) => flc.bits[b] === 'motors') : undefined;
    if (C.has('DRIVERS.HK')) add('motors', C.val('DRIVERS.HK', 'motor_armed') ? 'ARMED' : 'safe');
    else if (mb !== undefined && fl !== undefined) add('motors', (fl >> Number(mb)) & 1 ? 'ON' : 'off');
    if (C.has('CONTROL.HK')) add('motor arms / cuts', C.val('CONTROL.HK', 'motor_arms') + ' / ' + C.val('CONTROL.HK', 'motor_cuts'));
    const vp = C.latest['VISION.HK'];
    if (vp) {
      const n = C.val('VISION.HK', 'frames_processed'), t = vp.t;
      if (this.visionPrev && t > this.visionPrev.t) this.visionRate = (n - this.visionPrev.n) / (t - this.visionPrev.t);
      if (!this.visionPrev || t !== this.visionPrev.t) this.visionPrev = { n, t };
      add('vision', (this.visionRate !== undefined ? this.visionRate.toFixed(1) + ' frames/s, ' : '') + this.label('VISION.HK', 'mode') + (C.val('VISION.HK', 'active') ? ', active' : ', idle'));
      add('vision valid / processed', C.val('VISION.HK', 'waypoints_valid') + ' / ' + n);
      const rej = C.col('VISION.HK', 'reject_counts[0]') ? Array.from({ length: 15 }, (_, i) => C.val('VISION.HK', 'reject_counts[' + i + ']')) : [];
      const kinds = rej.map((v, i) => (v ? '#' + i + ' ' + v : '')).filter(Boolean);
      add('vision rejects by kind', kinds.length ? kinds.join(', ') : 'none');
    }
    const wp = C.latest['VISION.WAYPOINT'];
    if (wp) add('last waypoint', C.val('VISION.WAYPOINT', 'valid') ? 'valid, quality ' + Number(C.val('VISION.WAYPOINT', 'quality')).toFixed(2) : 'rejected (reason ' + C.val('VISION.WAYPOINT', 'reject_reason') + ')');
    const body = $('mission-body'); body.innerHTML = '';
    if (!rows.length) body.appendChild(el('div', 'muted', 'no autonomy telemetry yet'));
    rows.forEach(([k, v]) => { body.appendChild(el('div', 'k', k)); body.appendChild(el('div', 'v', String(v))); });
  },

  // ---- camera -------------------------------------------------------------------------
  initCamera(C) {
    $('cam-slider').addEventListener('input', (e) => { const i = Number(e.target.value); this.camPinned = i < this.images.length - 1; this.showImage(i); });
    $('cam-img').addEventListener('error', () => { $('cam-info').textContent = 'image no longer kept'; });
  },
  addImage(m) {
    this.images.push(m);
    if (this.images.length > this.C.imagesKept) this.images.shift();
    const s = $('cam-slider'); s.max = String(this.images.length - 1);
    if (!this.camPinned) { s.value = s.max; this.showImage(this.images.length - 1); }
  },
  showImage(i) {
    const m = this.images[i]; if (!m) return;
    $('cam-img').src = this.C.url('/api/image/' + m.n);
    $('cam-info').textContent = m.src + ' #' + m.id + ' at ' + m.t.toFixed(2) + ' s, ' + (m.bytes / 1024).toFixed(1) + ' KiB (' + (i + 1) + '/' + this.images.length + ')';
  },
  clearImages() { this.images = []; $('cam-slider').max = '0'; $('cam-img').removeAttribute('src'); },

  // ---- commanding ---------------------------------------------------------------------
  initCommanding(C) {
    const list = $('cmd-list');
    C.dict.commands.forEach((c) => { const o = el('option'); o.value = c.name; list.appendChild(o); });
    $('cmd-name').addEventListener('input', () => this.buildArgs());
    $('cmd-form').addEventListener('submit', (e) => { e.preventDefault(); this.sendForm(); });
    $('tbl-form').addEventListener('submit', (e) => { e.preventDefault(); this.sendTable(); });
    const op = $('operator'); op.value = localStorage.getItem('gnd.operator') || '';
    op.addEventListener('change', () => localStorage.setItem('gnd.operator', op.value.trim()));
    const safety = (id, name) => { const b = $(id); if (!name) { b.disabled = true; b.title = 'no such command in the dictionary'; return; } b.title = name; b.addEventListener('click', () => this.send(name, [])); };
    safety('btn-abort', C.dict.abort); safety('btn-hold', C.dict.hold);
  },
  command() { return this.C.dict.commands.find((c) => c.name === $('cmd-name').value.trim().toUpperCase()); },
  buildArgs() {
    const c = this.command(), box = $('cmd-args'); box.innerHTML = ''; $('cmd-error').textContent = '';
    $('cmd-desc').textContent = c ? c.desc + (c.args.length ? '' : ' (no arguments)') : '';
    if (!c) return;
    c.args.forEach((a) => {
      box.appendChild(el('label', '', a.n));
      const i = el('input'); i.dataset.arg = a.n; i.placeholder = a.type + (a.count > 1 ? '[' + a.count + ']' : ''); box.appendChild(i);
      box.appendChild(el('div', 'hint', a.range + (a.d ? ' - ' + a.d : '')));
    });
  },
  // The same checks gnd cmd makes (the server repeats them): count, integer, range.
  validate(a, text) {
    if (a.text) return text.length < a.count ? '' : 'at most ' + (a.count - 1) + ' characters';
    const parts = text.split(',');
    if (parts.length !== a.count) return 'expects ' + a.count + (a.count === 1 ? ' value' : ' comma-separated values');
    for (const p of parts) {
      const v = Number(p);
      if (p.trim() === '' || !Number.isFinite(v)) return "'" + p + "' is not a number";
      if (a.int && !Number.isInteger(v)) return "'" + p + "' is not an integer";
      if (a.min !== undefined && (v < a.min || v > a.max)) return p + ' is out of range [' + a.min + ', ' + a.max + '] ' + a.u;
    }
    return '';
  },
  sendForm() {
    const c = this.command(); if (!c) { $('cmd-error').textContent = 'unknown command'; return; }
    const args = [];
    for (const a of c.args) {
      const input = document.querySelector('#cmd-args input[data-arg="' + a.n + '"]'), err = this.validate(a, input.value);
      input.classList.toggle('bad', !!err);
      if (err) { $('cmd-error').textContent = a.n + ': ' + err; return; }
      args.push(a.n + '=' + input.value);
    }
    this.send(c.name, args);
  },
  operator() {
    const op = $('operator').value.trim();
    if (!op) { $('operator').focus(); this.C.note('enter your operator name first (it goes in the command log)'); }
    return op;
  },
  async send(name, args) {
    const op = this.operator(); if (!op) return;
    const p = new URLSearchParams(); p.append('operator', op); p.append('name', name); args.forEach((a) => p.append('arg', a));
    const r = await this.C.post('/api/cmd', p);
    $('cmd-error').textContent = r.ok ? '' : r.error;
    if (!r.ok) this.logCommand({ id: 0, at: new Date().toISOString(), who: op, what: name + ' ' + args.join(' '), state: 'NOT SENT', text: r.error });
  },
  async sendTable() {
    const op = this.operator(); if (!op) return;
    const p = new URLSearchParams({ operator: op, action: $('tbl-action').value, app: $('tbl-app').value.trim(), file: $('tbl-file').value.trim() });
    const r = await this.C.post('/api/table', p);
    if (!r.ok) this.logCommand({ id: 0, at: new Date().toISOString(), who: op, what: 'table ' + p.get('action') + ' ' + p.get('app'), state: 'NOT SENT', text: r.error });
  },
  logCommand(m) {
    const ol = $('cmd-log'); let li = m.id ? ol.querySelector('li[data-id="' + m.id + '"]') : null;
    if (!li) { li = el('li'); if (m.id) li.dataset.id = m.id; ol.prepend(li); }
    li.className = 'st-' + m.state.replace(' ', '.');
    li.textContent = m.at.slice(11, 19) + ' ' + m.state + '  ' + m.what + '  (' + m.who + ')  ' + m.text;
    li.title = li.textContent;
    while (ol.children.length > 100) ol.lastChild.remove();
  },

  // ---- replay -------------------------------------------------------------------------
  initReplay(C) {
    $('rp-play').addEventListener('click', () => { const playing = $('rp-play').textContent === 'pause'; this.replay(playing ? 'pause' : 'play', 0); });
    $('rp-speed').addEventListener('change', (e) => this.replay('speed', Number(e.target.value)));
    $('rp-slider').addEventListener('change', (e) => this.replay('seek', Number(e.target.value) / 1000 * (this.replayDur || 0)));
  },
  async replay(action, value) {
    const op = $('operator').value.trim() || 'replay';
    await this.C.post('/api/replay', new URLSearchParams({ operator: op, action, value: String(value) }));
  },
  onStatus(s) {
    if (!s.replay) return;
    $('replay').hidden = false; this.replayDur = s.replay.dur_s;
    $('rp-play').textContent = s.replay.paused ? 'play' : 'pause';
    if (document.activeElement !== $('rp-slider')) $('rp-slider').value = String(Math.round(s.replay.pos_s / Math.max(1e-9, s.replay.dur_s) * 1000));
    $('rp-time').textContent = s.replay.pos_s.toFixed(1) + ' / ' + s.replay.dur_s.toFixed(1) + ' s  x' + s.replay.speed;
  },
};
