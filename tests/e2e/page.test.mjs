// End-to-end tests of the page in a real headless Chromium (Debian's chromium, driven by
// playwright-core), against the command line on the same data and settings.
import test, { before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { serve } from '../../scripts/serve.mjs';
import { root, targetDir } from '../../scripts/lib.mjs';
import { CHROMIUM_ARGS } from '../../scripts/chromium.mjs';

const dist = path.join(root, 'dist');
const artifacts = path.join(root, 'test-results');
const bin = path.join(targetDir, 'release', 'flutterlab');
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'flutterlab-e2e-'));
let server, context, page, origin;
const consoleErrors = [];
const foreign = [];

function cli(args) {
  const r = spawnSync(bin, args, { encoding: 'utf8', cwd: root });
  assert.equal(r.status, 0, `flutterlab ${args.join(' ')}: ${r.stderr}`);
  return args.includes('--json') ? JSON.parse(r.stdout) : r.stdout;
}
const onset = (report) => report.flutter_point;
const rel = (a, b) => Math.abs(a - b) / Math.abs(b);
// the minimum-state fit is iterated until one iteration lowers its error by less than 1e-5
// (fit::minstate::MS_TOL): wasm and native round differently, may stop a few iterations apart,
// and agree to about that; every other method is a direct solve and agrees to 1e-6
const tolOf = (m) => (m.startsWith('ms') ? 1e-5 : 1e-6);
const value = async (id) => parseFloat(await page.getAttribute(`[data-testid=${id}]`, 'data-value'));

/** Pick a sample and wait until its flutter point is on the page; returns the new data-value. */
async function selectSample(file) {
  const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.selectOption('[data-testid=sample-select]', file);
  await flutterChange(before);
  return page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
}

/** Wait until the flutter point changed and the live worker has answered every intent sent. */
async function flutterChange(before) {
  await page.waitForFunction((b) => document.querySelector('[data-testid=flutter-velocity]').dataset.value !== b, before, { timeout: 20000 });
  await settled();
}

async function settled() {
  await page.waitForFunction(() => document.body.dataset.live === 'idle', null, { timeout: 20000 });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

/** Wait until the lab's exact solve is of its current parameters, and these hold `want`'s
 *  values (the parameters a test set), with the live worker idle. */
async function labSolved(pg, want = {}) {
  await pg.waitForFunction((w) => {
    const p = window.flutterlab.labParams;
    const e = document.querySelector('[data-testid=lab-exact]');
    return p && e.dataset.u !== '' && e.dataset.params === JSON.stringify(p) && Object.entries(w).every(([k, v]) => p[k] === v) && document.body.dataset.live === 'idle';
  }, want, { timeout: 20000 });
}

/** A fresh browser (its own profile folder, nothing cached), with extra context options. */
function freshBrowser(tag, extra = {}) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), `flutterlab-${tag}-`));
  return chromium.launchPersistentContext(profile, { executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: CHROMIUM_ARGS, headless: true, viewport: { width: 1400, height: 1000 }, ...extra });
}

/** Open a link in a fresh browser (tagged `tag`) and wait until the page is ready and the live
 *  worker idle; returns {ctx, page} (close ctx when done). */
async function openFresh(tag, href) {
  const ctx = await freshBrowser(tag);
  try {
    const p = ctx.pages()[0] || (await ctx.newPage());
    await p.goto(href);
    await p.waitForSelector('body[data-ready=true]', { timeout: 60000 });
    await p.waitForFunction(() => document.body.dataset.live === 'idle', null, { timeout: 20000 });
    return { ctx, page: p };
  } catch (e) { await ctx.close(); throw e; }
}

before(async () => {
  if (!fs.existsSync(bin)) spawnSync('cargo', ['build', '--release', '--bin', 'flutterlab'], { cwd: root, stdio: 'inherit' });
  assert.ok(fs.existsSync(path.join(dist, 'index.html')), 'dist/ is built (npm run build)');
  fs.mkdirSync(artifacts, { recursive: true });
  server = await serve(dist, 0);
  origin = new URL(server.url).origin;
  context = await freshBrowser('chromium');
  page = context.pages()[0] || (await context.newPage());
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(`pageerror: ${e.message}`));
  context.on('request', (r) => {
    const u = new URL(r.url());
    if (!['data:', 'blob:'].includes(u.protocol) && u.origin !== origin) foreign.push(r.url());
  });
  await page.goto(server.url);
  await page.waitForSelector('body[data-ready=true]', { timeout: 60000 });
  await page.waitForFunction(() => document.querySelector('[data-testid=flutter-velocity]').dataset.value !== '', null, { timeout: 30000 });
});

after(async () => {
  if (context) await context.close();
  if (server) server.server.close();
});

test('the default load shows the command line\'s flutter point for the BAH plane', async () => {
  assert.equal(await page.inputValue('[data-testid=sample-select]'), 'bah-plane.json');
  const want = onset(cli(['analyze', 'www/data/bah-plane.json', '--json']));
  assert.ok(rel(await value('flutter-velocity'), want.velocity) < 1e-6, `V ${await value('flutter-velocity')} vs ${want.velocity}`);
  assert.ok(rel(await value('flutter-frequency'), want.frequency) < 1e-6);
  assert.ok(rel(await value('flutter-dynamic-pressure'), want.dynamic_pressure) < 1e-6);
  // the p-k reference and the difference are shown once the table has run
  await page.waitForFunction(() => /m\/s/.test(document.querySelector('[data-testid=pk-velocity]').textContent), null, { timeout: 60000 });
  const pk = onset(cli(['analyze', 'www/data/bah-plane.json', '--method', 'pk', '--json']));
  // (the table is below the fold: the store draws it a frame after the summary)
  await page.waitForFunction(() => { const r = document.querySelector('[data-testid=method-table] tr[data-method=pk]'); return r && Number.isFinite(parseFloat(r.dataset.velocity)); }, null, { timeout: 60000 });
  const row = page.locator('[data-testid=method-table] tr[data-method=pk]');
  assert.ok(rel(parseFloat(await row.getAttribute('data-velocity')), pk.velocity) < 1e-6, `p-k row ${await row.getAttribute('data-velocity')} vs ${pk.velocity}`);
  assert.match(await page.textContent('[data-testid=update-ms]'), /ms/);
  await page.waitForFunction(() => !document.querySelector('#table-status').textContent, null, { timeout: 120000 });
  const orders = await page.$$eval('[data-testid=method-table] tr[data-method]', (trs) => Object.fromEntries(trs.map((t) => [t.dataset.method, t.dataset.order])));
  assert.deepEqual(orders, { pk: '20', nonpade: '20', 'nonpade-full': '20', 'nonpade-real': '20', 'pade:1': '30', 'pade:2': '40', 'pade:3': '50', 'pade:4': '60', ms: '32', k: '10' });
  // the rational rows agree with the command line's default fit ranges and flutter points
  for (const m of ['pade:2', 'pade:4', 'ms']) {
    const want = cli(['analyze', 'www/data/bah-plane.json', '--method', m, '--json']);
    const tr = page.locator(`[data-testid=method-table] tr[data-method="${m}"]`);
    assert.equal(await tr.getAttribute('data-pade-range'), want.pade_range.join(','), `${m} range`);
    assert.ok(rel(parseFloat(await tr.getAttribute('data-velocity')), want.flutter_point.velocity) < tolOf(m), `${m} V`);
  }
  assert.match(await page.textContent('[data-testid=method-table] tr[data-method="ms"] td'), /minimum-state N = 12, k 0.00100 to 1.20/);
  // what shows results below the strips is laid out from the frame after the first point on
  // (style.css, .with-result): it is all there
  for (const sel of ['[data-testid=sensitivity-map]', '[data-testid=pade-strip]', '[data-testid=export-json]', '#plots canvas', '[data-testid=method-table]', 'footer']) assert.ok(await page.locator(sel).first().isVisible(), `${sel} is shown`);
  assert.ok(Number(await page.getAttribute('body', 'data-shown-ms')) >= Number(await page.getAttribute('body', 'data-ready-ms')), 'shown after the first point');
  await page.screenshot({ path: path.join(artifacts, 'main-view.png'), fullPage: true });
});

test('a ?sample= link opens that sample, not the one the page preloads and starts early', async () => {
  const { ctx, page: p } = await openFresh('sample-param', `${server.url}?sample=goland.json`);
  try {
    assert.equal(await p.inputValue('[data-testid=sample-select]'), 'goland.json');
    assert.match(await p.textContent('#dataset-name'), /goland/i);
    const want = onset(cli(['analyze', 'www/data/goland.json', '--json']));
    // the page shows SI; the wing's data (and the command line) are in ft/s
    const toSI = await p.evaluate(() => window.flutterlab.info.to_si.velocity);
    const v = parseFloat(await p.getAttribute('[data-testid=flutter-velocity]', 'data-value'));
    assert.ok(rel(v / toSI, want.velocity) < 1e-6, `V ${v / toSI} vs ${want.velocity}`);
  } finally { await ctx.close(); }
});

