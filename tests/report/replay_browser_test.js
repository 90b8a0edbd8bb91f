// replay.html in a real browser (Debian's Chromium, headless, driven over the DevTools protocol: cdp.js).
// Usage: node replay_browser_test.js <chromium> <run folder> <folder for the screenshots>
// Checks: the file is self-contained and small (< 5 MB; it requests nothing but itself); it loads without a console
// error or exception; at two times the screenshot has the base colour at the base position the log gives (the
// rear of the footprint, projected with the page's top-down transform) and no longer at the other time's position;
// the 3-D view draws the base near the log's base position too; the values at the cursor are the log's; the
// timeline has a mark per move, grasp and release; play advances the time.
'use strict';
const fs = require('node:fs');
const path = require('node:path');
const { Browser } = require('./cdp.js');
const { decodePng } = require('./png.js');
const { readLog } = require('./csv.js');

const [chromium, runDir, shotDir] = process.argv.slice(2);
let failures = 0, checks = 0;
function check(ok, what) {
  ++checks;
  console.log((ok ? 'ok:   ' : 'FAIL: ') + what);
  if (!ok) ++failures;
}

const BASE_RGB = [0xe6, 0x9f, 0x00];  // the page's base colour (replay.js C.base), unique on the page
const isBase = (p) => p.slice(0, 3).every((v, k) => Math.abs(v - BASE_RGB[k]) <= 12);
const isOrange = (p) => p[0] > 140 && p[1] > 80 && p[1] < 200 && p[2] < 70 && p[0] - p[1] > 40;

