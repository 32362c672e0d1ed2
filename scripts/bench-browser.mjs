// `npm run bench` (browser part), in headless Chromium. A benchmark, not a test: it prints
// medians and never fails on speed.
// 1. Page load: from navigation to the first flutter point on screen (body[data-ready-ms]), BAH
//    plane, in fresh browser contexts (nothing cached); and to the frame after the one that drew
//    it, which lays out what shows results below the strips (body[data-shown-ms]). The wait does
//    not touch the page while it loads: one DevTools evaluation of a promise on body[data-ready]
//    (Playwright's waitForSelector injects its selector engine, about 30 ms of parsing on the
//    page's thread, into the middle of the load; LOAD_WAIT=selector measures that way).
// 2. The live drag with the mouse: the flutter mode's strip (data-testid=window-strip-<i>) is
//    grabbed right of its window, which moves k_max there, then dragged left and right across
//    the tabular k, four times (REPS; about 48 updates, for a steadier median than two gave);
//    each frame that moved the window runs the page's one update (refit of that
//    row, the sweep continued from the previous frame, tracking, crossings, summary, plots, the
//    live table row); data-testid=update-ms shows the round trip of each intent to the live
//    worker and back (the apply in wasm, both structured clones, the wait for the worker).
//    The page's worker computes the drag's next tabular k ahead while it waits (js/worker.js);
//    the figures are split into the updates it had computed ahead and the others, and the same
//    drag is measured again with that off.
// 3. The same through the number inputs (k_max between two tabular k), as before.
// 4. The lab (2-DOF typical section): from an input event of mu to the frame that shows the
//    new flutter point (the data made again by the generator, opened, analyzed, drawn), and to
//    the exact solve's line beside it.
// 5. The drag's apply without the page, for the host's speed at that minute: the same wasm in
//    Node's V8 on one core, k_max of the flutter row across the tabular k as the mouse drag
//    moves it, back to back and with 20 ms between applies (a drag's pace).
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { build } from './build.mjs';
import { serve } from './serve.mjs';
import { ensureNpm } from './lib.mjs';
import { ensureChromium, CHROMIUM_ARGS } from './chromium.mjs';

ensureNpm();
// (imported once npm installed it: `npm run bench` on a fresh clone)
const { chromium } = await import('playwright-core');
const exe = ensureChromium();
const dist = process.env.NO_BUILD ? path.resolve('dist') : build();
const s = await serve(dist, 0);
const browser = await chromium.launch({ executablePath: exe, args: CHROMIUM_ARGS, headless: true });
// a failure on the way still closes the browser (a browser killed with the process leaves its
// profile's lock folder in the system's temporary folder)
process.on('uncaughtException', async (e) => {
  console.error(e);
  await browser.close().catch(() => {});
  process.exit(1);
});
const median = (a) => { const t = [...a].sort((x, y) => x - y); return t[Math.floor(t.length / 2)]; };
const pct = (a, p) => { const t = [...a].sort((x, y) => x - y); return t[Math.min(t.length - 1, Math.floor(p * t.length))]; };

// 1. page load
const loads = [];
const opens = [];
const shown = [];
for (let i = 0; i < Number(process.env.LOADS || 9); i++) {
  const ctx = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
  const page = await ctx.newPage();
  await page.goto(s.url);
  if (process.env.LOAD_WAIT === 'selector') await page.waitForSelector('body[data-ready=true]', { timeout: 60000 });
  else {
    const cdp = await ctx.newCDPSession(page);
    // (the promise fails after 60 s, as waitForSelector would)
    const r = await cdp.send('Runtime.evaluate', { awaitPromise: true, expression: "new Promise((r, no) => { const b = document.body; const ok = () => b.dataset.ready === 'true'; if (ok()) r(1); else new MutationObserver(() => ok() && r(1)).observe(b, { attributes: true }); setTimeout(() => no(new Error('the page was not ready after 60 s')), 60000); })" });
    if (r.exceptionDetails) throw new Error(`page load ${i}: ${r.exceptionDetails.exception?.description || r.exceptionDetails.text}`);
  }
  // (and the frame after it, which lays out what shows results below the strips: style.css,
  // .with-result)
  const t = await page.evaluate(() => new Promise((r) => { const b = document.body; const go = () => r([Number(b.dataset.readyMs), window.flutterlab.openMs, Number(b.dataset.shownMs)]); if (b.dataset.shownMs) go(); else new MutationObserver(() => b.dataset.shownMs && go()).observe(b, { attributes: true }); }));
  loads.push(t[0]);
  opens.push(t[1]);
  shown.push(t[2]);
  await ctx.close();
}