test('moving the flutter mode\'s window updates the point to the command line\'s value', async () => {
  const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  const mode = onset(cli(['analyze', 'www/data/bah-plane.json', '--json'])).mode;
  // the automatic windows are tight around the flutter k ([0.05, 0.2] on BAH): widen one row
  await page.fill(`[data-testid=window-kmin-${mode}]`, '0.1');
  await page.fill(`[data-testid=window-kmax-${mode}]`, '0.5');
  await page.dispatchEvent(`[data-testid=window-kmax-${mode}]`, 'change');
  await flutterChange(before);
  const n = await page.$$eval('#strips .strip', (s) => s.length);
  const windows = [];
  for (let i = 0; i < n; i++) windows.push([parseFloat(await page.inputValue(`[data-testid=window-kmin-${i}]`)), parseFloat(await page.inputValue(`[data-testid=window-kmax-${i}]`))]);
  assert.deepEqual(windows[mode], [0.1, 0.5]);
  const wfile = path.join(tmp, 'windows.json');
  fs.writeFileSync(wfile, JSON.stringify(windows));
  const want = onset(cli(['analyze', 'www/data/bah-plane.json', '--windows', wfile, '--json']));
  assert.ok(rel(await value('flutter-velocity'), want.velocity) < 1e-6, `V ${await value('flutter-velocity')} vs ${want.velocity}`);
  assert.ok(rel(await value('flutter-frequency'), want.frequency) < 1e-6);
  // a drag on the strip moves the window too, snapping to tabular k
  const strip = page.locator(`[data-testid=window-strip-${mode}]`);
  await strip.scrollIntoViewIfNeeded();
  const box = await strip.boundingBox();
  const v0 = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  const hiX = await page.evaluate(([i]) => {
    const c = document.querySelectorAll('.strip-canvas')[i];
    return c.getBoundingClientRect().width; // the right end of the axis is the largest tabular k
  }, [mode]);
  await page.mouse.move(box.x + box.width * 0.6, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + hiX - 6, box.y + box.height / 2, { steps: 8 });
  await page.mouse.up();
  await flutterChange(v0);
  const hi = parseFloat(await page.inputValue(`[data-testid=window-kmax-${mode}]`));
  const table = JSON.parse(fs.readFileSync(path.join(root, 'www/data/bah-plane.json'), 'utf8')).aero[1].k;
  assert.ok(table.includes(hi), `dragged k_max ${hi} is a tabular k`);
  // the point after the drag (continued from frame to frame) is the command line's for the
  // same windows
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const dragged = [];
  for (let i = 0; i < n; i++) dragged.push([parseFloat(await page.inputValue(`[data-testid=window-kmin-${i}]`)), parseFloat(await page.inputValue(`[data-testid=window-kmax-${i}]`))]);
  fs.writeFileSync(wfile, JSON.stringify(dragged));
  const after = onset(cli(['analyze', 'www/data/bah-plane.json', '--windows', wfile, '--json']));
  if (after) assert.ok(rel(await value('flutter-velocity'), after.velocity) < 1e-6, `after the drag V ${await value('flutter-velocity')} vs ${after.velocity}`);
  else assert.equal(await page.getAttribute('[data-testid=flutter-velocity]', 'data-value'), '', 'no flutter on the command line, none on the page');
  // the arrow key steps the active end to the next tabular k
  await strip.focus();
  await page.keyboard.press('ArrowLeft');
  const hi2 = parseFloat(await page.inputValue(`[data-testid=window-kmax-${mode}]`));
  assert.equal(hi2, table[table.indexOf(hi) - 1]);
  await page.screenshot({ path: path.join(artifacts, 'after-window-change.png'), fullPage: true });
});

test('a drag that goes on is computed ahead by the worker, and its point is the command line\'s', async () => {
  const mode = onset(cli(['analyze', 'www/data/bah-plane.json', '--json'])).mode;
  const table = JSON.parse(fs.readFileSync(path.join(root, 'www/data/bah-plane.json'), 'utf8')).aero[1].k;
  // a window wide enough for three steps of either end (typed: not computed ahead)
  await page.fill(`[data-testid=window-kmin-${mode}]`, String(table[1]));
  const seq0 = await page.evaluate(() => window.flutterlab.seq);
  await page.fill(`[data-testid=window-kmax-${mode}]`, String(table[Math.floor(table.length / 2)]));
  await page.dispatchEvent(`[data-testid=window-kmax-${mode}]`, 'change');
  const wide = [table[1], table[Math.floor(table.length / 2)]];
  await page.waitForFunction(([s, m, w]) => { const st = window.flutterlab; return st.seq > s && document.body.dataset.live === 'idle' && st.view.state.windows[m][0] === w[0] && st.view.state.windows[m][1] === w[1]; }, [seq0, mode, wide], { timeout: 20000 });
  assert.equal(await page.getAttribute('[data-testid=update-ms]', 'data-ahead'), '', 'a typed window is computed on arrival');
  await page.waitForFunction(() => !document.querySelector('#table-status').textContent && document.body.dataset.live === 'idle', null, { timeout: 120000 });
  // (without the time limit, which a slow machine's apply may exceed)
  await page.evaluate(() => window.flutterlab.ahead(true, Infinity));
  const strip = page.locator(`[data-testid=window-strip-${mode}]`);
  await strip.scrollIntoViewIfNeeded();
  await strip.focus();
  const n = await page.$$eval('#strips .strip', (s) => s.length);
  // one arrow press, then the update it brought: its window, whether it was computed ahead,
  // and the command line's point for the page's windows then
  const press = async (key, { ahead = false } = {}) => {
    const seq = await page.evaluate(() => window.flutterlab.seq);
    await page.keyboard.press(key);
    await page.waitForFunction((s) => window.flutterlab.seq > s && document.body.dataset.live === 'idle', seq, { timeout: 20000 });
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    // (the worker has computed the step that would continue this one: the next press can use it)
    if (ahead) await page.waitForFunction(() => window.flutterlab.computedAhead === window.flutterlab.seq, null, { timeout: 20000 });
    const ws = [];
    for (let i = 0; i < n; i++) ws.push([parseFloat(await page.inputValue(`[data-testid=window-kmin-${i}]`)), parseFloat(await page.inputValue(`[data-testid=window-kmax-${i}]`))]);
    const wfile = path.join(tmp, 'ahead-windows.json');
    fs.writeFileSync(wfile, JSON.stringify(ws));
    const want = onset(cli(['analyze', 'www/data/bah-plane.json', '--windows', wfile, '--json']));
    const v = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
    if (want) assert.ok(rel(parseFloat(v), want.velocity) < 1e-6, `${key}: V ${v} vs ${want.velocity}`);
    else assert.equal(v, '', `${key}: no flutter on the command line, none on the page`);
    return { w: ws[mode], ahead: await page.getAttribute('[data-testid=update-ms]', 'data-ahead') };
  };
  try {
    // the active end up one tabular k, then on: the second step was computed ahead
    const a = await press('ArrowRight', { ahead: true });
    const b = await press('ArrowRight', { ahead: true });
    const moved = (x, y) => [0, 1].filter((e) => x[e] !== y[e]);
    assert.equal(moved(a.w, b.w).length, 1, `one end moved: ${a.w} -> ${b.w}`);
    const e = moved(a.w, b.w)[0];
    assert.equal(table.indexOf(b.w[e]) - table.indexOf(a.w[e]), 1, `${a.w} -> ${b.w}`);
    assert.notEqual(b.ahead, '', 'the step that went on was computed ahead');
    const c = await press('ArrowRight');
    assert.notEqual(c.ahead, '');
    // back the other way: computed on arrival, and the point is still the command line's
    const d = await press('ArrowLeft');
    assert.deepEqual(d.w, b.w);
    assert.equal(d.ahead, '', 'a reversal was not guessed');
  } finally {
    await page.evaluate(() => window.flutterlab.ahead(true));
  }
});