async function main() {
  const html = path.resolve(runDir, 'replay.html');
  const size = fs.statSync(html).size;
  check(size < 5e6, 'replay.html is ' + (size / 1e6).toFixed(2) + ' MB (< 5 MB)');
  const text = fs.readFileSync(html, 'utf8');
  check(!/<script[^>]*\ssrc=|<link[^>]*stylesheet|<img|<iframe|@import|url\((?!data:)/i.test(text),
        'no external script, style, image or frame in the file');
  const log = readLog(path.join(runDir, 'log.csv'));
  const summary = JSON.parse(fs.readFileSync(path.join(runDir, 'summary.json'), 'utf8'));
  const dt = log.value(1, 't') - log.value(0, 't');
  const rowAt = (t) => Math.round((t - log.value(0, 't')) / dt);

  // The embedded frames: the hand TCP of the page's arm (the project's FK at the logged joints and base pose) is the
  // logged EE position, the arm base sits at a fixed offset from the base, and frames are 20 ms apart.
  const data = JSON.parse(text.match(/<script id="wbl-data" type="application\/json">([^]*?)<\/script>/)[1]);
  const F = data.frames, P = data.arm_points;
  let worstTcp = 0, mountSpread = 0, mount0 = null, gaps = 0;
  for (let i = 0; i < F.t.length; ++i) {
    const row = rowAt(F.t[i]);
    const tcp = [0, 1, 2].map((k) => F.arm[(i * P + P - 1) * 3 + k]);
    worstTcp = Math.max(worstTcp, Math.hypot(...['x', 'y', 'z'].map((a, k) => tcp[k] - log.value(row, 'ee_p' + a))));
    const r = [0, 1, 2].map((k) => F.arm[i * P * 3 + k]);
    const m = [Math.hypot(r[0] - log.value(row, 'base_x'), r[1] - log.value(row, 'base_y')), r[2]];
    if (!mount0) mount0 = m;
    mountSpread = Math.max(mountSpread, Math.abs(m[0] - mount0[0]), Math.abs(m[1] - mount0[1]));
    if (i > 0 && i + 1 < F.t.length && Math.abs(F.t[i] - F.t[i - 1] - 0.02) > 1e-6) ++gaps;
  }
  check(F.t.length > 0.9 * summary.duration_s / 0.02 && gaps === 0,
        F.t.length + ' frames, 20 ms apart, for ' + summary.duration_s + ' s');
  check(worstTcp < 2e-4, 'the drawn hand TCP is the logged EE position in every frame (worst ' +
        (1e3 * worstTcp).toFixed(3) + ' mm)');
  check(mountSpread < 2e-4, 'the drawn arm base keeps its mount offset from the logged base (' +
        mount0.map((v) => v.toFixed(4)).join(', ') + ' m)');

  const browser = await Browser.launch(chromium);
  try {
    const page = await browser.newPage(1340, 1000);
    const url = 'file://' + html;
    await page.goto(url);
    check(await page.evaluate('!!(window.wblReplay && window.wblReplay.ready)'), 'the page starts (wblReplay.ready)');
    const duration = await page.evaluate('wblReplay.duration');
    const view = await page.evaluate('wblReplay.topView()');
    const rect = await page.evaluate("(() => { const r = document.getElementById('top').getBoundingClientRect();" +
                                     " return [r.left, r.top]; })()");
    const orbitRect = await page.evaluate("(() => { const r = document.getElementById('orbit').getBoundingClientRect();" +
                                          " return [r.left, r.top, r.width, r.height]; })()");
    const toPage = (x, y) => [rect[0] + view.ox + (x - view.xmin) * view.scale,
                              rect[1] + view.oy + (view.ymax - y) * view.scale];
    // The rear of the footprint, 0.2 m behind the base origin along x_B: the arm is mounted at the front.
    const rearOf = (row) => {
      const x = log.value(row, 'base_x'), y = log.value(row, 'base_y'), yaw = log.value(row, 'base_yaw');
      return toPage(x - 0.2 * Math.cos(yaw), y - 0.2 * Math.sin(yaw));
    };
    const baseShare = (img, p) => {
      let hit = 0, all = 0;
      for (let dy = -2; dy <= 2; ++dy) for (let dx = -2; dx <= 2; ++dx, ++all) hit += isBase(img.pixel(p[0] + dx, p[1] + dy)) ? 1 : 0;
      return hit / all;
    };

    const times = [0.1 * duration, 0.65 * duration].map((t) => Math.round(t / 0.02) * 0.02);
    const shots = [];
    for (const t of times) {
      const shown = await page.evaluate('wblReplay.seek(' + t + ')');
      check(Math.abs(shown - t) < 1e-6, 'seek to ' + t.toFixed(2) + ' s shows the frame at ' + shown + ' s');
      const png = await page.screenshot();
      const file = path.join(shotDir, 'replay_t' + t.toFixed(2) + '.png');
      fs.writeFileSync(file, png);
      const img = decodePng(png);
      const row = rowAt(shown);
      shots.push({ t: shown, row, img });
      const p = rearOf(row);
      const share = baseShare(img, p);
      check(share >= 0.8, 't = ' + shown.toFixed(2) + ' s: base colour at the logged base pose (' +
            log.value(row, 'base_x').toFixed(3) + ', ' + log.value(row, 'base_y').toFixed(3) + ') -> pixel (' +
            p.map((v) => v.toFixed(0)).join(', ') + '): ' + (100 * share).toFixed(0) + ' % of 25 pixels');
      // 3-D view: the base's orange faces, centred near the projection of the log's base (mid-height).
      const c = await page.evaluate('wblReplay.project3d(' + log.value(row, 'base_x') + ',' + log.value(row, 'base_y') +
                                    ', 0.25)');
      let n = 0, sx = 0, sy = 0;
      for (let y = 0; y < orbitRect[3]; y += 2) {
        for (let x = 0; x < orbitRect[2]; x += 2) {
          if (isOrange(img.pixel(orbitRect[0] + x, orbitRect[1] + y))) { ++n; sx += x; sy += y; }
        }
      }
      const dist = n ? Math.hypot(sx / n - c[0], sy / n - c[1]) : Infinity;
      check(n >= 50 && dist < 80, 't = ' + shown.toFixed(2) + ' s: 3-D view draws the base (' + n +
            ' sampled orange pixels, centre ' + dist.toFixed(0) + ' px from the projected base)');
      // Values at the cursor.
      const cell = (id) => page.evaluate("document.getElementById('live-" + id + "').textContent");
      const base = (await cell('base')).match(/-?\d+\.\d+/g).map(Number);
      const logged = ['base_x', 'base_y', 'base_yaw'].map((cname) => log.value(row, cname));
      check(base.length === 3 && base.every((v, k) => Math.abs(v - logged[k]) <= 1.001e-3),
            't = ' + shown.toFixed(2) + ' s: base pose shown ' + base.join(', ') + ' = log ' +
            logged.map((v) => v.toFixed(4)).join(', '));
      const err = parseFloat(await cell('err'));
      const e = 1e3 * Math.hypot(...['x', 'y', 'z'].map((a) => log.value(row, 'ref_p' + a) - log.value(row, 'ee_p' + a)));
      check(Math.abs(err - e) <= 2e-3, 't = ' + shown.toFixed(2) + ' s: EE error shown ' + err + ' mm = log ' + e.toFixed(4));
      const iters = parseInt(await cell('iters'), 10);
      check(iters === log.value(row, 'hqp_iters'), 't = ' + shown.toFixed(2) + ' s: HQP iterations shown ' + iters +
            ' = log ' + log.value(row, 'hqp_iters'));
    }
    // Negative control: where the base was at the first time, the second screenshot shows no base.
    const [a, b] = shots;
    const moved = Math.hypot(log.value(b.row, 'base_x') - log.value(a.row, 'base_x'),
                             log.value(b.row, 'base_y') - log.value(a.row, 'base_y'));
    check(moved > 0.8, 'the base moved ' + moved.toFixed(2) + ' m between the two times');
    check(baseShare(b.img, rearOf(a.row)) < 0.2, 'no base colour at the first position in the second screenshot');

    // Timeline: one mark per move, grasp and release.
    const marks = await page.evaluate("document.querySelectorAll('#marks .mark').length");
    const moves = summary.targets.filter((t) => t.move > 0 && t.changed && t.status === 'ok').length;
    const expected = moves + (summary.pick.grasped ? 1 : 0) + (summary.place.placed ? 1 : 0);
    check(marks === expected, 'timeline marks: ' + marks + ' (moves + grasp + release = ' + expected + ')');
    // Play advances the time.
    await page.evaluate('wblReplay.seek(1); wblReplay.play()');
    await new Promise((r) => setTimeout(r, 700));
    const t1 = await page.evaluate('wblReplay.time()');
    await page.evaluate('wblReplay.pause()');
    check(t1 > 1.1, 'play: the time went from 1.00 s to ' + t1.toFixed(2) + ' s');

    const foreign = page.requests.filter((u) => u !== url && !u.startsWith('data:'));
    check(foreign.length === 0, 'the page requested nothing else' + (foreign.length ? ': ' + foreign.join(', ') : ''));
    check(page.errors.length === 0, 'no console error or exception' + (page.errors.length ? ': ' + page.errors.join(' | ') : ''));
  } finally {
    await browser.close();
  }
  console.log((checks - failures) + ' passed, ' + failures + ' failed');
  process.exit(failures === 0 ? 0 : 1);
}

main().catch((e) => { console.log('FAIL: ' + (e.stack || e)); process.exit(1); });
