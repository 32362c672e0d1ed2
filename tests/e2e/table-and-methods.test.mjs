// The method comparison table: the Padé and minimum-state rows on the fit range of their strip
// (--pade-range, --pade-exact), and a 40-mode wing whose table computes while the page answers.
import assert from 'node:assert/strict';
import { e2e, cli, onset, rel, tolOf, bahK, value, flutterChange, velocityText } from './harness.mjs';

/** Wait until the rows of `methods` are computed at the Padé range `range` ("lo,hi") and the
 *  live worker is idle. */
async function rowsAt(page, methods, range) {
  await page.waitForFunction(([ms, r]) => document.body.dataset.live === 'idle' && ms.every((m) => {
    const tr = document.querySelector(`[data-testid=method-table] tr[data-method="${m}"]`);
    return tr && tr.dataset.padeRange === r && tr.dataset.velocity !== undefined;
  }), [methods, range], { timeout: 60000 });
}

e2e('dragging the Padé range strip refits Padé and minimum-state on the command line\'s --pade-range', async ({ page }) => {
  const strip = page.locator('[data-testid=pade-strip] .strip-canvas');
  await strip.scrollIntoViewIfNeeded();
  const box = await strip.boundingBox();
  const table = bahK();
  const hi0 = parseFloat(await page.inputValue('[data-testid=pade-range-kmax-0]'));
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
  // the range the drag ended on: the live worker's answer to its last step
  await page.waitForFunction(() => document.body.dataset.live === 'idle', null, { timeout: 20000 });
  const hi = parseFloat(await page.inputValue('[data-testid=pade-range-kmax-0]'));
  const lo = parseFloat(await page.inputValue('[data-testid=pade-range-kmin-0]'));
  assert.ok(hi > hi0 && table.includes(hi), `dragged k_max ${hi} (was ${hi0}) is a larger tabular k`);
  // (the rows follow once the input rests: those of this range, not of a step before it)
  await rowsAt(page, ['pade:4', 'ms'], `${lo},${hi}`);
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
  await rowsAt(page, ['pade:4'], want.join(','));
  assert.deepEqual([parseFloat(await page.inputValue('[data-testid=pade-range-kmin-0]')), parseFloat(await page.inputValue('[data-testid=pade-range-kmax-0]'))], want);
});

e2e('a 40-mode wing: the page answers a click within 50 ms while the table computes, and the table finishes', async ({ page, tmp }) => {
  const file = tmp('goland40.json');
  cli(['generate', 'goland', '--modes', '40', '--elements', '80', '-o', file]);
  const before = await velocityText(page);
  await page.setInputFiles('[data-testid=file-input]', file);
  await flutterChange(page, before);
  const want = onset(cli(['analyze', file, '--json']));
  // the page shows SI; the wing's data (and the command line) are in ft/s
  const toSI = await page.evaluate(() => window.flutterlab.info.to_si.velocity);
  assert.ok(rel(await value(page, 'flutter-velocity') / toSI, want.velocity) < 1e-6);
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
  // (six clicks 150 ms apart: a user's pace, measured, not waited on)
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
  // (each row's time in the table's worker, printed: the figures docs/methods.md quotes)
  console.log(`40-mode wing, the rows' times (ms): ${JSON.stringify(await page.$$eval('[data-testid=method-table] tr[data-method]', (trs) => trs.map((t) => [t.dataset.method, t.dataset.ms])))}`);
});