test('a held drag keeps the table\'s worker idle until the strip is released; the rows follow the release', async () => {
  const mode = onset(cli(['analyze', 'www/data/bah-plane.json', '--json'])).mode;
  await page.waitForFunction(() => !document.querySelector('#table-status').textContent && document.body.dataset.live === 'idle', null, { timeout: 120000 });
  const saved = await page.evaluate(() => window.flutterlab.view.state.windows);
  // from the automatic windows (which have a flutter point, so a sensitivity)
  await page.click('[data-testid=windows-auto]');
  await page.waitForFunction(() => !document.querySelector('#table-status').textContent && document.body.dataset.live === 'idle' && document.querySelector('[data-testid=flutter-velocity]').dataset.value !== '', null, { timeout: 120000 });
  const strip = page.locator(`[data-testid=window-strip-${mode}]`);
  await strip.scrollIntoViewIfNeeded();
  const box = await strip.boundingBox();
  // grab the band's upper end and move it up two tabular k, through the one between
  const [x0, x1] = await page.evaluate((i) => {
    const ks = window.flutterlab.view.k;
    const hi = window.flutterlab.view.state.windows[i][1];
    const c = document.querySelectorAll('#strips .strip-canvas')[i];
    const x = (k) => 6 + ((Math.log(k) - Math.log(ks[0])) / (Math.log(ks[ks.length - 1]) - Math.log(ks[0]))) * (c.getBoundingClientRect().width - 12);
    return [x(hi), x(ks[Math.min(ks.indexOf(hi) + 2, ks.length - 1)])];
  }, mode);
  assert.ok(x1 > x0 + 10, `the upper end can move up (from ${x0} to ${x1} px)`);
  await page.mouse.move(box.x + x0, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + x1, box.y + box.height / 2, { steps: 6 });
  await page.waitForFunction(() => document.body.dataset.live === 'idle', null, { timeout: 20000 });
  // held still for 800 ms (the rows' delay after an input is 150 ms): nothing computes
  const computed = await page.evaluate(() => new Promise((r) => {
    const t0 = performance.now();
    let seen = '';
    const poll = () => {
      seen ||= document.querySelector('#table-status').textContent;
      if (performance.now() - t0 > 800) r(seen); else requestAnimationFrame(poll);
    };
    poll();
  }));
  assert.equal(computed, '', `the table computed while the strip was held: ${computed}`);
  assert.ok(await page.$eval(`[data-testid=sensitivity-${mode}]`, (e) => e.classList.contains('stale')), 'the sensitivity beside the strip is marked stale during the drag');
  await page.mouse.up();
  // released: the sensitivity and the rows the drag stopped are computed
  await page.waitForFunction((i) => !document.querySelector(`[data-testid=sensitivity-${i}]`).classList.contains('stale') && !document.querySelector('#table-status').textContent, mode, { timeout: 120000 });
  // the point is the command line's for the windows on the strips
  const n = await page.$$eval('#strips .strip', (x) => x.length);
  const windows = [];
  for (let i = 0; i < n; i++) windows.push([parseFloat(await page.inputValue(`[data-testid=window-kmin-${i}]`)), parseFloat(await page.inputValue(`[data-testid=window-kmax-${i}]`))]);
  const wfile = path.join(tmp, 'held.json');
  fs.writeFileSync(wfile, JSON.stringify(windows));
  const want = onset(cli(['analyze', 'www/data/bah-plane.json', '--windows', wfile, '--json']));
  assert.ok(rel(await value('flutter-velocity'), want.velocity) < 1e-6, `V ${await value('flutter-velocity')} vs ${want.velocity}`);
  // the windows as they were, for the tests that follow (they differed from the automatic ones
  // in the flutter row only)
  await page.fill(`[data-testid=window-kmin-${mode}]`, String(saved[mode][0]));
  await page.fill(`[data-testid=window-kmax-${mode}]`, String(saved[mode][1]));
  await page.dispatchEvent(`[data-testid=window-kmax-${mode}]`, 'change');
  await page.waitForFunction((w) => document.body.dataset.live === 'idle' && JSON.stringify(window.flutterlab.view.state.windows) === w, JSON.stringify(saved), { timeout: 20000 });
});

test('dragging the Padé range strip refits Padé and minimum-state on the command line\'s --pade-range', async () => {
  const strip = page.locator('[data-testid=pade-strip] .strip-canvas');
  await strip.scrollIntoViewIfNeeded();
  const box = await strip.boundingBox();
  const table = JSON.parse(fs.readFileSync(path.join(root, 'www/data/bah-plane.json'), 'utf8')).aero[1].k;
  const hi0 = parseFloat(await page.inputValue('[data-testid=pade-range-kmax-0]'));
  const before = await page.getAttribute('[data-testid=method-table] tr[data-method="pade:4"]', 'data-pade-range');
  // grab the upper end and drag it to the right end of the axis (the largest tabular k)
  const x0 = await page.evaluate((k) => {
    const ks = window.flutterlab.info.blocks[1].k;
    const lg = (x) => Math.log(x);
    const c = document.querySelector('[data-testid=pade-strip] .strip-canvas');
    return 6 + ((lg(k) - lg(ks[0])) / (lg(ks[ks.length - 1]) - lg(ks[0]))) * (c.getBoundingClientRect().width - 12);
  }, hi0);
  await page.mouse.move(box.x + x0, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width - 6, box.y + box.height / 2, { steps: 8 });
  await page.mouse.up();
  const hi = parseFloat(await page.inputValue('[data-testid=pade-range-kmax-0]'));
  assert.ok(hi > hi0 && table.includes(hi), `dragged k_max ${hi} (was ${hi0}) is a larger tabular k`);
  await page.waitForFunction((b) => {
    const tr = document.querySelector('[data-testid=method-table] tr[data-method="pade:4"]');
    return tr && tr.dataset.padeRange && tr.dataset.padeRange !== b && tr.dataset.velocity !== undefined;
  }, before, { timeout: 60000 });
  await page.waitForFunction(() => {
    const tr = document.querySelector('[data-testid=method-table] tr[data-method="ms"]');
    return tr && tr.dataset.padeRange && !document.querySelector('#table-status').textContent;
  }, null, { timeout: 60000 });
  const lo = parseFloat(await page.inputValue('[data-testid=pade-range-kmin-0]'));
  for (const m of ['pade:4', 'ms']) {
    const want = cli(['analyze', 'www/data/bah-plane.json', '--method', m, '--pade-range', `${lo},${hi}`, '--json']);
    const tr = page.locator(`[data-testid=method-table] tr[data-method="${m}"]`);
    assert.equal(await tr.getAttribute('data-pade-range'), `${lo},${hi}`);
    const v = await tr.getAttribute('data-velocity');
    if (want.flutter_point) assert.ok(rel(parseFloat(v), want.flutter_point.velocity) < tolOf(m), `${m}: ${v} vs ${want.flutter_point.velocity}`);
    else assert.equal(v, '');
  }
  // plain least squares (no exact point) is the command line's --pade-exact off
  {
    const want = cli(['analyze', 'www/data/bah-plane.json', '--method', 'pade:4', '--pade-range', `${lo},${hi}`, '--pade-exact', 'off', '--json']);
    await page.uncheck('[data-testid=pade-exact]');
    const wv = want.flutter_point ? String(want.flutter_point.velocity) : '';
    await page.waitForFunction((w) => {
      const v = document.querySelector('[data-testid=method-table] tr[data-method="pade:4"]').dataset.velocity;
      return w === '' ? v === '' : v !== '' && Math.abs(parseFloat(v) - parseFloat(w)) <= 1e-6 * parseFloat(w);
    }, wv, { timeout: 60000 });
  }
  await page.check('[data-testid=pade-exact]');
  // reset goes back to the default rule and its range
  await page.click('[data-testid=pade-range-reset-0]');
  const want = cli(['analyze', 'www/data/bah-plane.json', '--method', 'pade:4', '--json']).pade_range;
  assert.deepEqual([parseFloat(await page.inputValue('[data-testid=pade-range-kmin-0]')), parseFloat(await page.inputValue('[data-testid=pade-range-kmax-0]'))], want);
  await page.waitForFunction((w) => document.querySelector('[data-testid=method-table] tr[data-method="pade:4"]').dataset.padeRange === w, want.join(','), { timeout: 60000 });
});

test('a sample switch loads that sample and its flutter point', async () => {
  await selectSample('goland.json');
  const want = onset(cli(['analyze', 'www/data/goland.json', '--json']));
  // Goland is stored in US units (ft/s); data-value is SI (m/s)
  assert.ok(rel(await value('flutter-velocity'), want.velocity * 0.3048) < 1e-6, `V ${await value('flutter-velocity')} vs ${want.velocity * 0.3048}`);
  assert.ok(rel(await value('flutter-frequency'), want.frequency) < 1e-6);
  assert.ok(rel(await value('flutter-dynamic-pressure'), want.dynamic_pressure * 47.88025898033584) < 1e-6);
  await page.selectOption('[data-testid=units]', 'US');
  // the page redraws in its next animation frame
  await page.waitForFunction(() => /ft\/s.*kn/.test(document.querySelector('[data-testid=flutter-velocity]').textContent), null, { timeout: 5000 });
  assert.ok(rel(await value('flutter-velocity'), want.velocity * 0.3048) < 1e-6, 'display units never change data-value');
  await page.selectOption('[data-testid=units]', 'SI');
  await page.screenshot({ path: path.join(artifacts, 'goland.png'), fullPage: true });
});

test('Full, Auto and Seed\'s rule buttons set the windows the command line uses for --windows full, auto and seed', async () => {
  let before = await selectSample('bah-plane.json');
  await page.click('[data-testid=windows-full]');
  await flutterChange(before);
  // over the whole table BAH's only onset is on a rigid-body root, which is never the flutter point
  const full = onset(cli(['analyze', 'www/data/bah-plane.json', '--windows', 'full', '--json']));
  if (full) assert.ok(rel(await value('flutter-velocity'), full.velocity) < 1e-6, `full ${await value('flutter-velocity')} vs ${full.velocity}`);
  else assert.equal(await page.getAttribute('[data-testid=flutter-velocity]', 'data-value'), '');
  before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.click('[data-testid=windows-auto]');
  await flutterChange(before);
  const auto = onset(cli(['analyze', 'www/data/bah-plane.json', '--json']));
  assert.ok(rel(await value('flutter-velocity'), auto.velocity) < 1e-6);
  before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.click('[data-testid=windows-seed]');
  await flutterChange(before);
  const seed = onset(cli(['analyze', 'www/data/bah-plane.json', '--windows', 'seed', '--json']));
  assert.ok(rel(await value('flutter-velocity'), seed.velocity) < 1e-6, `seed ${await value('flutter-velocity')} vs ${seed.velocity}`);
});

