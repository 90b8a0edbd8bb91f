// wbl replay page (written by sim/run/src/replay_html.cpp, which embeds this file): draws a finished run from the
// JSON in <script id="wbl-data"> on two canvases, a top-down view of W and a 3-D orbit view, with a timeline.
// Plain browser JavaScript, no libraries, loads nothing. Frames are the run's log decimated to frame_period; the
// arm points are the project's forward kinematics evaluated when the report was written (W, metres):
// [arm base R, link1..link7, flange, hand TCP]. window.wblReplay is the page's interface for tests.
'use strict';
(function () {
  const D = JSON.parse(document.getElementById('wbl-data').textContent);
  const F = D.frames;
  const N = F.t.length;
  const ARM_POINTS = D.arm_points;  // the arm base R, link1..link7, flange, hand TCP
  const C = {  // colours (Okabe-Ito palette where it matters); the base colour is unique on the page
    base: '#e69f00', baseEdge: '#8a5a00', link: '#d9d9d9', linkEdge: '#3a3a3a', ee: '#0072b2', ref: '#7a7a7a',
    object: '#009e73', table: '#e8dcc8', tableEdge: '#a08060', wall: '#9aa0a6', floor: '#ffffff', grid: '#e6e6e6',
    place: '#555555', moves: ['#cc79a7', '#d55e00', '#56b4e9', '#8c564b', '#f0e442', '#2ca02c'],
  };
  const moveColour = (m) => (m <= 0 ? C.place : C.moves[(m - 1) % C.moves.length]);
  let index = 0;        // shown frame
  let playing = false;
  let speed = 1;
  let simTime = 0;      // [s] while playing

  // ---- DOM ----
  const el = (tag, attrs, parent, text) => {
    const e = document.createElement(tag);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  };
  const header = el('header', {}, document.body);
  el('h1', {}, header, 'wbl replay: ' + D.scenario);
  el('span', { class: 'result ' + (D.result === 'PASS' ? 'pass' : 'fail') }, header, D.result);
  el('span', { class: 'rmse' }, header,
     'RMSE EE position (' + D.rmse.ee.map((v) => v.toFixed(3)).join(', ') + ') m, base (' +
     D.rmse.base.map((v) => v.toFixed(3)).join(', ') + ') m, m, rad');
  if (D.description) el('span', { class: 'rmse' }, header, D.description);
  const main = el('main', {}, document.body);
  if (D.failures.length) el('div', { class: 'failures' }, main, 'Failed checks: ' + D.failures.join('; '));
  const views = el('div', { class: 'views' }, main);
  const figTop = el('figure', {}, views);
  const topCanvas = el('canvas', { id: 'top', width: 600, height: 450 }, figTop);
  el('figcaption', {}, figTop, 'Top-down view of W (x right, y up; 1 grid square = 1 m)');
  const figOrbit = el('figure', {}, views);
  const orbitCanvas = el('canvas', { id: 'orbit', width: 600, height: 450 }, figOrbit);
  el('figcaption', {}, figOrbit, '3-D view (walls shown low): drag to orbit, wheel to zoom, double-click to follow the robot');
  const tl = el('div', { class: 'timeline' }, main);
  const playButton = el('button', { id: 'play', title: 'play / pause (space)' }, tl, '\u25b6');
  const speedSelect = el('select', { id: 'speed', title: 'playback speed' }, tl);
  for (const s of [0.25, 0.5, 1, 2, 4, 8]) {
    const o = el('option', { value: String(s) }, speedSelect, s + '\u00d7');
    if (s === 1) o.selected = true;
  }
  const clock = el('span', { id: 'clock' }, tl);
  const track = el('div', { class: 'track' }, tl);
  const marks = el('div', { id: 'marks' }, track);
  const scrub = el('input', { id: 'scrub', type: 'range', min: '0', max: String(N - 1), step: '1', value: '0' }, track);
  const panels = el('div', { class: 'panels' }, main);
  const live = el('table', { class: 'live', id: 'live' }, panels);
  const liveCell = {};
  for (const [key, label] of [['t', 'time'], ['err', 'EE error |x_d - x_a|'], ['base', 'base pose (x, y, yaw)'],
                              ['iters', 'HQP iterations (tick / max since last frame)'], ['grip', 'gripper'],
                              ['mode', 'controller'], ['target', 'active target']]) {
    const tr = el('tr', {}, live);
    el('td', {}, tr, label);
    liveCell[key] = el('td', { id: 'live-' + key }, tr);
  }
  const legend = el('div', { class: 'legend' }, panels);
  const swatch = (colour, text) => {
    const entry = el('span', { class: 'entry' }, legend);
    el('i', {}, entry).style.background = colour;
    entry.appendChild(document.createTextNode(text));
  };
  swatch(C.base, 'base footprint');
  swatch(C.link, 'Panda links');
  swatch(C.ee, 'EE path (actual)');
  swatch(C.ref, 'EE reference x_d (dashed)');
  swatch(C.object, 'object');
  swatch(C.table, 'table');
  swatch(C.wall, 'walls');
  swatch(C.moves[0], 'target moves (numbered), B = place');

  // Timeline marks: moves, grasp, release (lines), safe stops (bands).
  for (const e of D.events) {
    const left = (100 * e.t / D.duration) + '%';
    if (e.kind === 'safe_stop') {
      const b = el('div', { class: 'band', title: e.label + ' at ' + e.t.toFixed(3) + ' s' }, marks);
      b.style.left = left;
      b.style.width = Math.max(0.2, 100 * (e.t1 - e.t) / D.duration) + '%';
      continue;
    }
    const m = el('div', { class: 'mark', title: e.label + ' at ' + e.t.toFixed(3) + ' s' }, marks);
    m.style.left = left;
    m.style.background = e.kind === 'move' ? moveColour(parseInt(e.label.slice(5), 10)) : '#222';
    el('span', {}, m, e.kind === 'move' ? e.label.split(' ')[1] : e.kind);
    m.addEventListener('click', () => seek(e.t));
  }

  // ---- frame access ----
  const v3 = (arr, i) => [arr[3 * i], arr[3 * i + 1], arr[3 * i + 2]];
  const armPoint = (i, k) => {
    const o = (i * ARM_POINTS + k) * 3;
    return [F.arm[o], F.arm[o + 1], F.arm[o + 2]];
  };
  const tcp = (i) => armPoint(i, ARM_POINTS - 1);
  const footprint = (i) => {  // base corners in W, counter-clockwise from front-left
    const x = F.base[3 * i], y = F.base[3 * i + 1], yaw = F.base[3 * i + 2];
    const c = Math.cos(yaw), s = Math.sin(yaw), hl = D.base_size[0] / 2, hw = D.base_size[1] / 2;
    return [[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]].map(([a, b]) => [x + c * a - s * b, y + s * a + c * b]);
  };
  const objectAt = (i) => (F.grasped[i] ? tcp(i) : v3(F.obj, i));

  // World bounds: every box (the walls bound the room), the paths and the targets.
  let xmin = Infinity, xmax = -Infinity, ymin = Infinity, ymax = -Infinity;
  const grow = (x, y) => { xmin = Math.min(xmin, x); xmax = Math.max(xmax, x); ymin = Math.min(ymin, y); ymax = Math.max(ymax, y); };
  for (const b of D.boxes) { grow(b[0], b[2]); grow(b[1], b[3]); }
  for (let i = 0; i < N; ++i) { grow(F.base[3 * i], F.base[3 * i + 1]); }
  if (!isFinite(xmin)) { xmin = -2; xmax = 2; ymin = -2; ymax = 2; }
  xmin -= 0.3; xmax += 0.3; ymin -= 0.3; ymax += 0.3;

  // ---- top-down view ----
  const top = topCanvas.getContext('2d');
  const tv = (() => {
    const s = Math.min(topCanvas.width / (xmax - xmin), topCanvas.height / (ymax - ymin));
    return { xmin: xmin, ymax: ymax, scale: s,
             ox: (topCanvas.width - s * (xmax - xmin)) / 2, oy: (topCanvas.height - s * (ymax - ymin)) / 2 };
  })();
  const tp = (x, y) => [tv.ox + (x - tv.xmin) * tv.scale, tv.oy + (tv.ymax - y) * tv.scale];
  const polyline = (ctx, pts) => {
    ctx.beginPath();
    pts.forEach((p, k) => (k ? ctx.lineTo(p[0], p[1]) : ctx.moveTo(p[0], p[1])));
  };
  const cross = (ctx, p, r) => {
    ctx.beginPath();
    ctx.moveTo(p[0] - r, p[1] - r); ctx.lineTo(p[0] + r, p[1] + r);
    ctx.moveTo(p[0] - r, p[1] + r); ctx.lineTo(p[0] + r, p[1] - r);
    ctx.stroke();
  };
  const activeTarget = (t) => {
    let a = null;
    for (const g of D.targets) if (g.move > 0 && g.t <= t + 1e-9) a = g;
    return a;
  };

  function drawTop(i) {
    const ctx = top;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#f7f7f5';
    ctx.fillRect(0, 0, topCanvas.width, topCanvas.height);
    ctx.strokeStyle = C.grid;
    ctx.lineWidth = 1;
    for (let x = Math.ceil(xmin); x <= xmax; ++x) { polyline(ctx, [tp(x, ymin), tp(x, ymax)]); ctx.stroke(); }
    for (let y = Math.ceil(ymin); y <= ymax; ++y) { polyline(ctx, [tp(xmin, y), tp(xmax, y)]); ctx.stroke(); }
    for (const b of D.boxes) {
      const p = tp(b[0], b[3]), q = tp(b[1], b[2]);
      ctx.fillStyle = b[5] ? C.table : C.wall;
      ctx.fillRect(p[0], p[1], q[0] - p[0], q[1] - p[1]);
      ctx.strokeStyle = b[5] ? C.tableEdge : '#6d7378';
      ctx.strokeRect(p[0], p[1], q[0] - p[0], q[1] - p[1]);
    }
    // Reference path (whole run, dashed) and actual EE path up to now.
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = C.ref;
    ctx.setLineDash([5, 4]);
    polyline(ctx, F.t.map((_, k) => tp(F.ref[3 * k], F.ref[3 * k + 1])));
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.strokeStyle = C.ee;
    ctx.lineWidth = 2;
    polyline(ctx, F.t.slice(0, i + 1).map((_, k) => { const p = tcp(k); return tp(p[0], p[1]); }));
    ctx.stroke();
    // Targets: each move (numbered, filled once active), the place point B, the object's start A.
    const t = F.t[i];
    for (const g of D.targets) {
      const p = tp(g.p[0], g.p[1]);
      ctx.strokeStyle = moveColour(g.move);
      ctx.lineWidth = g.move > 0 && g.t <= t ? 3 : 1.5;
      if (g.move > 0) cross(ctx, p, 6); else ctx.strokeRect(p[0] - 5, p[1] - 5, 10, 10);
      ctx.fillStyle = moveColour(g.move);
      ctx.font = '11px sans-serif';
      ctx.fillText(g.move > 0 ? String(g.move) : 'B', p[0] + 7, p[1] - 6);
    }
    // Base footprint with its heading, the arm links and the hand, the object.
    const fp = footprint(i).map((c) => tp(c[0], c[1]));
    polyline(ctx, fp);
    ctx.closePath();
    ctx.fillStyle = C.base;
    ctx.fill();
    ctx.strokeStyle = C.baseEdge;
    ctx.lineWidth = 2;
    ctx.stroke();
    const bc = tp(F.base[3 * i], F.base[3 * i + 1]);
    const front = [(fp[0][0] + fp[3][0]) / 2, (fp[0][1] + fp[3][1]) / 2];
    polyline(ctx, [bc, front]);
    ctx.stroke();
    const arm = [];
    for (let k = 0; k < ARM_POINTS; ++k) { const p = armPoint(i, k); arm.push(tp(p[0], p[1])); }
    ctx.lineCap = 'round';
    ctx.lineJoin = 'round';
    ctx.strokeStyle = C.linkEdge;
    ctx.lineWidth = 9;
    polyline(ctx, arm);
    ctx.stroke();
    ctx.strokeStyle = C.link;
    ctx.lineWidth = 6;
    polyline(ctx, arm);
    ctx.stroke();
    drawFingersTop(ctx, i);
    const o = objectAt(i), op = tp(o[0], o[1]);
    ctx.beginPath();
    ctx.arc(op[0], op[1], 5, 0, 2 * Math.PI);
    ctx.fillStyle = C.object;
    ctx.fill();
    ctx.strokeStyle = '#004d38';
    ctx.lineWidth = 1;
    ctx.stroke();
    const e = arm[ARM_POINTS - 1];
    ctx.beginPath();
    ctx.arc(e[0], e[1], 3, 0, 2 * Math.PI);
    ctx.fillStyle = C.ee;
    ctx.fill();
    ctx.lineCap = 'butt';
    ctx.fillStyle = '#333';
    ctx.font = '12px sans-serif';
    ctx.fillText('t = ' + t.toFixed(2) + ' s', 8, 16);
  }
  function drawFingersTop(ctx, i) {
    const p = tcp(i), f = v3(F.finger, i), w = 0.04;
    const a = tp(p[0] + w * f[0], p[1] + w * f[1]), b = tp(p[0] - w * f[0], p[1] - w * f[1]);
    ctx.strokeStyle = C.linkEdge;
    ctx.lineWidth = 3;
    polyline(ctx, [a, b]);
    ctx.stroke();
  }

  // ---- 3-D orbit view (perspective, painter's algorithm) ----
  const orbit = orbitCanvas.getContext('2d');
  const cam = { az: 0, el: 0, dist: 0, target: [0, 0, 0], follow: false };
  {  // Frame what happens: the base's path and the targets, seen from the -y side.
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    const add = (x, y) => { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); };
    for (let i = 0; i < N; ++i) add(F.base[3 * i], F.base[3 * i + 1]);
    for (const g of D.targets) add(g.p[0], g.p[1]);
    cam.target = [(x0 + x1) / 2, (y0 + y1) / 2, 0.5];
    cam.dist = Math.max(2.5, 0.55 * Math.hypot(x1 - x0, y1 - y0) / Math.tan(0.5 * 50 * Math.PI / 180));
    cam.az = -1.85;
    cam.el = 0.6;
  }
  function camera() {
    const t = cam.follow ? [F.base[3 * index], F.base[3 * index + 1], 0.6] : cam.target;
    const ce = Math.cos(cam.el), se = Math.sin(cam.el), ca = Math.cos(cam.az), sa = Math.sin(cam.az);
    const eye = [t[0] + cam.dist * ce * ca, t[1] + cam.dist * ce * sa, t[2] + cam.dist * se];
    const fwd = [t[0] - eye[0], t[1] - eye[1], t[2] - eye[2]];
    const fl = Math.hypot(fwd[0], fwd[1], fwd[2]);
    const f = fwd.map((v) => v / fl);
    let r = [f[1], -f[0], 0];  // forward x z_W
    const rl = Math.hypot(r[0], r[1]) || 1;
    r = r.map((v) => v / rl);
    const u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]];
    const focal = orbitCanvas.height / (2 * Math.tan(0.5 * 50 * Math.PI / 180));
    return { eye, f, r, u, focal };
  }
  const project = (K, p) => {  // -> [x, y, depth] in canvas pixels; depth <= 0: behind the camera
    const d = [p[0] - K.eye[0], p[1] - K.eye[1], p[2] - K.eye[2]];
    const z = d[0] * K.f[0] + d[1] * K.f[1] + d[2] * K.f[2];
    const x = d[0] * K.r[0] + d[1] * K.r[1] + d[2] * K.r[2];
    const y = d[0] * K.u[0] + d[1] * K.u[1] + d[2] * K.u[2];
    const zc = Math.max(z, 1e-3);
    return [orbitCanvas.width / 2 + K.focal * x / zc, orbitCanvas.height / 2 - K.focal * y / zc, z];
  };
  // Box faces (axis-aligned box from [x0, x1] x [y0, y1] x [z0, z1] or any 4 base corners) as polygons.
  const prismFaces = (corners, z0, z1) => {
    const lo = corners.map((c) => [c[0], c[1], z0]), hi = corners.map((c) => [c[0], c[1], z1]);
    const faces = [hi, lo.slice().reverse()];
    for (let k = 0; k < 4; ++k) {
      const k1 = (k + 1) % 4;
      faces.push([lo[k], lo[k1], hi[k1], hi[k]]);
    }
    return faces;
  };
  const shade = (hex, f) => {
    const n = parseInt(hex.slice(1), 16);
    const c = [(n >> 16) & 255, (n >> 8) & 255, n & 255].map((v) => Math.round(Math.min(255, v * f)));
    return 'rgb(' + c.join(',') + ')';
  };

  function drawOrbit(i) {
    const ctx = orbit;
    const K = camera();
    ctx.fillStyle = '#eef1f4';
    ctx.fillRect(0, 0, orbitCanvas.width, orbitCanvas.height);
    const items = [];  // {depth, draw}
    const addPoly = (pts, fill, stroke, alpha) => {
      const P = pts.map((p) => project(K, p));
      if (P.some((p) => p[2] <= 0.05)) return;
      // Back faces of closed solids are culled by the caller's winding: skip polygons facing away.
      const area = P.reduce((s, p, k) => { const q = P[(k + 1) % P.length]; return s + p[0] * q[1] - q[0] * p[1]; }, 0);
      if (area > 0) return;
      const depth = P.reduce((s, p) => s + p[2], 0) / P.length;
      items.push({ depth, draw: () => {
        ctx.globalAlpha = alpha;
        polyline(ctx, P);
        ctx.closePath();
        ctx.fillStyle = fill;
        ctx.fill();
        if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = 1; ctx.stroke(); }
        ctx.globalAlpha = 1;
      } });
    };
    // width: [m] across (drawn thinner with distance), or a negative number of pixels (paths).
    const addLine = (pts, colour, width, dash, edge) => {
      const P = pts.map((p) => project(K, p));
      if (P.some((p) => p[2] <= 0.05)) return;
      const depth = P.reduce((s, p) => s + p[2], 0) / P.length;
      items.push({ depth, draw: () => {
        const w = width < 0 ? -width : Math.max(1, width * K.focal / Math.max(depth, 0.3));
        ctx.lineCap = 'round';
        ctx.lineJoin = 'round';
        ctx.setLineDash(dash || []);
        if (edge) { ctx.strokeStyle = edge; ctx.lineWidth = w + 2; polyline(ctx, P); ctx.stroke(); }
        ctx.strokeStyle = colour;
        ctx.lineWidth = w;
        polyline(ctx, P);
        ctx.stroke();
        ctx.setLineDash([]);
        ctx.lineCap = 'butt';
      } });
    };
    // Floor grid (drawn first, not sorted).
    ctx.strokeStyle = '#d5dade';
    ctx.lineWidth = 1;
    for (let x = Math.ceil(xmin); x <= xmax; ++x) {
      const a = project(K, [x, ymin, 0]), b = project(K, [x, ymax, 0]);
      if (a[2] > 0.05 && b[2] > 0.05) { polyline(ctx, [a, b]); ctx.stroke(); }
    }
    for (let y = Math.ceil(ymin); y <= ymax; ++y) {
      const a = project(K, [xmin, y, 0]), b = project(K, [xmax, y, 0]);
      if (a[2] > 0.05 && b[2] > 0.05) { polyline(ctx, [a, b]); ctx.stroke(); }
    }
    const light = [0.45, 0.3, 0.84];
    const faceShade = (f) => {
      const a = f[0], b = f[1], c = f[2];
      const u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]], v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
      const n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
      const l = Math.hypot(n[0], n[1], n[2]) || 1;
      return 0.75 + 0.3 * Math.abs((n[0] * light[0] + n[1] * light[1] + n[2] * light[2]) / l);
    };
    // Walls only as a low skirting here (full height they would hide the room from the camera outside it).
    for (const b of D.boxes) {
      const corners = [[b[0], b[2]], [b[1], b[2]], [b[1], b[3]], [b[0], b[3]]];
      for (const f of prismFaces(corners, 0, b[5] ? b[4] : Math.min(b[4], 0.25))) {
        addPoly(f, shade(b[5] ? C.table : C.wall, faceShade(f)), b[5] ? C.tableEdge : '#6d7378', 1);
      }
    }
    const fp = footprint(i);  // counter-clockwise seen from above, like the boxes' corners: outward faces
    for (const f of prismFaces(fp, 0.02, D.base_size[2])) addPoly(f, shade(C.base, faceShade(f)), C.baseEdge, 1);
    // Paths.
    addLine(F.t.map((_, k) => v3(F.ref, k)), C.ref, -1.2, [6, 5]);
    if (i > 0) addLine(F.t.slice(0, i + 1).map((_, k) => tcp(k)), C.ee, -2);
    // Arm links (one item per link so that they sort against each other) and the hand.
    for (let k = 0; k + 1 < ARM_POINTS; ++k) {
      const a = armPoint(i, k), b = armPoint(i, k + 1);
      if (Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) < 1e-6) continue;
      addLine([a, b], C.link, 0.08, null, C.linkEdge);
    }
    const p = tcp(i), f = v3(F.finger, i), w = 0.04;
    addLine([[p[0] + w * f[0], p[1] + w * f[1], p[2] + w * f[2]], [p[0] - w * f[0], p[1] - w * f[1], p[2] - w * f[2]]],
            C.linkEdge, 0.02);
    // Object (a bottle, 0.2 m tall around its reference point) and the targets.
    const o = objectAt(i);
    addLine([[o[0], o[1], o[2] - 0.1], [o[0], o[1], o[2] + 0.08]], C.object, 0.06);
    for (const g of D.targets) {
      const colour = moveColour(g.move);
      addLine([[g.p[0] - 0.05, g.p[1], g.p[2]], [g.p[0] + 0.05, g.p[1], g.p[2]]], colour, -2.5);
      addLine([[g.p[0], g.p[1] - 0.05, g.p[2]], [g.p[0], g.p[1] + 0.05, g.p[2]]], colour, -2.5);
      addLine([[g.p[0], g.p[1], g.p[2] - 0.05], [g.p[0], g.p[1], g.p[2] + 0.05]], colour, -2.5);
    }
    items.sort((a, b) => b.depth - a.depth);
    for (const it of items) it.draw();
    for (const g of D.targets) {
      const q = project(K, g.p);
      if (q[2] <= 0.05) continue;
      ctx.fillStyle = moveColour(g.move);
      ctx.font = '11px sans-serif';
      ctx.fillText(g.move > 0 ? String(g.move) : 'B', q[0] + 6, q[1] - 6);
    }
  }

  // ---- values at the cursor ----
  function drawLive(i) {
    const t = F.t[i];
    clock.textContent = t.toFixed(2) + ' / ' + D.duration.toFixed(2) + ' s';
    liveCell.t.textContent = t.toFixed(3) + ' s';
    liveCell.err.textContent = F.err_mm[i].toFixed(3) + ' mm';
    liveCell.base.textContent = F.base[3 * i].toFixed(3) + ' m, ' + F.base[3 * i + 1].toFixed(3) + ' m, ' +
                                F.base[3 * i + 2].toFixed(3) + ' rad';
    liveCell.iters.textContent = F.iters[i] + ' / ' + F.iters_max[i];
    liveCell.grip.textContent = F.grasped[i] ? 'holding the object' : 'open';
    liveCell.mode.textContent = F.mode[i] ? 'SAFE STOP' : 'tracking';
    liveCell.mode.style.color = F.mode[i] ? '#b3261e' : '';
    const g = activeTarget(t);
    liveCell.target.textContent = g ? g.move + ' (' + g.kind + ') at (' + g.p.map((v) => v.toFixed(3)).join(', ') +
                                      ') m, via at ' + g.t_via.toFixed(2) + ' s' : 'none (demonstrated motion)';
  }

  function draw() {
    drawTop(index);
    drawOrbit(index);
    drawLive(index);
    scrub.value = String(index);
  }
  function seek(t) {
    const k = Math.round(t / D.frame_period);
    index = Math.max(0, Math.min(N - 1, k));
    simTime = F.t[index];
    draw();
    return F.t[index];
  }

  // ---- controls ----
  let last = null;
  function tick(now) {
    if (!playing) { last = null; return; }
    if (last !== null) {
      simTime += speed * (now - last) / 1000;
      if (simTime >= F.t[N - 1]) { simTime = F.t[N - 1]; setPlaying(false); }
      let k = index;
      while (k + 1 < N && F.t[k + 1] <= simTime) ++k;
      if (k !== index) { index = k; draw(); }
    }
    last = now;
    requestAnimationFrame(tick);
  }
  function setPlaying(p) {
    if (p && index >= N - 1) { index = 0; simTime = 0; }
    playing = p;
    playButton.textContent = p ? '\u275a\u275a' : '\u25b6';
    if (p) requestAnimationFrame(tick);
  }
  playButton.addEventListener('click', () => setPlaying(!playing));
  speedSelect.addEventListener('change', () => { speed = parseFloat(speedSelect.value); });
  scrub.addEventListener('input', () => { index = parseInt(scrub.value, 10); simTime = F.t[index]; draw(); });
  document.addEventListener('keydown', (e) => {
    if (e.target === speedSelect) return;
    if (e.code === 'Space') { e.preventDefault(); setPlaying(!playing); }
    if (e.code === 'ArrowRight') { index = Math.min(N - 1, index + 1); simTime = F.t[index]; draw(); }
    if (e.code === 'ArrowLeft') { index = Math.max(0, index - 1); simTime = F.t[index]; draw(); }
  });
  let drag = null;
  orbitCanvas.addEventListener('mousedown', (e) => { drag = [e.clientX, e.clientY]; });
  window.addEventListener('mouseup', () => { drag = null; });
  window.addEventListener('mousemove', (e) => {
    if (!drag) return;
    cam.az -= 0.01 * (e.clientX - drag[0]);
    cam.el = Math.max(0.05, Math.min(1.55, cam.el + 0.01 * (e.clientY - drag[1])));
    drag = [e.clientX, e.clientY];
    drawOrbit(index);
  });
  orbitCanvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    cam.dist = Math.max(0.8, Math.min(40, cam.dist * Math.exp(0.001 * e.deltaY)));
    drawOrbit(index);
  }, { passive: false });
  orbitCanvas.addEventListener('dblclick', () => { cam.follow = !cam.follow; drawOrbit(index); });

  draw();
  window.wblReplay = {
    ready: true,
    frames: N,
    duration: D.duration,
    seek: seek,
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    time: () => F.t[index],
    baseColour: C.base,
    // The top-down transform: canvas pixel = (ox + (x - xmin) * scale, oy + (ymax - y) * scale).
    topView: () => ({ canvas: 'top', xmin: tv.xmin, ymax: tv.ymax, scale: tv.scale, ox: tv.ox, oy: tv.oy }),
    project3d: (x, y, z) => project(camera(), [x, y, z]),
  };
})();
