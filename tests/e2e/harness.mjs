// The browser tests' harness: each test file gets one headless Chromium (Debian's, driven by
// playwright-core) and one static server for dist/ on a free port, both started with its first
// test and ended after its last; each test gets a fresh browser context (nothing cached, no
// state left by another test) on the page, a temporary folder of its own, and a guard that
// fails that test on a console error, an uncaught page error or a request outside the page's
// origin. The page's results are checked against the command line (`cli`), the independent
// route to the same numbers.
import test, { after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { serve } from '../../scripts/serve.mjs';
import { root, targetDir } from '../../scripts/lib.mjs';
import { CHROMIUM_ARGS } from '../../scripts/chromium.mjs';

export { root };
export const dist = path.join(root, 'dist');
/** Where the screenshots go. */
export const artifacts = path.join(root, 'test-results');
export const bin = path.join(targetDir, 'release', 'flutterlab');

/** The command line on `args` (it must exit 0): the parsed report with --json, else stdout. */
export function cli(args) {
  const r = spawnSync(bin, args, { encoding: 'utf8', cwd: root });
  assert.equal(r.status, 0, `flutterlab ${args.join(' ')}: ${r.stderr}`);
  return args.includes('--json') ? JSON.parse(r.stdout) : r.stdout;
}
export const onset = (report) => report.flutter_point;
export const rel = (a, b) => Math.abs(a - b) / Math.abs(b);
// the minimum-state fit is iterated until one iteration lowers its error by less than 1e-5
// (fit::minstate::MS_TOL): wasm and native round differently, may stop a few iterations apart,
// and agree to about that; every other method is a direct solve and agrees to 1e-6
export const tolOf = (m) => (m.startsWith('ms') ? 1e-5 : 1e-6);
/** The k of the BAH plane's table (its second aero block, the page's Mach 0.2). */
export const bahK = () => JSON.parse(fs.readFileSync(path.join(root, 'www/data/bah-plane.json'), 'utf8')).aero[1].k;

// the file's browser and server, started by its first test
let shared = null;
function start() {
  shared ??= (async () => {
    if (!fs.existsSync(bin)) spawnSync('cargo', ['build', '--release', '--bin', 'flutterlab'], { cwd: root, stdio: 'inherit' });
    assert.ok(fs.existsSync(bin), `${bin} is built (cargo build --release)`);
    assert.ok(fs.existsSync(path.join(dist, 'index.html')), 'dist/ is built (npm run build)');
    fs.mkdirSync(artifacts, { recursive: true });
    const server = await serve(dist, 0);
    const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: CHROMIUM_ARGS, headless: true });
    return { server, browser, url: server.url, origin: new URL(server.url).origin };
  })();
  return shared;
}
after(async () => {
  const s = shared && (await shared.catch(() => null));
  if (!s) return;
  await s.browser.close();
  s.server.server.close();
});

/** Load `href` in `page` and wait until the page is ready and the live worker idle. */
export async function load(page, href) {
  await page.goto(href);
  await page.waitForSelector('body[data-ready=true]', { timeout: 60000 });
  await page.waitForFunction(() => document.body.dataset.live === 'idle', null, { timeout: 20000 });
}

/**
 * A browser test. `fn(s)` runs with s = {
 *   page: the page, loaded (`options.path`, e.g. '?sample=goland.json', after the server's
 *     address; the default sample without it), in a fresh context (`options.context`: extra
 *     context options, such as bypassCSP);
 *   context, url (the server's address);
 *   tmp(name): a path in the test's own temporary folder;
 *   open(href, contextOptions): the page at href in another fresh context (a fresh browser's
 *     view of a link), loaded; closed with the test;
 *   errors: the console errors and page errors so far, of every page of the test;
 * }. Everything it made is closed and removed when it ends, also when it fails; then the test
 * fails if any page logged an error or asked for anything outside the page's origin.
 */