test('a dynamic-pressure sweep gives the command line\'s flutter dynamic pressure', async () => {
  await selectSample('typical-section.json');
  const before = await page.getAttribute('[data-testid=flutter-dynamic-pressure]', 'data-value');
  await page.selectOption('[data-testid=sweep-kind]', 'dynamic-pressure');
  await page.fill('[data-testid=sweep-velocity]', '220');
  await page.click('#sweep-form button[type=submit]');
  await page.waitForFunction((b) => document.querySelector('[data-testid=flutter-dynamic-pressure]').dataset.value !== b, before, { timeout: 20000 });
  await settled();
  const from = await page.inputValue('[data-testid=sweep-from]');
  const to = await page.inputValue('[data-testid=sweep-to]');
  const points = await page.inputValue('[data-testid=sweep-points]');
  const want = onset(cli(['analyze', 'www/data/typical-section.json', '--sweep', 'dynamic-pressure', '--velocity', '220', '--from', from, '--to', to, '--points', points, '--json']));
  assert.ok(rel(await value('flutter-dynamic-pressure'), want.dynamic_pressure) < 1e-6, `q ${await value('flutter-dynamic-pressure')} vs ${want.dynamic_pressure}`);
});

test('the interpolation selector gives the command line\'s --spline: p-k and the automatic windows\' exact point, and back', async () => {
  if (await page.inputValue('[data-testid=sample-select]') !== 'bah-plane.json') await selectSample('bah-plane.json');
  for (const spline of ['nastran', 'linear', 'cubic']) {
    await page.selectOption('[data-testid=sweep-spline]', spline);
    await page.click('#sweep-form button[type=submit]');
    // the new state's p-k (the table's reference row, computed again for it)
    await page.waitForFunction((sp) => { const s = window.flutterlab; return s.view.state.spline === sp && s.pk && s.pk.flutter_point && document.body.dataset.live === 'idle'; }, spline, { timeout: 60000 });
    await settled();
    const args = spline === 'cubic' ? [] : ['--spline', spline];
    const pk = onset(cli(['analyze', 'www/data/bah-plane.json', '--method', 'pk', ...args, '--json']));
    const got = await page.evaluate(() => window.flutterlab.pk.flutter_point);
    assert.ok(rel(got.velocity, pk.velocity) < 1e-6 && rel(got.frequency, pk.frequency) < 1e-6, `${spline}: p-k ${got.velocity} vs ${pk.velocity}`);
    const want = cli(['analyze', 'www/data/bah-plane.json', ...args, '--json']);
    assert.ok(rel(await value('flutter-velocity'), onset(want).velocity) < 1e-6, `${spline}: V ${await value('flutter-velocity')} vs ${onset(want).velocity}`);
    assert.ok(rel(await page.evaluate(() => window.flutterlab.result.exact_k[0]), want.exact_k[0]) < 1e-6, `${spline}: exact k`);
    assert.equal(await page.textContent('[data-testid=pk-spline]'), { nastran: ' (NASTRAN-95 PK spline)', linear: ' (linear interpolation)', cubic: '' }[spline]);
    assert.equal(await page.inputValue('[data-testid=sweep-spline]'), spline);
  }
});

test('a file dropped on the page is loaded', async () => {
  const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  const text = fs.readFileSync(path.join(root, 'www/data/typical-section-3dof.json'), 'utf8');
  const dt = await page.evaluateHandle((t) => { const d = new DataTransfer(); d.items.add(new File([t], 'dropped.json', { type: 'application/json' })); return d; }, text);
  await page.dispatchEvent('body', 'drop', { dataTransfer: dt });
  await flutterChange(before);
  const want = onset(cli(['analyze', 'www/data/typical-section-3dof.json', '--json']));
  assert.ok(rel(await value('flutter-velocity'), want.velocity) < 1e-6);
  assert.equal(await page.textContent('#dataset-name'), 'typical-section-flap3');
});

test('a Nastran set loaded through the file input is imported in the page', async () => {
  const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  const dir = path.join(root, 'tests', 'data', 'bah_plane');
  const files = fs.readdirSync(dir).filter((f) => /\.(bdf|inc|op4|f06)$/.test(f)).map((f) => path.join(dir, f));
  await page.setInputFiles('[data-testid=file-input]', files);
  await flutterChange(before);
  const out = path.join(tmp, 'bah-import.json');
  cli(['import', 'nastran', '--bdf', path.join(dir, 'bah_plane_qhh.bdf'), '--op4', path.join(dir, 'bah_plane_qhh.op4'), '--f06', path.join(dir, 'bah_plane_qhh.f06'), '-o', out]);
  const want = onset(cli(['analyze', out, '--json']));
  assert.ok(rel(await value('flutter-velocity'), want.velocity) < 1e-6);
  assert.equal(await page.isHidden('[data-testid=error]'), true);
});

test('a malformed file shows an error naming file and field, and the loaded data keeps working', async () => {
  const v = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  const bad = { schema: 'flutter-aero/1', units: 'SI', reference_length: 2, modes: [{ name: 'a', kind: 'structural' }], mass: [[1]], stiffness: [[1]], aero: [{ mach: 0, k: [0, 0.1, 0.2], q: [{ re: [[0]], im: [[0]] }, { re: [[0]], im: [[0]] }] }] };
  await page.setInputFiles('[data-testid=file-input]', { name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(bad)) });
  await page.waitForSelector('[data-testid=error]:not([hidden])');
  const msg = await page.textContent('[data-testid=error]');
  assert.match(msg, /broken\.json/);
  assert.match(msg, /aero\[0\]/);
  assert.equal(await page.getAttribute('[data-testid=flutter-velocity]', 'data-value'), v, 'the previous data set stays');
  // not JSON at all
  await page.setInputFiles('[data-testid=file-input]', { name: 'junk.json', mimeType: 'application/json', buffer: Buffer.from('{ not json') });
  await page.waitForFunction(() => /junk\.json/.test(document.querySelector('[data-testid=error]').textContent));
  // the previous data set still responds to its windows
  await page.fill('[data-testid=window-kmax-3]', '1');
  await page.dispatchEvent('[data-testid=window-kmax-3]', 'change');
  await flutterChange(v);
  assert.ok(Number.isFinite(await value('flutter-velocity')));
  await page.screenshot({ path: path.join(artifacts, 'error.png'), fullPage: true });
});

