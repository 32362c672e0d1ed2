// The k windows of the mode rows: typed, dragged (the drag's next step computed ahead, the
// table held while the strip is), stepped by the arrow keys and set by the window rules; each
// point against the command line's for the same windows (--windows).
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { e2e, cli, onset, rel, artifacts, bahK, value, velocityText, flutterChange, frames, setWindowEnd, windowsOf, tableDone } from './harness.mjs';

const flutterMode = () => onset(cli(['analyze', 'www/data/bah-plane.json', '--json'])).mode;

/** The command line's flutter point of BAH for these windows (written to a file of the test). */
function pointFor(tmp, windows) {
  const wfile = tmp('windows.json');
  fs.writeFileSync(wfile, JSON.stringify(windows));
  return onset(cli(['analyze', 'www/data/bah-plane.json', '--windows', wfile, '--json']));
}

e2e('moving the flutter mode\'s window updates the point to the command line\'s value', async ({ page, tmp }) => {
  const before = await velocityText(page);
  const mode = flutterMode();
  // the automatic windows are tight around the flutter k ([0.05, 0.2] on BAH): widen one row
  await page.fill(`[data-testid=window-kmin-${mode}]`, '0.1');
  await setWindowEnd(page, mode, 'kmax', 0.5);
  await flutterChange(page, before);
  const windows = await windowsOf(page);
  assert.deepEqual(windows[mode], [0.1, 0.5]);
  const want = pointFor(tmp, windows);
  assert.ok(rel(await value(page, 'flutter-velocity'), want.velocity) < 1e-6, `V ${await value(page, 'flutter-velocity')} vs ${want.velocity}`);
  assert.ok(rel(await value(page, 'flutter-frequency'), want.frequency) < 1e-6);
  // a drag on the strip moves the window too, snapping to tabular k
  const strip = page.locator(`[data-testid=window-strip-${mode}]`);
  await strip.scrollIntoViewIfNeeded();
  const box = await strip.boundingBox();
  const v0 = await velocityText(page);
  const hiX = await page.evaluate(([i]) => {
    const c = document.querySelectorAll('.strip-canvas')[i];
    return c.getBoundingClientRect().width; // the right end of the axis is the largest tabular k
  }, [mode]);
  await page.mouse.move(box.x + box.width * 0.6, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + hiX - 6, box.y + box.height / 2, { steps: 8 });
  await page.mouse.up();
  await flutterChange(page, v0);
  const hi = parseFloat(await page.inputValue(`[data-testid=window-kmax-${mode}]`));
  const table = bahK();
  assert.ok(table.includes(hi), `dragged k_max ${hi} is a tabular k`);
  // the point after the drag (continued from frame to frame) is the command line's for the
  // same windows
  await frames(page);
  const after = pointFor(tmp, await windowsOf(page));
  if (after) assert.ok(rel(await value(page, 'flutter-velocity'), after.velocity) < 1e-6, `after the drag V ${await value(page, 'flutter-velocity')} vs ${after.velocity}`);
  else assert.equal(await velocityText(page), '', 'no flutter on the command line, none on the page');
  // the arrow key steps the active end to the next tabular k
  await strip.focus();
  await page.keyboard.press('ArrowLeft');
  const hi2 = parseFloat(await page.inputValue(`[data-testid=window-kmax-${mode}]`));
  assert.equal(hi2, table[table.indexOf(hi) - 1]);
  await page.screenshot({ path: path.join(artifacts, 'after-window-change.png'), fullPage: true });
});