const ctx = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
const page = await ctx.newPage();
await page.goto(s.url);
await page.waitForSelector('body[data-ready=true]', { timeout: 60000 });
await page.waitForFunction(() => !document.querySelector('#table-status').textContent && document.querySelector('tr[data-method=k][data-order]'), null, { timeout: 300000 });
const mode = await page.evaluate(() => Number((document.querySelector('#fm').textContent.match(/^(\d+)/) || [0, 2])[1]));
const points = await page.evaluate(() => document.querySelector('[data-testid=sweep-points]').value);
const n = await page.evaluate(() => document.querySelectorAll('#strips .strip').length);

// 2. mouse drag on the strip
const strip = page.locator(`[data-testid=window-strip-${mode}]`);
await strip.scrollIntoViewIfNeeded();
const box = await strip.boundingBox();
// the page computes in a worker: wait until it answered every intent, then one frame
// (with the window that update computed, for the replay below)
const readMs = () => page.evaluate((mode) => new Promise((r) => {
  const poll = () => (document.body.dataset.live === 'idle' ? requestAnimationFrame(() => { const u = document.querySelector('[data-testid=update-ms]'); r(`${u.dataset.value}|${u.dataset.full}|${u.dataset.worker}|${u.dataset.ahead}|${JSON.stringify(window.flutterlab.view.state.windows[mode])}|${window.flutterlab.seq}`); }) : requestAnimationFrame(poll));
  poll();
}), mode);
const y = box.y + box.height / 2;
// one drag: the strip grabbed right of its window, then REPS passes left and right; each update's
// round trip, full solves, time in the worker, time computed ahead (NaN: computed on arrival)
// and window
async function mouseDrag() {
  const d = { ms: [], fulls: [], inWorker: [], ahead: [], windows: [] };
  let last = await readMs();
  await page.mouse.move(box.x + box.width - 8, y);
  await page.mouse.down();
  const steps = Number(process.env.STEPS || 40);
  for (let rep = 0; rep < Number(process.env.REPS || 4); rep++) {
    for (let j = 0; j <= steps; j++) {
      const u = rep % 2 === 0 ? 1 - j / steps : j / steps;
      await page.mouse.move(box.x + box.width * (0.45 + 0.55 * u) - 8, y);
      const ms = await readMs();
      if (ms !== last) {
        const f = ms.split('|');
        d.ms.push(parseFloat(f[0])); d.fulls.push(Number(f[1])); d.inWorker.push(Number(f[2])); d.ahead.push(f[3] === '' ? NaN : Number(f[3])); d.windows.push(JSON.parse(f[4]));
      }
      last = ms;
    }
  }
  await page.mouse.up();
  await page.waitForFunction(() => !document.querySelector('#table-status').textContent && document.body.dataset.live === 'idle', null, { timeout: 300000 });
  return d;
}
// the page as it is (the worker computes the drag's next tabular k ahead), then the same drag
// with that off (every update computed when its intent arrives)
const shipped = await mouseDrag();
await page.evaluate(() => window.flutterlab.ahead(false));
const onArrival = await mouseDrag();
await page.evaluate(() => window.flutterlab.ahead(true));
const { ms: drag, fulls, inWorker, windows } = shipped;
const hit = (d, yes) => d.ms.filter((_, i) => Number.isFinite(d.ahead[i]) === yes);