test('every file of the bad corpus dropped on the page is refused naming it, and the loaded data stays and keeps working', async () => {
  const bad = path.join(root, 'tests', 'data', 'bad');
  const bah = path.join(root, 'tests', 'data', 'bah_plane');
  const name = await page.textContent('#dataset-name');
  const v = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  const sets = [
    ...fs.readdirSync(bad).filter((f) => f.endsWith('.json') && !f.startsWith('windows-')).map((f) => ({ files: [path.join(bad, f)], expect: f })),
    // INCLUDE outside the folder: the page reads only the files dropped together, by the command line's rule
    ...['include-absolute.bdf', 'include-dotdot.bdf', 'include-device.bdf'].map((f) => ({ files: [path.join(bad, f), path.join(bah, 'bah_plane_qhh.op4')], expect: f, also: /deck's folder/ })),
    { files: [path.join(bad, 'op4-negative-columns.op4')], expect: 'op4-negative-columns.op4', also: /negative column count/ },
    { files: [path.join(bad, 'include-bomb', 'deck.bdf'), ...fs.readdirSync(path.join(bad, 'include-bomb')).filter((f) => f.endsWith('.inc')).map((f) => path.join(bad, 'include-bomb', f)), path.join(bah, 'bah_plane_qhh.op4')], expect: 'a7.inc', also: /limit of 1000 INCLUDE expansions/ },
  ];
  for (const s of sets) {
    await page.evaluate(() => { document.querySelector('[data-testid=error]').textContent = ''; });
    const t0 = Date.now();
    await page.setInputFiles('[data-testid=file-input]', s.files);
    await page.waitForFunction((e) => document.querySelector('[data-testid=error]').textContent.includes(e), s.expect, { timeout: 20000 })
      .catch(async () => assert.fail(`${s.expect}: the error says ${JSON.stringify(await page.textContent('[data-testid=error]'))}`));
    const msg = await page.textContent('[data-testid=error]');
    assert.ok(Date.now() - t0 < 10000, `${s.expect}: ${Date.now() - t0} ms`);
    assert.doesNotMatch(msg, /internal error|root:x:|undefined|NaN/, `${s.expect}: ${msg}`);
    if (s.also) assert.match(msg, s.also, msg);
    assert.equal(await page.textContent('#dataset-name'), name, `${s.expect}: the loaded data stays`);
    assert.equal(await page.getAttribute('[data-testid=flutter-velocity]', 'data-value'), v, `${s.expect}: its flutter point stays`);
  }
  // and it still answers: a window moved one tabular k moves the point as the command line says
  await page.fill('[data-testid=window-kmax-3]', '1.2');
  await page.dispatchEvent('[data-testid=window-kmax-3]', 'change');
  await flutterChange(v);
  assert.ok(Number.isFinite(await value('flutter-velocity')));
  assert.equal(consoleErrors.filter((e) => /panic|RuntimeError|unreachable/.test(e)).length, 0, consoleErrors.join('\n'));
});

test('no flutter in the range says so and leaves data-value empty', async () => {
  await selectSample('typical-section.json');
  const want = onset(cli(['analyze', 'www/data/typical-section.json', '--json']));
  assert.ok(rel(await value('flutter-velocity'), want.velocity) < 1e-6);
  // a bad sweep entry is refused with a message (no NaN) and changes nothing
  await page.fill('[data-testid=sweep-to]', '');
  await page.click('#sweep-form button[type=submit]');
  await page.waitForSelector('[data-testid=error]:not([hidden])');
  assert.match(await page.textContent('[data-testid=error]'), /sweep: “to” is not a number/);
  await page.fill('[data-testid=sweep-to]', '1');
  await page.click('#sweep-form button[type=submit]');
  await page.waitForFunction(() => /sweep range/.test(document.querySelector('[data-testid=error]').textContent));
  assert.ok(rel(await value('flutter-velocity'), want.velocity) < 1e-6, 'the previous sweep stays');
  // a sweep that stops below the flutter speed
  await page.fill('[data-testid=sweep-to]', String(0.5 * want.velocity));
  await page.click('#sweep-form button[type=submit]');
  await page.waitForFunction(() => document.querySelector('[data-testid=flutter-velocity]').dataset.value === '');
  assert.match(await page.textContent('[data-testid=flutter-velocity]'), /no flutter/);
  assert.equal(await page.getAttribute('[data-testid=flutter-frequency]', 'data-value'), '');
  assert.doesNotMatch(await page.textContent('main'), /NaN/);
});

test('closing the loop on the flap sample moves the point to the command line\'s closed-loop value', async () => {
  let before = await selectSample('typical-section-flap.json');
  const open = onset(cli(['analyze', 'www/data/typical-section-flap.json', '--json']));
  assert.ok(rel(await value('flutter-velocity'), open.velocity) < 1e-6);
  await page.check('[data-testid=loop-toggle]');
  await flutterChange(before);
  const cl = cli(['analyze', 'www/data/typical-section-flap.json', '--closed-loop', '--json']);
  assert.equal(cl.loop, 'closed');
  assert.ok(rel(await value('flutter-velocity'), onset(cl).velocity) < 1e-6, `closed loop ${await value('flutter-velocity')} vs ${onset(cl).velocity}`);
  assert.ok(rel(await value('flutter-frequency'), onset(cl).frequency) < 1e-6);
  assert.match(await page.textContent('#order'), new RegExp(`order ${cl.order}`));
  // the gain input applies on change and matches --gain
  before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.fill('[data-testid=gain]', '0.01');
  await page.dispatchEvent('[data-testid=gain]', 'change');
  await flutterChange(before);
  const g = onset(cli(['analyze', 'www/data/typical-section-flap.json', '--closed-loop', '--gain', '0.01', '--json']));
  assert.ok(rel(await value('flutter-velocity'), g.velocity) < 1e-6);
  // the table gets closed-loop rows beside the open-loop ones
  await page.waitForSelector('[data-testid=method-table] tr[data-method="pk@cl"][data-order]', { timeout: 60000 });
  await page.screenshot({ path: path.join(artifacts, 'closed-loop.png'), fullPage: true });
});

test('a root unstable before the sweep starts is flagged, not hidden', async () => {
  await selectSample('goland.json');
  assert.equal(await page.isHidden('[data-testid=unstable-at-start]'), true);
  await page.check('[data-testid=loop-toggle]');
  await page.fill('[data-testid=gain]', '-0.05');
  await page.dispatchEvent('[data-testid=gain]', 'change');
  await page.waitForSelector('[data-testid=unstable-at-start]:not([hidden])', { timeout: 30000 });
  assert.match(await page.textContent('[data-testid=unstable-at-start]'), /torsion 1/);
  const r = cli(['analyze', 'www/data/goland.json', '--closed-loop', '--gain', '-0.05', '--json']);
  assert.equal(r.unstable_at_start.length, 1);
  await page.uncheck('[data-testid=loop-toggle]');
  await page.waitForSelector('[data-testid=unstable-at-start][hidden]', { state: 'attached', timeout: 30000 });
});

test('a flutter point at a k beyond the table is named on the page as the command line names it', async () => {
  // the default typical section with its table cut at k = 0.2 (its flutter k is about 0.26)
  const short = path.join(tmp, 'ts-short.json');
  spawnSync(bin, ['generate', 'typical-section', '--k', '0,0.05,0.1,0.15,0.2', '-o', short]);
  const r = cli(['analyze', short, '--json']);
  assert.ok(r.k_warnings.some((w) => w.startsWith('the onset')), r.k_warnings.join('; '));
  const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.setInputFiles('[data-testid=file-input]', short);
  await flutterChange(before);
  await page.waitForSelector('[data-testid=k-outside-table]:not([hidden])', { timeout: 30000 });
  assert.match(await page.textContent('#k-outside-head'), new RegExp(`^${r.k_warnings.length} crossing`));
  await page.click('#k-outside-head');
  await page.waitForFunction(() => document.querySelectorAll('#k-outside-list li').length > 0);
  const text = await page.textContent('[data-testid=k-outside-table]');
  for (const w of r.k_warnings) assert.ok(text.includes(w), `${text} against ${w}`);
  assert.match(text, /above the table's largest k = 0\.2/);
  await selectSample('goland.json');
  await page.waitForSelector('[data-testid=k-outside-table][hidden]', { state: 'attached', timeout: 30000 });
});

test('once loaded the page keeps working offline', async () => {
  await context.setOffline(true);
  try {
    const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
    await page.fill('[data-testid=window-kmax-0]', '1');
    await page.dispatchEvent('[data-testid=window-kmax-0]', 'change');
    await flutterChange(before);
    assert.ok(Number.isFinite(await value('flutter-velocity')));
    // a sample fetched before is served by the page's service worker
    const b2 = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
    await page.selectOption('[data-testid=sample-select]', 'typical-section.json');
    await flutterChange(b2);
    assert.equal(await page.isHidden('[data-testid=error]'), true);
  } finally {
    await context.setOffline(false);
  }
});

test('a 40-mode wing: the page answers a click within 50 ms while the table computes, and the table finishes', async () => {
  const file = path.join(tmp, 'goland40.json');
  const g = spawnSync(bin, ['generate', 'goland', '--modes', '40', '--elements', '80', '-o', file], { encoding: 'utf8' });
  assert.equal(g.status, 0, g.stderr);
  const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.setInputFiles('[data-testid=file-input]', file);
  await flutterChange(before);
  const want = onset(cli(['analyze', file, '--json']));
  // the page shows SI; the wing's data (and the command line) are in ft/s
  const toSI = await page.evaluate(() => window.flutterlab.info.to_si.velocity);
  assert.ok(rel(await value('flutter-velocity') / toSI, want.velocity) < 1e-6);
  await page.waitForFunction(() => /computing/.test(document.querySelector('[data-testid=table-status]').textContent), null, { timeout: 20000 });
  // the delay from each click to its handler (the event's time stamp to the handler's run),
  // the page's long tasks, and the longest gap of a 10 ms timer, while the table computes
  // (the parts' longest runs so far, the load of the wing's 4.5 MB file and its first draw
  // included, are printed; from here on they are measured over the same window as the clicks)
  const atLoad = await page.evaluate(() => {
    const s = window.flutterlab.slowest;
    const before = JSON.stringify(s, (k, v) => (typeof v === 'number' ? +v.toFixed(1) : v));
    for (const k of Object.keys(s)) delete s[k];
    return before;
  });
  await page.evaluate(() => {
    window.__delays = [];
    document.addEventListener('click', (e) => window.__delays.push(performance.now() - e.timeStamp), true);
    window.__gap = 0;
    let last = performance.now();
    window.__timer = setInterval(() => { const t = performance.now(); window.__gap = Math.max(window.__gap, t - last); last = t; }, 10);
    window.__long = [];
    new PerformanceObserver((l) => { for (const e of l.getEntries()) window.__long.push(`${e.duration.toFixed(0)}ms@${(e.startTime / 1000).toFixed(2)}s`); }).observe({ type: 'longtask' });
  });
  for (let i = 0; i < 6; i++) { await page.click('#w-log'); await page.waitForTimeout(150); }
  const [delays, gap, still, long, slow] = await page.evaluate(() => { clearInterval(window.__timer); return [window.__delays, window.__gap, document.querySelector('[data-testid=table-status]').textContent, window.__long, JSON.stringify(window.flutterlab.slowest, (k, v) => (typeof v === 'number' ? +v.toFixed(1) : v))]; });
  console.log(`40-mode wing while the table computes: click delays ${delays.map((d) => d.toFixed(1)).join(', ')} ms; longest timer gap ${gap.toFixed(1)} ms; long tasks ${long.join(' ')}; slowest parts ${slow} (up to the load ${atLoad})`);
  assert.ok(still, 'the table was still computing while the clicks were answered');
  assert.equal(delays.length, 6);
  assert.ok(Math.max(...delays) < 50, `click delays ${delays.map((d) => d.toFixed(1)).join(', ')} ms`);
  // every part of the page's own work (each renderer of the redraw pass, each result handler)
  // while the table computes took less than 50 ms; the browser's long-task entries (which also hold garbage collection
  // and message decoding) and a 10 ms timer's longest gap (which also counts the time the two
  // busy workers take the machine's two cores) are printed
  for (const [part, ms] of Object.entries(JSON.parse(slow))) assert.ok(ms < 50, `${part} took ${ms} ms`);
  assert.equal(await page.isChecked('#w-log'), true, 'six clicks left the box as it was');
  // the table finishes, and its p-k row is the command line's
  await page.waitForFunction(() => [...document.querySelectorAll('[data-testid=method-table] tr[data-method]')].every((t) => t.dataset.order), null, { timeout: 600000 });
  const pk = onset(cli(['analyze', file, '--method', 'pk', '--json']));
  const row = page.locator('[data-testid=method-table] tr[data-method=pk]');
  assert.ok(rel(parseFloat(await row.getAttribute('data-velocity')) / toSI, pk.velocity) < 1e-6);
  const rows = await page.$$eval('[data-testid=method-table] tr[data-method]', (trs) => trs.map((t) => [t.dataset.method, t.dataset.order || t.textContent.slice(0, 60)]));
  assert.ok(rows.every(([, o]) => /^\d+$/.test(o)), `every row computed: ${JSON.stringify(rows)}`);
});

test('the sensitivity beside each strip is the command line\'s, and the exports read back as the command line writes them', async () => {
  if (await page.inputValue('[data-testid=sample-select]') !== 'bah-plane.json') await selectSample('bah-plane.json');
  await settled();
  // the sensitivity follows the table (it is computed in the table's worker)
  await page.waitForFunction(() => document.querySelector('[data-testid=sensitivity-0]').dataset.kmaxUp !== '' || !document.querySelector('[data-testid=sensitivity-0]').classList.contains('stale'), null, { timeout: 120000 });
  const want = cli(['sensitivity', 'www/data/bah-plane.json', '--json']);
  for (const [i, r] of want.rows.entries()) {
    const el = page.locator(`[data-testid=sensitivity-${i}]`);
    for (const [key, attr] of [['kmin_down', 'data-kmin-down'], ['kmin_up', 'data-kmin-up'], ['kmax_down', 'data-kmax-down'], ['kmax_up', 'data-kmax-up']]) {
      const got = await el.getAttribute(attr);
      if (r[key] === null) assert.equal(got, '', `row ${i} ${key}: an impossible move is empty`);
      else assert.ok(Math.abs(parseFloat(got) - r[key]) <= 1e-6 * Math.max(Math.abs(r[key]), 1e-3), `row ${i} ${key}: ${got} vs ${r[key]}`);
    }
  }
  // windows, then the report for them: byte for byte what analyze --windows W --json prints
  const save = async (id) => {
    const [d] = await Promise.all([page.waitForEvent('download', { timeout: 15000 }), page.click(`[data-testid=${id}]`)]).catch((e) => { throw new Error(`${id}: ${e.message}; console: ${consoleErrors.slice(-3).join(' | ')}`); });
    const p = path.join(tmp, d.suggestedFilename());
    await d.saveAs(p);
    return p;
  };
  const wfile = await save('export-windows');
  const report = fs.readFileSync(await save('export-json'), 'utf8');
  const r = spawnSync(bin, ['analyze', 'www/data/bah-plane.json', '--windows', wfile, '--json'], { encoding: 'utf8', cwd: root });
  assert.equal(r.status, 0, r.stderr);
  const [a, b] = [JSON.parse(report), JSON.parse(r.stdout)];
  assert.deepEqual(a.windows, b.windows);
  assert.ok(rel(a.flutter_point.velocity, b.flutter_point.velocity) < 1e-9);
  assert.deepEqual(Object.keys(a), Object.keys(b));
  // the CSV: a header and one line per root and sweep point, the flutter crossing inside it
  const csv = fs.readFileSync(await save('export-csv'), 'utf8').trim().split('\n');
  assert.equal(csv[0], 'branch,mode,velocity,dynamic_pressure,density,g,omega,f,re_p,im_p,k');
  const rows = csv.slice(1).map((l) => l.split(','));
  const fb = a.flutter_point.branch;
  const mine = rows.filter((c) => Number(c[0]) === fb && c[5] !== '').map((c) => [Number(c[2]), Number(c[5])]);
  const cross = mine.findIndex(([, g], j) => j > 0 && mine[j - 1][1] < 0 && g >= 0);
  assert.ok(cross > 0 && mine[cross - 1][0] <= a.flutter_point.velocity && mine[cross][0] >= a.flutter_point.velocity, 'the flutter branch crosses g = 0 at the flutter velocity');
  // a PNG and an SVG of each plot: the SVG holds one line per drawn series, its axes as drawn.
  // (Chromium stops a page's downloads after ten; the blobs are read where they are made.)
  await page.evaluate(() => {
    window.__restore = [URL.createObjectURL, HTMLAnchorElement.prototype.click];
    const make = URL.createObjectURL;
    URL.createObjectURL = (b) => { window.__blob = b; return make(b); };
    HTMLAnchorElement.prototype.click = function click() { window.__name = this.download; };
  });
  const blob = async (id) => {
    await page.evaluate(() => { window.__blob = null; });
    await page.click(`[data-testid=${id}]`);
    await page.waitForFunction(() => !!window.__blob, null, { timeout: 10000 });
    return Buffer.from(await page.evaluate(async () => [...new Uint8Array(await window.__blob.arrayBuffer())]));
  };
  for (const p of ['locus', 'vg', 'vf', 'fit']) {
    const png = await blob(`export-png-${p}`);
    assert.deepEqual([...png.subarray(1, 4)], [0x50, 0x4e, 0x47], `${p}: a PNG`);
    const svg = (await blob(`export-svg-${p}`)).toString('utf8');
    assert.match(svg, /^<svg xmlns="http:\/\/www.w3.org\/2000\/svg"/);
    assert.ok((svg.match(/<polyline /g) || []).length >= 1, `${p}: its curves`);
    const canvas = await page.$eval(`#p-${p} canvas`, (c) => [c.style.width, c.style.height]);
    assert.match(svg, new RegExp(`width="${parseFloat(canvas[0])}" height="${parseFloat(canvas[1])}"`), `${p}: the canvas's size`);
  }
  await page.evaluate(() => { [URL.createObjectURL, HTMLAnchorElement.prototype.click] = window.__restore; });
});

test('a share link opened in a fresh browser gives the same view and flutter point', async () => {
  const check = async (prepare, what) => {
    await prepare();
    await settled();
    // (the link of the latest view: body[data-share] numbers the view its link is for)
    await page.waitForFunction(() => document.body.dataset.share === String(window.flutterlab.shareSeq) && document.body.dataset.live === 'idle', null, { timeout: 20000 });
    const href = await page.getAttribute('[data-testid=share-link]', 'href');
    const v = await value('flutter-velocity');
    const n = await page.$$eval('#strips .strip', (x) => x.length);
    const windows = async (p) => { const w = []; for (let i = 0; i < n; i++) w.push([await p.inputValue(`[data-testid=window-kmin-${i}]`), await p.inputValue(`[data-testid=window-kmax-${i}]`)]); return w; };
    const mine = await windows(page);
    const units = await page.inputValue('[data-testid=units]');
    const { ctx: fresh, page: p2 } = await openFresh('share', href);
    try {
      const v2 = parseFloat(await p2.getAttribute('[data-testid=flutter-velocity]', 'data-value'));
      assert.ok(rel(v2, v) < 1e-9, `${what}: V ${v2} vs ${v}`);
      assert.deepEqual(await windows(p2), mine, `${what}: the windows`);
      assert.equal(await p2.inputValue('[data-testid=units]'), units);
      assert.equal(await p2.isHidden('[data-testid=error]'), true, `${what}: ${await p2.textContent('[data-testid=error]')}`);
    } finally { await fresh.close(); }
    return href;
  };
  // a sample with a moved window, US units
  await check(async () => {
    if (await page.inputValue('[data-testid=sample-select]') !== 'bah-plane.json') await selectSample('bah-plane.json');
    await settled();
    const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
    await page.fill('[data-testid=window-kmax-3]', '1.2');
    await page.dispatchEvent('[data-testid=window-kmax-3]', 'change');
    await flutterChange(before);
    await page.selectOption('[data-testid=units]', 'US');
  }, 'sample');
  // the user's own data set travels in the link (deflated, under the 64 KB limit)
  const href = await check(async () => {
    const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
    await page.setInputFiles('[data-testid=file-input]', path.join(root, 'www/data/typical-section-3dof.json'));
    await flutterChange(before);
  }, 'own data');
  assert.ok(href.length < 100000, `link of ${href.length} characters`);
  await page.selectOption('[data-testid=units]', 'SI');
});

test('axe-core finds no WCAG 2 A or AA violation on the opening view, with the control panel open and with the lab open', async () => {
  // (the page's CSP refuses injected scripts: this context lets axe in)
  const ctx = await freshBrowser('axe', { bypassCSP: true });
  try {
    const p = ctx.pages()[0] || (await ctx.newPage());
    const audit = async (what) => {
      await p.waitForFunction(() => document.body.dataset.live === 'idle', null, { timeout: 30000 });
      await p.addScriptTag({ path: path.join(root, 'node_modules', 'axe-core', 'axe.min.js') });
      const v = await p.evaluate(async () => (await window.axe.run(document, { runOnly: { type: 'tag', values: ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa'] } })).violations.map((x) => `${x.id} (${x.impact}): ${x.nodes.slice(0, 3).map((n) => n.target.join(' ')).join('; ')}`));
      assert.deepEqual(v, [], `${what}:\n${v.join('\n')}`);
    };
    await p.goto(server.url);
    await p.waitForSelector('body[data-ready=true]', { timeout: 60000 });
    await audit('the opening view');
    const before = await p.getAttribute('[data-testid=flutter-velocity]', 'data-value');
    await p.selectOption('[data-testid=sample-select]', 'typical-section-flap.json');
    await p.waitForFunction((b) => document.querySelector('[data-testid=flutter-velocity]').dataset.value !== b, before, { timeout: 20000 });
    await p.waitForSelector('#control:not([hidden])');
    await audit('the control panel open');
    await p.click('[data-testid=lab-open]');
    await labSolved(p);
    await audit('the lab open');
  } finally { await ctx.close(); }
});

test('plots zoom about the pointer, pan, reset on double-click, hide a mode from the legend and pin ghosts', async () => {
  if (await page.inputValue('[data-testid=sample-select]') !== 'bah-plane.json') await selectSample('bah-plane.json');
  await settled();
  const axes = () => page.evaluate(() => { const d = document.querySelector('#p-vg').dataset; return [+d.x0, +d.x1, +d.y0, +d.y1, d.zoomed]; });
  const frame = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const a0 = await axes();
  await page.locator('#p-vg canvas').scrollIntoViewIfNeeded();
  const box = await page.locator('#p-vg canvas').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.wheel(0, -300);
  await frame();
  const a1 = await axes();
  assert.equal(a1[4], 'true');
  assert.ok(a1[1] - a1[0] < 0.9 * (a0[1] - a0[0]), `zoomed in: ${a0} -> ${a1}`);
  // a drag pans by the pointer's move
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 - 60, box.y + box.height / 2, { steps: 4 });
  await page.mouse.up();
  await frame();
  const a2 = await axes();
  assert.ok(a2[0] > a1[0] && Math.abs((a2[1] - a2[0]) - (a1[1] - a1[0])) < 1e-9 * (a1[1] - a1[0]), `panned: ${a1} -> ${a2}`);
  await page.dblclick('#p-vg canvas');
  await frame();
  assert.deepEqual(await axes(), a0, 'double-click resets');
  // the legend hides a mode and shows it again
  const item = page.locator('#p-vg .legend-item').first();
  await item.click();
  assert.equal(await item.getAttribute('aria-pressed'), 'false');
  await item.click();
  assert.equal(await item.getAttribute('aria-pressed'), 'true');
  // pin, move a window: the pinned curves stay as ghosts beside the new ones
  await page.click('[data-testid=pin]');
  const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.fill('[data-testid=window-kmax-3]', '0.5');
  await page.dispatchEvent('[data-testid=window-kmax-3]', 'change');
  await flutterChange(before);
  assert.ok(await page.evaluate(() => !!window.flutterlab.pinned && window.flutterlab.pinned.vg.length > 0));
  await page.click('[data-testid=unpin]');
  assert.equal(await page.evaluate(() => window.flutterlab.pinned), null);
});

test('the window map of the flutter row is the command line\'s --map: keys and the pointer read its cells, a click uses that window', async () => {
  if (await page.inputValue('[data-testid=sample-select]') !== 'bah-plane.json') await selectSample('bah-plane.json');
  await page.click('[data-testid=windows-auto]');
  await settled();
  // (the map is of the live state once its state is the view's)
  await page.waitForFunction(() => { const d = document.querySelector('[data-testid=sensitivity-map]').dataset; return d.complete === 'true' && d.state === JSON.stringify(window.flutterlab.view.state); }, null, { timeout: 120000 });
  const box = page.locator('[data-testid=sensitivity-map]');
  const row = Number(await box.getAttribute('data-row'));
  assert.equal(row, onset(cli(['analyze', 'www/data/bah-plane.json', '--json'])).mode, 'the map opens on the flutter mode\'s row');
  const want = cli(['sensitivity', 'www/data/bah-plane.json', '--map', String(row), '--json']);
  assert.equal(await box.getAttribute('data-current'), want.current.join(','));
  assert.ok(rel(parseFloat(await box.getAttribute('data-base')), want.base) < 1e-9);
  const n = want.k.length;
  const readout = async () => page.$eval('[data-testid=sensitivity-map-readout]', (e) => ({ ...e.dataset, text: e.textContent }));
  const check = async (a, b, how) => {
    const r = await readout();
    assert.equal(parseFloat(r.kmin), want.k[a], `${how}: k_min of [${a}][${b}]`);
    assert.equal(parseFloat(r.kmax), want.k[b], `${how}: k_max of [${a}][${b}]`);
    const v = want.values[a][b];
    if (v === null) assert.equal(r.value, '', `${how}: [${a}][${b}] has no flutter point or too few k: ${r.text}`);
    else assert.ok(rel(parseFloat(r.value), v) < 1e-6, `${how}: [${a}][${b}] ${r.value} vs the command line's ${v}`);
    return r;
  };
  // the arrow keys walk from the current window to cells with and without a flutter point
  await page.focus('[data-testid=sensitivity-map] canvas');
  let [a, b] = want.current;
  const go = async (ta, tb) => {
    while (a !== ta) { await page.keyboard.press(a < ta ? 'ArrowRight' : 'ArrowLeft'); a += a < ta ? 1 : -1; }
    while (b !== tb) { await page.keyboard.press(b < tb ? 'ArrowUp' : 'ArrowDown'); b += b < tb ? 1 : -1; }
    await check(a, b, 'keys');
  };
  const cells = [];
  for (let i = 0; i < n; i++) for (let j = i + 2; j < n; j++) cells.push([i, j]);
  const some = cells.filter(([i, j]) => want.values[i][j] !== null);
  const none = cells.filter(([i, j]) => want.values[i][j] === null);
  assert.ok(some.length > 5 && none.length > 0, `${some.length} cells with flutter, ${none.length} without`);
  for (const [i, j] of [want.current, some[0], some[Math.floor(some.length / 2)], none[0], some[some.length - 1]]) await go(i, j);
  // the pointer reads the cell under it; a click uses its window
  const [ta, tb] = some[Math.floor(some.length / 3)];
  const d = await box.evaluate((e) => ({ cell: +e.dataset.cell, l: +e.dataset.padLeft, b: +e.dataset.padBottom }));
  await page.locator('[data-testid=sensitivity-map] canvas').scrollIntoViewIfNeeded();
  const c = await page.locator('[data-testid=sensitivity-map] canvas').boundingBox();
  const x = c.x + d.l + (ta + 0.5) * d.cell, y = c.y + c.height - d.b - (tb + 0.5) * d.cell;
  await page.mouse.move(x, y);
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(r)));
  await check(ta, tb, 'pointer');
  const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.mouse.click(x, y);
  if (rel(want.values[ta][tb], parseFloat(before)) > 1e-12) await flutterChange(before);
  else await settled();
  assert.ok(rel(await value('flutter-velocity'), want.values[ta][tb]) < 1e-6, 'the clicked window gives the cell\'s flutter point');
  assert.equal(parseFloat(await page.inputValue(`[data-testid=window-kmin-${row}]`)), want.k[ta]);
  assert.equal(parseFloat(await page.inputValue(`[data-testid=window-kmax-${row}]`)), want.k[tb]);
  await page.click('[data-testid=windows-auto]');
  await settled();
});

test('the root locus is labelled along its branches by V or by q_D, where the command line\'s roots pass those values, with arrows the way they grow', async () => {
  if (await page.inputValue('[data-testid=sample-select]') !== 'bah-plane.json') await selectSample('bah-plane.json');
  await settled();
  const roots = cli(['analyze', 'www/data/bah-plane.json', '--json', '--roots']).roots;
  const frame = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  for (const [param, key] of [['q', 'dynamic_pressure'], ['V', 'velocity']]) {
    await page.selectOption('[data-testid=locus-param]', param);
    await frame();
    const marks = JSON.parse(await page.getAttribute('#p-locus', 'data-along'));
    assert.ok(marks.length >= 4, `${param}: ${marks.length} labels`);
    const values = [...new Set(marks.map((m) => m.value))].sort((x, y) => x - y);
    assert.ok(values.length >= 3, `${param}: nice values ${values}`);
    for (const m of marks) {
      const br = roots.find((r) => r.branch === m.branch);
      assert.ok(br, `branch ${m.branch}`);
      const p = br.points;
      const j = p.findIndex((pt, i) => i + 1 < p.length && pt[key] <= m.value && m.value <= p[i + 1][key]);
      assert.ok(j >= 0, `${param} = ${m.value} lies on branch ${m.branch}`);
      const f = (m.value - p[j][key]) / (p[j + 1][key] - p[j][key]);
      const [x, y] = [p[j].re + f * (p[j + 1].re - p[j].re), p[j].im + f * (p[j + 1].im - p[j].im)];
      const scale = Math.hypot(p[j].re, p[j].im, p[j + 1].re, p[j + 1].im);
      assert.ok(Math.hypot(m.x - x, m.y - y) <= 1e-6 * scale, `${param} = ${m.value} on branch ${m.branch}: (${m.x}, ${m.y}) vs (${x}, ${y})`);
      // the arrow points from the root at the lower value to the root at the higher one; a root
      // that does not move (its step within rounding of its size) has none
      const [ux, uy] = [p[j + 1].re - p[j].re, p[j + 1].im - p[j].im];
      if (m.dx === 0 && m.dy === 0) assert.ok(Math.hypot(ux, uy) <= 1e-8 * scale, `${param} = ${m.value} on branch ${m.branch}: no arrow, but the root moves by ${Math.hypot(ux, uy)}`);
      else assert.ok(m.dx * ux + m.dy * uy > 0, `${param} = ${m.value} on branch ${m.branch}: the arrow points the way ${param} grows`);
    }
  }
});

test('the lab makes the command line\'s typical section, its point follows a parameter, and the study meets the exact solve', async () => {
  await page.click('[data-testid=lab-open]');
  await labSolved(page);
  await settled();
  const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.fill('[data-testid=lab-mu]', '40');
  await page.dispatchEvent('[data-testid=lab-mu]', 'change');
  await flutterChange(before);
  await labSolved(page, { mu: 40 });
  const file = path.join(tmp, 'lab-mu40.json');
  const g = spawnSync(bin, ['generate', 'typical-section', '--mu', '40', '-o', file], { encoding: 'utf8' });
  assert.equal(g.status, 0, g.stderr);
  const want = onset(cli(['analyze', file, '--json']));
  const v = await value('flutter-velocity');
  assert.ok(rel(v, want.velocity) < 1e-6, `lab V ${v} vs generate + analyze ${want.velocity}`);
  // the non-Padé point with automatic windows meets the exact zero-damping solve (the method's
  // accuracy on Theodorsen's forces; the seed's claim for tight windows)
  const exact = parseFloat(await page.getAttribute('[data-testid=lab-exact]', 'data-u'));
  assert.ok(rel(v, exact) < 5e-3, `non-Padé ${v} vs exact ${exact}`);
  // the study over mu = 20 ... 60 passes through the current point
  await page.fill('#lab-from', '20');
  await page.fill('#lab-to', '60');
  await page.click('[data-testid=lab-study]');
  await page.waitForFunction(() => document.querySelector('#p-study').dataset.points === '41', null, { timeout: 60000 });
  const st = JSON.parse(await page.getAttribute('#p-study', 'data-study'));
  const i = st.value.findIndex((x) => Math.abs(x - 40) < 1e-9);
  assert.ok(i >= 0, 'mu = 40 is a study point');
  assert.ok(rel(st.nonpade_u[i], v / (1 * 100)) < 1e-6, `study ${st.nonpade_u[i]} vs the page's ${v / 100}`);
  assert.ok(rel(st.exact_u[i], exact / 100) < 1e-9);
  // the exact curve rises with mu (U_F / (b omega_theta) grows about as the root of the mass ratio)
  assert.ok(st.exact_u[40] > st.exact_u[0]);
  await page.screenshot({ path: path.join(artifacts, 'lab.png'), fullPage: true });
  // the share link carries the lab's parameters with its data set
  await page.fill('[data-testid=lab-sigma]', '0.5');
  await page.dispatchEvent('[data-testid=lab-sigma]', 'change');
  // (the link is made 300 ms after the last change, which is the lab's parameters: the one of
  // the latest view)
  await page.waitForFunction(() => window.flutterlab.labParams && window.flutterlab.labParams.sigma === 0.5 && document.body.dataset.share === String(window.flutterlab.shareSeq) && document.body.dataset.live === 'idle', null, { timeout: 20000 });
  const href = await page.getAttribute('[data-testid=share-link]', 'href');
  const v2 = await value('flutter-velocity');
  const { ctx: fresh, page: p2 } = await openFresh('lab-share', href);
  try {
    assert.equal(await p2.inputValue('[data-testid=lab-mu]'), '40');
    assert.equal(await p2.inputValue('[data-testid=lab-sigma]'), '0.5');
    assert.equal(await p2.isVisible('[data-testid=lab-mu]'), true, 'the lab is open');
    assert.ok(rel(parseFloat(await p2.getAttribute('[data-testid=flutter-velocity]', 'data-value')), v2) < 1e-9);
  } finally { await fresh.close(); }
});

test('the lab\'s flap adds a third mode through the command line\'s --flap, its parameters move the point, and the study runs over them', async () => {
  if (await page.getAttribute('[data-testid=lab-open]', 'aria-expanded') !== 'true') {
    await page.click('[data-testid=lab-open]');
    await labSolved(page);
  }
  await settled();
  const opt = { a: '--a', x_theta: '--x-theta', mu: '--mu', r2: '--r2', sigma: '--sigma', omega_theta: '--omega-theta', b: '--b', density: '--density', c: '--c', x_beta: '--x-beta', r2_beta: '--r2-beta', omega_beta: '--omega-beta' };
  const generated = async (tag) => {
    const p = await page.evaluate(() => window.flutterlab.labParams);
    const args = ['generate', 'typical-section', ...(p.flap ? ['--flap'] : [])];
    for (const [k, o] of Object.entries(opt)) if (typeof p[k] === 'number') args.push(o, String(p[k]));
    const file = path.join(tmp, `lab-${tag}.json`);
    const g = spawnSync(bin, [...args, '-o', file], { encoding: 'utf8' });
    assert.equal(g.status, 0, g.stderr);
    return { p, want: onset(cli(['analyze', file, '--json'])) };
  };
  // the flap on: three rows, the command line's three-mode section
  // (the comparison rows arriving from the table's worker reflow the summary above the lab: wait
  // for them, so that the click lands where the box is)
  await page.waitForFunction(() => !document.querySelector('#table-status').textContent && document.querySelector('[data-testid=pk-velocity]').textContent !== 'computing…', null, { timeout: 60000 });
  let before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.check('[data-testid=lab-flap]');
  await flutterChange(before);
  await page.waitForFunction(() => window.flutterlab.labParams && window.flutterlab.labParams.flap === true && document.body.dataset.live === 'idle', null, { timeout: 20000 });
  assert.equal(await page.evaluate(() => window.flutterlab.info.n), 3);
  let { want } = await generated('flap');
  assert.ok(rel(await value('flutter-velocity'), want.velocity) < 1e-6, `flap on: ${await value('flutter-velocity')} vs ${want.velocity}`);
  // a softer hinge spring: the flap's own frequency falls toward pitch and the point moves
  const v0 = await value('flutter-velocity');
  before = String(v0);
  await page.fill('[data-testid=lab-omega-beta]', '120');
  await page.dispatchEvent('[data-testid=lab-omega-beta]', 'change');
  await flutterChange(before);
  await page.waitForFunction(() => window.flutterlab.labParams.omega_beta === 120 && document.body.dataset.live === 'idle', null, { timeout: 20000 });
  ({ want } = await generated('flap-soft'));
  const v = await value('flutter-velocity');
  assert.ok(rel(v, want.velocity) < 1e-6, `omega_beta 120: ${v} vs ${want.velocity}`);
  assert.ok(rel(v, v0) > 1e-4, `the point moved: ${v0} -> ${v}`);
  // the non-Padé point meets the three-mode exact zero-damping solve
  await labSolved(page, { flap: true, omega_beta: 120 });
  const exact = parseFloat(await page.getAttribute('[data-testid=lab-exact]', 'data-u'));
  assert.ok(rel(v, exact) < 1e-2, `non-Padé ${v} vs exact ${exact}`);
  // the study runs over a flap parameter and passes through the current point
  await page.selectOption('#lab-param', 'omega_beta');
  await page.fill('#lab-from', '80');
  await page.fill('#lab-to', '160');
  await page.evaluate(() => { delete document.querySelector('#p-study').dataset.points; });
  await page.click('[data-testid=lab-study]');
  await page.waitForFunction(() => document.querySelector('#p-study').dataset.points === '41', null, { timeout: 60000 });
  const st = JSON.parse(await page.getAttribute('#p-study', 'data-study'));
  assert.equal(st.name, 'omega_beta');
  const i = st.value.findIndex((x) => Math.abs(x - 120) < 1e-9);
  const p = await page.evaluate(() => window.flutterlab.labParams);
  assert.ok(i >= 0 && rel(st.nonpade_u[i], v / (p.b * p.omega_theta)) < 1e-6, `study ${st.nonpade_u[i]} vs the page's ${v / (p.b * p.omega_theta)}`);
  assert.ok(rel(st.exact_u[i], exact / (p.b * p.omega_theta)) < 1e-9);
  // the share link carries the flap: a fresh browser reopens the three modes and the point
  await page.fill('[data-testid=lab-x-beta]', String(p.x_beta));
  await page.dispatchEvent('[data-testid=lab-x-beta]', 'change');
  await page.waitForFunction(() => window.flutterlab.labParams.flap === true && window.flutterlab.labParams.omega_beta === 120 && document.body.dataset.share === String(window.flutterlab.shareSeq) && document.body.dataset.live === 'idle', null, { timeout: 20000 });
  const href = await page.getAttribute('[data-testid=share-link]', 'href');
  const { ctx, page: q } = await openFresh('flap-link', href);
  try {
    assert.ok(rel(parseFloat(await q.getAttribute('[data-testid=flutter-velocity]', 'data-value')), v) < 1e-9, 'the link gives the same flutter point');
    assert.equal(await q.isChecked('[data-testid=lab-flap]'), true);
    assert.equal(parseFloat(await q.inputValue('[data-testid=lab-omega-beta]')), 120);
    assert.equal(await q.evaluate(() => window.flutterlab.info.n), 3);
  } finally { await ctx.close(); }
  // off again: two modes
  before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.uncheck('[data-testid=lab-flap]');
  await flutterChange(before);
  assert.equal(await page.evaluate(() => window.flutterlab.info.n), 2);
});

test('no console errors and no request outside the page\'s origin', () => {
  assert.deepEqual(consoleErrors, []);
  assert.deepEqual(foreign, []);
});