e2e('a drag that goes on is computed ahead by the worker, and its point is the command line\'s', async ({ page, tmp }) => {
  const mode = flutterMode();
  const table = bahK();
  // a window wide enough for three steps of either end (typed: not computed ahead)
  const wide = [table[1], table[Math.floor(table.length / 2)]];
  await page.fill(`[data-testid=window-kmin-${mode}]`, String(wide[0]));
  const seq0 = await page.evaluate(() => window.flutterlab.seq);
  await setWindowEnd(page, mode, 'kmax', wide[1]);
  await page.waitForFunction(([s, m, w]) => { const st = window.flutterlab; return st.seq > s && document.body.dataset.live === 'idle' && st.view.state.windows[m][0] === w[0] && st.view.state.windows[m][1] === w[1]; }, [seq0, mode, wide], { timeout: 20000 });
  await frames(page);
  assert.equal(await page.getAttribute('[data-testid=update-ms]', 'data-ahead'), '', 'a typed window is computed on arrival');
  await tableDone(page);
  // (without the time limit, which a slow machine's apply may exceed)
  await page.evaluate(() => window.flutterlab.ahead(true, Infinity));
  const strip = page.locator(`[data-testid=window-strip-${mode}]`);
  await strip.scrollIntoViewIfNeeded();
  await strip.focus();
  // one arrow press, then the update it brought: its window, whether it was computed ahead,
  // and the command line's point for the page's windows then; with `ahead`, the press waits
  // until the worker has computed the step that would continue it
  const press = async (key, { ahead = false } = {}) => {
    const seq = await page.evaluate(() => window.flutterlab.seq);
    await page.keyboard.press(key);
    await page.waitForFunction((s) => window.flutterlab.seq > s && document.body.dataset.live === 'idle', seq, { timeout: 20000 });
    await frames(page);
    if (ahead) await page.waitForFunction(() => window.flutterlab.computedAhead === window.flutterlab.seq, null, { timeout: 20000 });
    const ws = await windowsOf(page);
    const want = pointFor(tmp, ws);
    const v = await velocityText(page);
    if (want) assert.ok(rel(parseFloat(v), want.velocity) < 1e-6, `${key}: V ${v} vs ${want.velocity}`);
    else assert.equal(v, '', `${key}: no flutter on the command line, none on the page`);
    return { w: ws[mode], ahead: await page.getAttribute('[data-testid=update-ms]', 'data-ahead') };
  };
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
});

e2e('a held drag keeps the table\'s worker idle until the strip is released; the rows follow the release', async ({ page, tmp }) => {
  const mode = flutterMode();
  await tableDone(page);
  // from the automatic windows (which have a flutter point, so a sensitivity)
  const seq = await page.evaluate(() => window.flutterlab.seq);
  await page.click('[data-testid=windows-auto]');
  await page.waitForFunction((s) => window.flutterlab.seq > s, seq, { timeout: 20000 });
  await tableDone(page);
  assert.notEqual(await velocityText(page), '', 'the automatic windows have a flutter point');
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
  await page.waitForFunction((i) => !document.querySelector(`[data-testid=sensitivity-${i}]`).classList.contains('stale'), mode, { timeout: 120000 });
  await tableDone(page);
  // the point is the command line's for the windows on the strips
  const want = pointFor(tmp, await windowsOf(page));
  assert.ok(rel(await value(page, 'flutter-velocity'), want.velocity) < 1e-6, `V ${await value(page, 'flutter-velocity')} vs ${want.velocity}`);
});

e2e('Full, Auto and Seed\'s rule buttons set the windows the command line uses for --windows full, auto and seed', async ({ page }) => {
  let before = await velocityText(page);
  await page.click('[data-testid=windows-full]');
  await flutterChange(page, before);
  // over the whole table BAH's only onset is on a rigid-body root, which is never the flutter point
  const full = onset(cli(['analyze', 'www/data/bah-plane.json', '--windows', 'full', '--json']));
  if (full) assert.ok(rel(await value(page, 'flutter-velocity'), full.velocity) < 1e-6, `full ${await value(page, 'flutter-velocity')} vs ${full.velocity}`);
  else assert.equal(await velocityText(page), '');
  before = await velocityText(page);
  await page.click('[data-testid=windows-auto]');
  await flutterChange(page, before);
  const auto = onset(cli(['analyze', 'www/data/bah-plane.json', '--json']));
  assert.ok(rel(await value(page, 'flutter-velocity'), auto.velocity) < 1e-6);
  before = await velocityText(page);
  await page.click('[data-testid=windows-seed]');
  await flutterChange(page, before);
  const seed = onset(cli(['analyze', 'www/data/bah-plane.json', '--windows', 'seed', '--json']));
  assert.ok(rel(await value(page, 'flutter-velocity'), seed.velocity) < 1e-6, `seed ${await value(page, 'flutter-velocity')} vs ${seed.velocity}`);
});
