// monitor.js — the live map of `shoal monitor --web`: a plan view of the fleet over its seabed,
// a table and an event log, and steering of one selected vehicle. The wire format is described
// at the top of scenarios/cli/monitor_web.c. Plain browser JavaScript, no library.
'use strict';
(function () {
  const REC = 11;                // floats per vehicle in a snapshot
  const MAGIC = 0x33574853;      // "SHW3"
  const FLEET_KEY = 1048576;     // a vehicle's key: fleet index × this + id (ids < 2^20 here)
  // record: 0 id, 1 fleet, 2 north, 3 east, 4 depth, 5 heading, 6 u, 7 altitude, 8 status
  const TRACK_MAX = 400;         // points kept per track
  const TRACKED_MAX = 2000;      // vehicles with a track (and the selected one)
  const MISSION = ['idle', 'running', 'complete', 'aborted', 'failed', 'loitering'];
  const $ = (id) => document.getElementById(id);
  const canvas = $('map');
  const ctx = canvas.getContext('2d');

  const S = {
    scene: null, names: [], fleets: [], snap: null, n: 0, time: 0, index: new Map(),
    tracks: new Map(), selected: -1, route: [], routing: false,
    view: { n: 0, e: 0, scale: 1, fitted: false }, dirty: true,
    events: [], answers: [], answered: new Set(), token: null, snapshots: 0, bytes: 0, lastSnapWall: 0,
    frames: 0, drawMs: 0, drawTotalMs: 0, fpsWindow: [], bench: /[?&]bench=1/.test(location.search),
  };

  // ------------------------------------------------------------------ connection
  function connect() {
    const ws = new WebSocket((location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/ws');
    ws.binaryType = 'arraybuffer';
    S.ws = ws;
    ws.onmessage = (m) => (typeof m.data === 'string' ? onText(JSON.parse(m.data)) : onSnapshot(m.data));
    ws.onclose = () => { setStatus('disconnected: retrying', 'stale'); setTimeout(connect, 1000); };
  }

  function onText(o) {
    if (o.type === 'scene') onScene(o);
    else if (o.type === 'event') onEvent(o);
    else if (o.type === 'reply') onReply(o);
    else if (o.type === 'fleets') { S.fleets = o.names; searchText.clear(); S.dirty = true; }
  }

  function onScene(o) {
    S.scene = o;
    S.names = o.names || [];
    searchText.clear();
    $('scenario').textContent = o.scenario ? 'scenario ' + o.scenario : 'fleet (no --scenario: vehicles by id)';
    S.depthImage = o.world ? depthImage(o.world) : null;
    S.view.fitted = false;
    S.dirty = true;
  }

  // The scenario's names belong to the fleet that runs it (its name is the scenario's unless
  // the run was given --fleet), or to the only fleet there is.
  function nameOf(key) {
    const f = Math.floor(key / FLEET_KEY), id = key % FLEET_KEY, fl = S.fleets[f] || '';
    const mine = S.scene && (fl === S.scene.scenario || S.fleets.length <= 1);
    const base = (mine && S.names[id]) || ('id ' + id);
    return S.fleets.length > 1 ? fl + ':' + base : base;
  }
  function keyOf(fleetName, id) { const f = S.fleets.indexOf(fleetName); return (f < 0 ? 0 : f) * FLEET_KEY + id; }

  function onSnapshot(buf) {
    const dv = new DataView(buf);
    if (buf.byteLength < 24 || dv.getUint32(0, true) !== MAGIC) return;
    const n = dv.getUint32(4, true);
    if (buf.byteLength < 24 + n * REC * 4) return;
    S.time = dv.getFloat64(8, true);
    S.snap = new Float32Array(buf, 24, n * REC);
    S.n = n;
    S.snapshots++;
    S.bytes += buf.byteLength;
    S.lastSnapWall = performance.now();
    S.index.clear();
    let stale = 0;
    // Tracks: every vehicle's in a small fleet; in a large one the first few and the selected one
    // (a track is a path to stroke every frame).
    const tracked = n <= TRACKED_MAX ? n : 100;
    for (let i = 0; i < n; i++) {
      const r = i * REC, id = S.snap[r + 1] * FLEET_KEY + S.snap[r];
      S.index.set(id, i);
      if (S.snap[r + 8] >= 65536) stale++;
      if (i < tracked || id === S.selected) pushTrack(id, S.snap[r + 2], S.snap[r + 3]);
    }
    if (!S.view.fitted) fit();
    setStatus(stale === n && n > 0 ? 'STALE: the fleet stopped publishing' : 't = ' + S.time.toFixed(1) + ' s',
              stale === n && n > 0 ? 'stale' : 'live');
    S.dirty = true;
  }

  function pushTrack(id, north, east) {
    let t = S.tracks.get(id);
    if (!t) { t = { p: new Float32Array(2 * TRACK_MAX), k: 0, len: 0 }; S.tracks.set(id, t); }
    if (t.len) { // decimate: a new point only once it moved 1 m
      const j = ((t.k - 1 + TRACK_MAX) % TRACK_MAX) * 2;
      if (Math.hypot(t.p[j] - north, t.p[j + 1] - east) < 1.0) return;
    }
    t.p[2 * t.k] = north; t.p[2 * t.k + 1] = east;
    t.k = (t.k + 1) % TRACK_MAX; t.len = Math.min(t.len + 1, TRACK_MAX);
  }

  function onEvent(o) {
    o.key = keyOf(o.fleet, o.id);
    S.events.unshift(o);
    if (S.events.length > 1000) S.events.length = 1000;
    if (/^(applied|ignored|rejected)$/.test(o.kind)) {
      S.answered.add(o.key + ':' + o.seq);  // the fleet's answer can overtake the server's reply
      if (o.key === S.selected) showAnswer(o.kind + ': ' + o.text, o.kind === 'applied');
    }
    renderEvents();
  }

  function onReply(o) {
    S.answers.push(o);
    const key = S.selected >= 0 ? Math.floor(S.selected / FLEET_KEY) * FLEET_KEY + o.id : o.id;
    if (o.ok && S.answered.has(key + ':' + o.seq)) return;  // the fleet answered already
    showAnswer(o.text, o.ok);
  }

  function setStatus(text, cls) { const s = $('status'); s.textContent = text; s.className = 'status ' + (cls || ''); }

  // ------------------------------------------------------------------ view
  function resize() {
    const r = canvas.getBoundingClientRect(), d = window.devicePixelRatio || 1;
    canvas.width = Math.max(1, Math.round(r.width * d)); canvas.height = Math.max(1, Math.round(r.height * d));
    S.dpr = d; S.dirty = true;
  }

  function fit() {
    let n0 = Infinity, n1 = -Infinity, e0 = Infinity, e1 = -Infinity;
    const w = S.scene && S.scene.world;
    if (w) { n0 = w.north_m; e0 = w.east_m; n1 = n0 + w.rows * w.cell_m; e1 = e0 + w.cols * w.cell_m; }
    for (let i = 0; i < S.n; i++) {
      const r = i * REC; n0 = Math.min(n0, S.snap[r + 2]); n1 = Math.max(n1, S.snap[r + 2]);
      e0 = Math.min(e0, S.snap[r + 3]); e1 = Math.max(e1, S.snap[r + 3]);
    }
    if (!isFinite(n0)) return;
    const W = canvas.width / S.dpr, H = canvas.height / S.dpr, span = Math.max(n1 - n0, e1 - e0, 10);
    S.view = { n: (n0 + n1) / 2, e: (e0 + e1) / 2, scale: 0.9 * Math.min(W, H) / span, fitted: true };
  }

  // World (north, east, m) to CSS pixels on the canvas, and back.
  function toScreen(north, east) {
    const W = canvas.width / S.dpr, H = canvas.height / S.dpr;
    return [W / 2 + (east - S.view.e) * S.view.scale, H / 2 - (north - S.view.n) * S.view.scale];
  }
  function toWorld(x, y) {
    const W = canvas.width / S.dpr, H = canvas.height / S.dpr;
    return [S.view.n - (y - H / 2) / S.view.scale, S.view.e + (x - W / 2) / S.view.scale];
  }

  function depthImage(w) {
    const c = document.createElement('canvas'); c.width = w.cols; c.height = w.rows;
    const g = c.getContext('2d'), img = g.createImageData(w.cols, w.rows);
    let lo = Infinity, hi = -Infinity;
    for (const d of w.depth_m) if (d !== null) { lo = Math.min(lo, d); hi = Math.max(hi, d); }
    for (let r = 0; r < w.rows; r++) for (let k = 0; k < w.cols; k++) {
      const d = w.depth_m[r * w.cols + k], p = ((w.rows - 1 - r) * w.cols + k) * 4; // north up
      if (d === null) { img.data[p + 3] = 0; continue; }
      const f = hi > lo ? (d - lo) / (hi - lo) : 0.5;  // shallow light, deep dark blue
      img.data[p] = 30 + 60 * (1 - f); img.data[p + 1] = 70 + 90 * (1 - f); img.data[p + 2] = 110 + 90 * (1 - f);
      img.data[p + 3] = 255;
    }
    g.putImageData(img, 0, 0);
    return { canvas: c, w, lo, hi };
  }

  // ------------------------------------------------------------------ drawing
  function colour(status) {
    const mission = status & 7, health = (status >> 8) & 255, stale = status >= 65536;
    if (health) return '#ff5252';
    if (stale) return '#8b7a3a';
    return ['#9e9e9e', '#3fdc6a', '#58a6ff', '#ffa24d', '#ff5252', '#d2a8ff'][mission] || '#ffffff';
  }

  function draw() {
    const t0 = performance.now();
    const W = canvas.width / S.dpr, H = canvas.height / S.dpr;
    ctx.setTransform(S.dpr, 0, 0, S.dpr, 0, 0);
    ctx.fillStyle = '#0b1522'; ctx.fillRect(0, 0, W, H);
    if (S.depthImage) {
      const w = S.depthImage.w, [x0, y0] = toScreen(w.north_m + w.rows * w.cell_m, w.east_m);
      ctx.imageSmoothingEnabled = false;
      ctx.drawImage(S.depthImage.canvas, x0, y0, w.cols * w.cell_m * S.view.scale, w.rows * w.cell_m * S.view.scale);
    }
    drawMissions();
    drawTracks();
    drawVehicles(W, H);
    drawRoute();
    drawScale(W, H);
    S.drawMs = performance.now() - t0;
    S.drawTotalMs += S.drawMs;
    S.frames++;
    const now = performance.now();
    S.fpsWindow.push(now);
    while (S.fpsWindow.length && now - S.fpsWindow[0] > 2000) S.fpsWindow.shift();
  }

  function drawMissions() {
    if (!S.scene || !S.scene.missions) return;
    ctx.lineWidth = 1;
    for (const m of S.scene.missions) {
      if (m.polygon.length) {
        ctx.strokeStyle = 'rgba(255,255,255,0.55)'; ctx.setLineDash([6, 4]); ctx.beginPath();
        m.polygon.forEach((p, i) => { const [x, y] = toScreen(p[0], p[1]); i ? ctx.lineTo(x, y) : ctx.moveTo(x, y); });
        ctx.closePath(); ctx.stroke(); ctx.setLineDash([]);
        const [x, y] = toScreen(m.polygon[0][0], m.polygon[0][1]);
        ctx.fillStyle = 'rgba(255,255,255,0.7)'; ctx.fillText(m.group + ' (' + m.type + ')', x + 4, y - 4);
      }
      ctx.fillStyle = '#e3b341';
      for (const p of m.waypoints) { const [x, y] = toScreen(p[0], p[1]); ctx.fillRect(x - 2, y - 2, 4, 4); }
    }
  }

  function drawTracks() {
    ctx.lineWidth = 1;
    for (const [id, t] of S.tracks) {
      if (t.len < 2) continue;
      ctx.strokeStyle = id === S.selected ? 'rgba(255,255,255,0.9)' : 'rgba(200,220,255,0.35)';
      ctx.beginPath();
      for (let q = 0; q < t.len; q++) {
        const j = ((t.k - t.len + q + TRACK_MAX) % TRACK_MAX) * 2, [x, y] = toScreen(t.p[j], t.p[j + 1]);
        q ? ctx.lineTo(x, y) : ctx.moveTo(x, y);
      }
      ctx.stroke();
    }
  }

  // A large fleet: 3 × 3 device pixels per vehicle written straight into an image (no path to
  // build and fill: 10^5 vehicles in a few ms), composited over the map.
  const RGB = {};
  function rgbOf(c) { let v = RGB[c]; if (!v) { v = [parseInt(c.slice(1, 3), 16), parseInt(c.slice(3, 5), 16), parseInt(c.slice(5, 7), 16)]; RGB[c] = v; } return v; }
  let dots = null, dotsCtx = null, dotsImg = null;
  function drawDots(W, H, sc, cx, cy) {
    const d = S.dpr, w = canvas.width, h = canvas.height;
    if (!dots || dots.width !== w || dots.height !== h) {
      dots = document.createElement('canvas'); dots.width = w; dots.height = h;
      dotsCtx = dots.getContext('2d'); dotsImg = dotsCtx.createImageData(w, h);
    }
    const px = new Uint32Array(dotsImg.data.buffer);
    px.fill(0);
    const snap = S.snap, n = S.n;
    for (let i = 0; i < n; i++) {
      const r = i * REC, x = Math.round((cx + snap[r + 3] * sc) * d), y = Math.round((cy - snap[r + 2] * sc) * d);
      if (x < 1 || y < 1 || x >= w - 1 || y >= h - 1) continue;
      const c = rgbOf(colour(snap[r + 8])), v = (255 << 24) | (c[2] << 16) | (c[1] << 8) | c[0];
      for (let dy = -1; dy <= 1; dy++) { const o = (y + dy) * w + x; px[o - 1] = v; px[o] = v; px[o + 1] = v; }
    }
    dotsCtx.putImageData(dotsImg, 0, 0);
    ctx.save(); ctx.setTransform(1, 0, 0, 1, 0, 0); ctx.drawImage(dots, 0, 0); ctx.restore();
  }

  function drawVehicles(W, H) {
    if (!S.snap) return;
    const many = S.n > 3000, snap = S.snap, n = S.n;
    const size = many ? 1.5 : 7;
    // The world → screen transform inlined (no array per vehicle: 10^5 of them each frame).
    const sc = S.view.scale, cx = W / 2 - S.view.e * sc, cy = H / 2 + S.view.n * sc;
    if (many) { drawDots(W, H, sc, cx, cy); } else {
    const groups = new Map();  // colour -> indices of the vehicles drawn in it
    for (let i = 0; i < n; i++) {
      const r = i * REC, x = cx + snap[r + 3] * sc, y = cy - snap[r + 2] * sc;
      if (x < -10 || y < -10 || x > W + 10 || y > H + 10) continue;
      const c = colour(snap[r + 8]);
      let l = groups.get(c); if (!l) { l = []; groups.set(c, l); }
      l.push(i);
    }
    for (const [c, l] of groups) {
      ctx.fillStyle = c; ctx.beginPath();
      for (const i of l) {
        const r = i * REC, x = cx + snap[r + 3] * sc, y = cy - snap[r + 2] * sc;
        if (many) { ctx.rect(x - size, y - size, 2 * size, 2 * size); continue; }
        const hd = snap[r + 5], s = Math.sin(hd), co = Math.cos(hd);  // heading: clockwise from north
        const fx = s, fy = -co, rx = co, ry = s;                      // forward, starboard on screen
        ctx.moveTo(x + fx * size * 1.4, y + fy * size * 1.4);
        ctx.lineTo(x - fx * size + rx * size * 0.7, y - fy * size + ry * size * 0.7);
        ctx.lineTo(x - fx * size * 0.5, y - fy * size * 0.5);
        ctx.lineTo(x - fx * size - rx * size * 0.7, y - fy * size - ry * size * 0.7);
        ctx.closePath();
      }
      ctx.fill();
    }
    }
    if (!many && n <= 200) {
      ctx.fillStyle = '#d6dde6';
      for (let i = 0; i < n; i++) {
        const r = i * REC, x = cx + snap[r + 3] * sc, y = cy - snap[r + 2] * sc;
        ctx.fillText(nameOf(snap[r + 1] * FLEET_KEY + snap[r]), x + 9, y + 3);
      }
    }
    const i = S.index.get(S.selected);
    if (i !== undefined) {
      const r = i * REC, [x, y] = toScreen(snap[r + 2], snap[r + 3]);
      ctx.strokeStyle = '#ffffff'; ctx.lineWidth = 2; ctx.beginPath(); ctx.arc(x, y, 12, 0, 2 * Math.PI); ctx.stroke();
    }
  }

  function drawRoute() {
    if (!S.route.length) return;
    ctx.strokeStyle = '#e3b341'; ctx.lineWidth = 1.5; ctx.setLineDash([3, 3]); ctx.beginPath();
    const i = S.index.get(S.selected);
    if (i !== undefined) { const [x, y] = toScreen(S.snap[i * REC + 2], S.snap[i * REC + 3]); ctx.moveTo(x, y); }
    S.route.forEach((p, k) => { const [x, y] = toScreen(p[0], p[1]); (k || i !== undefined) ? ctx.lineTo(x, y) : ctx.moveTo(x, y); });
    ctx.stroke(); ctx.setLineDash([]);
    ctx.fillStyle = '#e3b341';
    S.route.forEach((p, k) => { const [x, y] = toScreen(p[0], p[1]); ctx.beginPath(); ctx.arc(x, y, 4, 0, 7); ctx.fill(); ctx.fillText(String(k + 1), x + 6, y - 6); });
  }

  function drawScale(W, H) {
    // A scale bar of a round length near 120 px, and a north arrow.
    const target = 120 / S.view.scale, p = Math.pow(10, Math.floor(Math.log10(target)));
    const len = [1, 2, 5, 10].map((k) => k * p).filter((v) => v <= target).pop() || p;
    const px = len * S.view.scale, x0 = 16, y0 = H - 20;
    ctx.strokeStyle = '#ffffff'; ctx.fillStyle = '#ffffff'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x0 + px, y0); ctx.moveTo(x0, y0 - 5); ctx.lineTo(x0, y0 + 5);
    ctx.moveTo(x0 + px, y0 - 5); ctx.lineTo(x0 + px, y0 + 5); ctx.stroke();
    ctx.fillText(len >= 1000 ? (len / 1000) + ' km' : len + ' m', x0 + px / 2 - 12, y0 - 8);
    const ax = W - 30, ay = 50;
    ctx.beginPath(); ctx.moveTo(ax, ay - 22); ctx.lineTo(ax - 8, ay); ctx.lineTo(ax, ay - 6); ctx.lineTo(ax + 8, ay); ctx.closePath(); ctx.fill();
    ctx.fillText('N', ax - 4, ay + 14);
  }

  function frame() {
    if (S.dirty || S.bench) { S.dirty = false; draw(); }
    requestAnimationFrame(frame);
  }

  // ------------------------------------------------------------------ table and events
  // The navigation error |estimate − truth| and the estimate's 1-σ, where the vehicle navigates
  // by an estimate (NaN on the wire otherwise: '—').
  function navText(err, sigma) {
    return Number.isNaN(err) ? '—' : err.toFixed(2) + ' ± ' + (Number.isNaN(sigma) ? '?' : sigma.toFixed(2));
  }

  function rowText(i) {
    const r = i * REC, s = S.snap, st = s[r + 8];
    const mission = MISSION[st & 7] || String(st & 7), health = (st >> 8) & 255;
    return [nameOf(s[r + 1] * FLEET_KEY + s[r]), S.fleets[s[r + 1]] || '', mission, s[r + 4].toFixed(1),
            s[r + 7] < 0 ? '—' : s[r + 7].toFixed(1),
            s[r + 6].toFixed(2), ((s[r + 5] * 180 / Math.PI + 360) % 360).toFixed(0),
            health ? 'FLAG ' + health : 'ok', navText(s[r + 9], s[r + 10]), st >= 65536 ? 'STALE' : ''];
  }

  // The filter's text of a vehicle (name, fleet), cached: formatting 10^5 rows four times a
  // second would take the page's whole main thread.
  const searchText = new Map();
  function searchOf(key, mission) {
    let t = searchText.get(key);
    if (t === undefined) { t = (nameOf(key) + ' ' + (S.fleets[Math.floor(key / FLEET_KEY)] || '')).toLowerCase(); searchText.set(key, t); }
    return t + ' ' + mission;
  }

  function renderTable() {
    if (!S.snap) return;
    const f = $('filter').value.trim().toLowerCase(), body = $('table').tBodies[0], snap = S.snap;
    let match = 0;
    const rows = [];
    const counts = {};
    for (let i = 0; i < S.n; i++) {
      const r = i * REC, st = snap[r + 8], mission = MISSION[st & 7] || String(st & 7);
      counts[mission] = (counts[mission] || 0) + 1;
      if (f && !searchOf(snap[r + 1] * FLEET_KEY + snap[r], mission + (st >= 65536 ? ' stale' : '')).includes(f)) continue;
      match++;
      if (rows.length < 200) rows.push(i);
    }
    body.textContent = '';
    for (const i of rows) {
      const tr = document.createElement('tr'), id = snap[i * REC + 1] * FLEET_KEY + snap[i * REC];
      tr.dataset.id = id;
      if (id === S.selected) tr.className = 'sel';
      if (snap[i * REC + 8] >= 65536) tr.classList.add('stale');
      for (const c of rowText(i)) { const td = document.createElement('td'); td.textContent = c; tr.appendChild(td); }
      body.appendChild(tr);
    }
    $('counts').textContent = S.n + ' vehicles · ' + Object.entries(counts).map(([k, v]) => v + ' ' + k).join(' · ');
    $('tablefoot').textContent = match > rows.length ? 'showing ' + rows.length + ' of ' + match + ' (filter to narrow)' : match + ' shown';
  }

  function renderEvents() {
    const f = $('evfilter').value.trim().toLowerCase(), body = $('events').tBodies[0];
    body.textContent = '';
    let k = 0;
    for (const e of S.events) {
      const who = e.name || nameOf(e.key);
      const line = e.t.toFixed(1) + ' s  ' + who + '  ' + e.kind + (e.text ? ': ' + e.text : '');
      if (f && !line.toLowerCase().includes(f)) continue;
      const tr = document.createElement('tr'), td = document.createElement('td');
      td.textContent = line; tr.dataset.id = e.key; tr.appendChild(td); body.appendChild(tr);
      if (++k >= 300) break;
    }
  }

  // ------------------------------------------------------------------ selection and steering
  function select(id) {
    S.selected = id; S.route = []; updateRouteInfo();
    $('selname').textContent = id >= 0 ? nameOf(id) + ' (id ' + (id % FLEET_KEY) + ')' : '(select a vehicle)';
    if (id >= 0 && !S.tracks.has(id)) S.tracks.set(id, { p: new Float32Array(2 * TRACK_MAX), k: 0, len: 0 });
    S.dirty = true; renderTable();
  }

  function nearest(x, y) {
    let best = -1, bd = 10;
    for (let i = 0; i < S.n; i++) {
      const r = i * REC, [sx, sy] = toScreen(S.snap[r + 2], S.snap[r + 3]), d = Math.hypot(sx - x, sy - y);
      if (d < bd) { bd = d; best = S.snap[r + 1] * FLEET_KEY + S.snap[r]; }
    }
    return best;
  }

  function showAnswer(text, ok) { const a = $('answer'); a.textContent = text; a.className = 'row answer ' + (ok ? 'ok' : 'bad'); }

  function send(fields) {
    if (S.selected < 0) { showAnswer('select a vehicle first', false); return; }
    if (S.scene && S.scene.steer === 'token' && !S.token) {
      S.token = window.prompt('This map is served off loopback: the steering token shoal monitor printed') || '';
    }
    const msg = Object.assign({ type: 'command', fleet: S.fleets[Math.floor(S.selected / FLEET_KEY)] || '',
                                id: S.selected % FLEET_KEY }, fields);
    if (S.token) msg.token = S.token;
    S.ws.send(JSON.stringify(msg));
    showAnswer('sent…', true);
  }

  function numberIn(id) {
    const v = $(id).value.trim();
    return v === '' ? NaN : Number(v);
  }

  function updateRouteInfo() {
    $('sendroute').disabled = !S.route.length;
    $('routeinfo').textContent = S.route.length ? S.route.length + ' waypoint(s) at depth ' + routeDepth().toFixed(1) + ' m' : '';
  }

  function routeDepth() {
    const d = numberIn('depth');
    if (isFinite(d)) return d;
    const i = S.index.get(S.selected);
    return i === undefined ? 5 : Math.max(0, S.snap[i * REC + 4]);
  }

  // ------------------------------------------------------------------ input
  let drag = null;
  canvas.addEventListener('mousedown', (ev) => { drag = { x: ev.offsetX, y: ev.offsetY, moved: false }; });
  canvas.addEventListener('mousemove', (ev) => {
    const [n, e] = toWorld(ev.offsetX, ev.offsetY);
    let text = 'N ' + n.toFixed(1) + ' m  E ' + e.toFixed(1) + ' m';
    const o = S.scene && S.scene.origin;
    if (o) {
      const lat = o.lat_deg + o.dlat_dn * n + o.dlat_de * e, lon = o.lon_deg + o.dlon_dn * n + o.dlon_de * e;
      text += '   ' + Math.abs(lat).toFixed(6) + '° ' + (lat >= 0 ? 'N' : 'S') + '  ' + Math.abs(lon).toFixed(6) + '° ' + (lon >= 0 ? 'E' : 'W');
    }
    $('cursor').textContent = text;
    if (drag) {
      const dx = ev.offsetX - drag.x, dy = ev.offsetY - drag.y;
      if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
      if (drag.moved) {
        S.view.e -= dx / S.view.scale; S.view.n += dy / S.view.scale;
        drag.x = ev.offsetX; drag.y = ev.offsetY; S.dirty = true;
      }
    }
  });
  canvas.addEventListener('mouseup', (ev) => {
    const moved = drag && drag.moved; drag = null;
    if (moved) return;
    if (S.routing && S.selected >= 0) {
      const [n, e] = toWorld(ev.offsetX, ev.offsetY);
      S.route.push([n, e]); updateRouteInfo(); S.dirty = true; return;
    }
    const id = nearest(ev.offsetX, ev.offsetY);
    if (id >= 0) select(id);
  });
  canvas.addEventListener('wheel', (ev) => {
    ev.preventDefault();
    const [n, e] = toWorld(ev.offsetX, ev.offsetY), k = Math.exp(-ev.deltaY * 0.0015);
    S.view.scale *= k;
    const [n2, e2] = toWorld(ev.offsetX, ev.offsetY);
    S.view.n += n - n2; S.view.e += e - e2; S.dirty = true;
  }, { passive: false });
  $('table').addEventListener('click', (ev) => { const tr = ev.target.closest('tr'); if (tr && tr.dataset.id) select(Number(tr.dataset.id)); });
  $('events').addEventListener('click', (ev) => { const tr = ev.target.closest('tr'); if (tr && tr.dataset.id) select(Number(tr.dataset.id)); });
  $('filter').addEventListener('input', renderTable);
  $('evfilter').addEventListener('input', renderEvents);
  $('route').addEventListener('click', () => { S.routing = !S.routing; $('route').classList.toggle('on', S.routing); });
  $('clearroute').addEventListener('click', () => { S.route = []; updateRouteInfo(); S.dirty = true; });
  $('sendroute').addEventListener('click', () => {
    const d = routeDepth();
    send({ waypoints: S.route.map((p) => [p[0], p[1], d]) });
    S.routing = false; $('route').classList.remove('on');
  });
  document.querySelectorAll('button[data-set]').forEach((b) => b.addEventListener('click', () => {
    const k = b.dataset.set, src = k === 'heading_deg' ? 'heading' : k, v = numberIn(src);
    if (!isFinite(v)) { showAnswer(src + ': type a number first', false); return; }
    send({ [k]: v });
  }));
  $('abort').addEventListener('click', () => send({ abort: true }));
  $('resume').addEventListener('click', () => send({ resume: true }));
  window.addEventListener('resize', resize);

  // What a test (or a curious operator at the console) can read.
  window.shoalMon = {
    state: S, toScreen, toWorld, select, nameOf,
    // Draw now, from the snapshot held at this instant (the animation frame may be pending).
    redraw: () => { S.dirty = false; draw(); },
    fps: () => (S.fpsWindow.length > 1 ? (S.fpsWindow.length - 1) * 1000 / (S.fpsWindow[S.fpsWindow.length - 1] - S.fpsWindow[0]) : 0),
    keyOf,
    vehicle: (key) => { const i = S.index.get(key); if (i === undefined) return null; const r = i * REC;
      return { key, id: S.snap[r], fleet: S.fleets[S.snap[r + 1]], name: nameOf(key), north: S.snap[r + 2],
               east: S.snap[r + 3], depth: S.snap[r + 4], heading: S.snap[r + 5], status: S.snap[r + 8],
               navErr: Number.isNaN(S.snap[r + 9]) ? null : S.snap[r + 9],
               navSigma: Number.isNaN(S.snap[r + 10]) ? null : S.snap[r + 10],
               screen: toScreen(S.snap[r + 2], S.snap[r + 3]) }; },
    keys: () => Array.from(S.index.keys()),
  };

  resize();
  connect();
  setInterval(renderTable, 250);
  requestAnimationFrame(frame);
})();