// 2b. the drag's own intents (the windows of its updates, in order) applied again in the page's
// live worker without the round trip or the page's drawing, back to back and 20 ms apart (a
// drag's pace: the worker sleeps between frames), once the rows the drag held back are
// computed (the table's worker would share the cores)
await page.waitForFunction(() => !document.querySelector('#table-status').textContent && document.body.dataset.live === 'idle', null, { timeout: 300000 });
const inPage = await page.evaluate(async ({ mode, windows }) => {
  const st = window.flutterlab;
  const intents = windows.map(([kmin, kmax]) => ({ type: 'window', row: mode, kmin, kmax }));
  await st.replay(intents, 0);
  return { b2b: [...(await st.replay(intents, 0)), ...(await st.replay(intents, 0))], paced: await st.replay(intents, 20) };
}, { mode, windows });
await page.waitForFunction(() => document.body.dataset.live === 'idle');

// 3. number inputs
const inputs = await page.evaluate(async ({ mode, steps }) => {
  const frame = () => new Promise((r) => { const poll = () => (document.body.dataset.live === 'idle' ? requestAnimationFrame(r) : requestAnimationFrame(poll)); requestAnimationFrame(poll); });
  const hi = document.querySelector(`[data-testid=window-kmax-${mode}]`);
  const times = [];
  for (let i = 0; i < steps; i++) {
    hi.value = String([0.5, 1.0][i % 2]);
    hi.dispatchEvent(new Event('change'));
    await frame();
    times.push(parseFloat(document.querySelector('[data-testid=update-ms]').dataset.value));
  }
  return times.slice(5);
}, { mode, steps: 80 });

// 4. the lab
await page.click('[data-testid=lab-open]');
await page.waitForFunction(() => document.querySelector('[data-testid=lab-exact]').dataset.u !== '' && document.body.dataset.live === 'idle', null, { timeout: 60000 });
const lab = await page.evaluate(async () => {
  // the number input (a slider snaps to its steps)
  const range = document.querySelector('[data-testid=lab-mu]');
  const out = { shown: [], ready: [], exact: [] };
  for (let i = 0; i < 40; i++) {
    // (every value differs from the one before, and from the opening 20)
    const mu = 21 + (i % 2 ? 0.5 : 0) + i * 0.25;
    const ex = document.querySelector('[data-testid=lab-exact]');
    const u0 = ex.dataset.u;
    const st = window.flutterlab;
    const seq = st.seq;
    const t0 = performance.now();
    range.value = String(mu);
    range.dispatchEvent(new Event('input'));
    // the first frame that drew a result made after the input, for this mu
    await new Promise((r) => { const poll = () => (st.labParams && st.labParams.mu === mu && st.drawn && st.drawn.seq > seq ? r() : setTimeout(poll, 1)); poll(); });
    out.shown.push(st.drawn.at - t0);
    out.ready.push(st.receivedAt - t0);
    const tEnd = performance.now() + 10000;
    await new Promise((r) => { const poll = () => (ex.dataset.u !== u0 || performance.now() > tEnd ? r() : setTimeout(poll, 0)); poll(); });
    out.exact.push(performance.now() - t0);
  }
  return { shown: out.shown.slice(5), ready: out.ready.slice(5), exact: out.exact.slice(5) };
});