export function e2e(name, fn, options = {}) {
  test(name, async () => {
    const { browser, url, origin } = await start();
    const errors = [];
    const foreign = [];
    const contexts = [];
    let folder = null;
    const fresh = async (extra = {}) => {
      const context = await browser.newContext({ viewport: { width: 1400, height: 1000 }, ...extra });
      contexts.push(context);
      context.on('page', (p) => {
        p.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
        p.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
      });
      context.on('request', (r) => {
        const u = new URL(r.url());
        if (!['data:', 'blob:'].includes(u.protocol) && u.origin !== origin) foreign.push(r.url());
      });
      return context;
    };
    const open = async (href, extra) => {
      const page = await (await fresh(extra)).newPage();
      await load(page, href);
      return page;
    };
    try {
      const context = await fresh(options.context);
      const page = await context.newPage();
      await load(page, url + (options.path || ''));
      const tmp = (file) => {
        folder ??= fs.mkdtempSync(path.join(os.tmpdir(), 'flutterlab-e2e-'));
        return path.join(folder, file);
      };
      await fn({ page, context, url, tmp, open, errors });
    } finally {
      try {
        for (const c of contexts) await c.close();
      } finally {
        if (folder) fs.rmSync(folder, { recursive: true, force: true });
      }
    }
    assert.deepEqual(errors, [], 'console and page errors');
    assert.deepEqual(foreign, [], 'requests outside the page\'s origin');
  });
}

// --- waits for the state a test caused ------------------------------------------------------

/** The data-value of a summary field (SI), as a number. */
export const value = async (page, id) => parseFloat(await page.getAttribute(`[data-testid=${id}]`, 'data-value'));
/** The data-value of the flutter velocity as the page has it (a string; '' for no flutter). */
export const velocityText = (page) => page.getAttribute('[data-testid=flutter-velocity]', 'data-value');

/** Two animation frames: the store's redraw of what arrived has run. */
export const frames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

/** The live worker has answered every intent sent, and the page has drawn the last answer. */
export async function settled(page) {
  await page.waitForFunction(() => document.body.dataset.live === 'idle', null, { timeout: 20000 });
  await frames(page);
}

/** Wait until the flutter point differs from `before` (its data-value) and the page settled. */
export async function flutterChange(page, before) {
  await page.waitForFunction((b) => document.querySelector('[data-testid=flutter-velocity]').dataset.value !== b, before, { timeout: 20000 });
  await settled(page);
}

/** Pick a sample (another than the one open) and wait for its flutter point; returns it. */
export async function selectSample(page, file) {
  const before = await velocityText(page);
  assert.notEqual(await page.inputValue('[data-testid=sample-select]'), file, `${file} is not open yet`);
  await page.selectOption('[data-testid=sample-select]', file);
  await flutterChange(page, before);
  return velocityText(page);
}

/** Type a window end (kmin or kmax) of `row` and apply it (its change event). */
export async function setWindowEnd(page, row, end, k) {
  await page.fill(`[data-testid=window-${end}-${row}]`, String(k));
  await page.dispatchEvent(`[data-testid=window-${end}-${row}]`, 'change');
}

/** Every strip's window as its two inputs show it: [[kmin, kmax]] as numbers (or as the
 *  inputs' text with `text`). */
export async function windowsOf(page, { text = false } = {}) {
  const n = await page.$$eval('#strips .strip', (s) => s.length);
  const w = [];
  for (let i = 0; i < n; i++) {
    const ends = [await page.inputValue(`[data-testid=window-kmin-${i}]`), await page.inputValue(`[data-testid=window-kmax-${i}]`)];
    w.push(text ? ends : ends.map(parseFloat));
  }
  return w;
}

/** The share link of the page's latest view, once made: body[data-share] numbers the view its
 *  link is for and store.shareSeq the latest view (and the live worker is idle). */
export async function shareLink(page) {
  await page.waitForFunction(() => document.body.dataset.share === String(window.flutterlab.shareSeq) && document.body.dataset.live === 'idle', null, { timeout: 20000 });
  return page.getAttribute('[data-testid=share-link]', 'href');
}

/** Wait until the lab's exact solve is of its current parameters, and these hold `want`'s
 *  values (the parameters a test set), with the live worker idle. */
export async function labSolved(page, want = {}) {
  await page.waitForFunction((w) => {
    const p = window.flutterlab.labParams;
    const e = document.querySelector('[data-testid=lab-exact]');
    return p && e.dataset.u !== '' && e.dataset.params === JSON.stringify(p) && Object.entries(w).every(([k, v]) => p[k] === v) && document.body.dataset.live === 'idle';
  }, want, { timeout: 20000 });
}

/** The comparison table has computed every row it was asked for, and none waits to start
 *  (store.tableIdle: not its status line, which is empty too while rows wait for the input to
 *  rest), with the live worker idle. */
export async function tableDone(page, timeout = 120000) {
  await page.waitForFunction(() => window.flutterlab.tableIdle() && document.body.dataset.live === 'idle', null, { timeout });
}