console.log(`\nflutterlab browser benchmark (Chromium ${browser.version()}): BAH plane, ${n} modes, ${points} sweep points`);
console.log(`page load to the first flutter point, ${loads.length} fresh contexts${process.env.LOAD_WAIT === 'selector' ? ' (waitForSelector)' : ''}: median ${median(loads).toFixed(0)} ms (p25 ${pct(loads, 0.25).toFixed(0)}, min ${Math.min(...loads).toFixed(0)}, max ${Math.max(...loads).toFixed(0)}; the open in the worker median ${median(opens).toFixed(0)} ms; the rest of the page, below the strips, drawn in the frames after it: median ${median(shown).toFixed(0)} ms); goal <= 400 ms`);
const hits = hit(shipped, true), misses = hit(shipped, false);
const aheadMs = shipped.ahead.filter(Number.isFinite);
console.log(`live update, mouse drag on window-strip-${mode}, ${drag.length} updates: median ${median(drag).toFixed(2)} ms, p10 ${pct(drag, 0.1).toFixed(2)} ms, p90 ${pct(drag, 0.9).toFixed(2)} ms, median ${median(fulls)} of ${points} sweep points solved in full; goal <= 4 ms (round trip; ${median(inWorker).toFixed(2)} ms of it in the worker)`);
console.log(`  ${hits.length} of the ${drag.length} updates were computed ahead (the drag's next tabular k, median ${aheadMs.length ? median(aheadMs).toFixed(2) : '-'} ms of apply while the worker waited): their round trip median ${hits.length ? median(hits).toFixed(2) : '-'} ms; the other ${misses.length}: ${misses.length ? median(misses).toFixed(2) : '-'} ms (p90 ${misses.length ? pct(misses, 0.9).toFixed(2) : '-'})`);
console.log(`  the same drag with computing ahead off, ${onArrival.ms.length} updates: median ${median(onArrival.ms).toFixed(2)} ms (p90 ${pct(onArrival.ms, 0.9).toFixed(2)}; ${median(onArrival.inWorker).toFixed(2)} ms of it the apply in the worker)`);
console.log(`  the drag's ${windows.length} intents applied again in the page's live worker (no round trip, no drawing): median ${median(inPage.b2b).toFixed(2)} ms back to back, ${median(inPage.paced).toFixed(2)} ms with 20 ms between applies`);
console.log(`live update, k_max of row ${mode} through its input, ${inputs.length} updates: median ${median(inputs).toFixed(2)} ms, p10 ${pct(inputs, 0.1).toFixed(2)} ms, p90 ${pct(inputs, 0.9).toFixed(2)} ms`);
console.log(`lab (2-DOF typical section), ${lab.shown.length} changes of mu: input to the new data set's result in the page median ${median(lab.ready).toFixed(2)} ms (p90 ${pct(lab.ready, 0.9).toFixed(2)}), to the frame that draws it median ${median(lab.shown).toFixed(2)} ms (p90 ${pct(lab.shown, 0.9).toFixed(2)}; the frame waits for the display's next refresh), to the exact solve's line median ${median(lab.exact).toFixed(2)} ms; one frame is 16.7 ms`);
await ctx.close();
await browser.close();
s.server.close();

// 5. the drag's apply without the page (Node, the same wasm)
const { default: initWasm, Session } = await import(pathToFileURL(path.join(dist, 'pkg', 'flutterlab.js')).href);
await initWasm({ module_or_path: await WebAssembly.compile(fs.readFileSync(path.join(dist, 'pkg', 'flutterlab_bg.wasm'))) });
const ses = Session.fromJson(fs.readFileSync(path.join(dist, 'data', 'bah-plane.json'), 'utf8'), 'bah-plane.json');
const view = ses.view();
const row = ses.analyze().flutter_point?.mode ?? mode;
const kmin = view.state.windows[row][0];
const tab = view.k.filter((k) => k > kmin);
const walk = [...tab.slice(1), ...tab.slice(1).reverse()];
let step = 0;
const applyOnce = () => { const t0 = performance.now(); ses.apply({ type: 'window', row, kmin, kmax: walk[step++ % walk.length] }); return performance.now() - t0; };
for (let i = 0; i < 300; i++) applyOnce();
const backToBack = Array.from({ length: 200 }, applyOnce);
const paced = [];
for (let i = 0; i < 60; i++) { await new Promise((r) => setTimeout(r, 20)); paced.push(applyOnce()); }
console.log(`the drag's apply without the page (Node ${process.versions.node}, the same wasm, k_max of row ${row} across the tabular k): median ${median(backToBack).toFixed(2)} ms back to back, ${median(paced).toFixed(2)} ms with 20 ms between applies (the host's speed at this minute)`);
