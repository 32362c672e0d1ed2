// The page's load, its samples and ?sample= links, display units and the offline page, against
// the command line on the same data.
import assert from 'node:assert/strict';
import path from 'node:path';
import { e2e, cli, onset, rel, tolOf, artifacts, value, velocityText, selectSample, flutterChange, setWindowEnd, tableDone } from './harness.mjs';

e2e('the default load shows the command line\'s flutter point for the BAH plane', async ({ page }) => {
  await page.waitForFunction(() => document.querySelector('[data-testid=flutter-velocity]').dataset.value !== '', null, { timeout: 30000 });
  assert.equal(await page.inputValue('[data-testid=sample-select]'), 'bah-plane.json');
  const want = onset(cli(['analyze', 'www/data/bah-plane.json', '--json']));
  assert.ok(rel(await value(page, 'flutter-velocity'), want.velocity) < 1e-6, `V ${await value(page, 'flutter-velocity')} vs ${want.velocity}`);
  assert.ok(rel(await value(page, 'flutter-frequency'), want.frequency) < 1e-6);
  assert.ok(rel(await value(page, 'flutter-dynamic-pressure'), want.dynamic_pressure) < 1e-6);
  // the p-k reference and the difference are shown once the table has run
  await page.waitForFunction(() => /m\/s/.test(document.querySelector('[data-testid=pk-velocity]').textContent), null, { timeout: 60000 });
  const pk = onset(cli(['analyze', 'www/data/bah-plane.json', '--method', 'pk', '--json']));
  // (the table is below the fold: the store draws it a frame after the summary)
  await page.waitForFunction(() => { const r = document.querySelector('[data-testid=method-table] tr[data-method=pk]'); return r && Number.isFinite(parseFloat(r.dataset.velocity)); }, null, { timeout: 60000 });
  const row = page.locator('[data-testid=method-table] tr[data-method=pk]');
  assert.ok(rel(parseFloat(await row.getAttribute('data-velocity')), pk.velocity) < 1e-6, `p-k row ${await row.getAttribute('data-velocity')} vs ${pk.velocity}`);
  assert.match(await page.textContent('[data-testid=update-ms]'), /ms/);
  await tableDone(page);
  const orders = await page.$$eval('[data-testid=method-table] tr[data-method]', (trs) => Object.fromEntries(trs.map((t) => [t.dataset.method, t.dataset.order])));
  assert.deepEqual(orders, { pk: '20', nonpade: '20', 'nonpade-auto': '20', 'nonpade-fixed': '20', 'nonpade-full': '20', 'nonpade-real': '20', 'pade:1': '30', 'pade:2': '40', 'pade:3': '50', 'pade:4': '60', ms: '32', k: '10', g: '20' });
  // the automatic rule's row and its one fixed sweep both give the command line's default
  // point, each with its own time
  const auto = onset(cli(['analyze', 'www/data/bah-plane.json', '--json']));
  for (const m of ['nonpade-auto', 'nonpade-fixed']) {
    const tr = page.locator(`[data-testid=method-table] tr[data-method="${m}"]`);
    assert.ok(rel(parseFloat(await tr.getAttribute('data-velocity')), auto.velocity) < 1e-6, `${m} V ${await tr.getAttribute('data-velocity')} vs ${auto.velocity}`);
    assert.ok(Number(await tr.getAttribute('data-ms')) > 0, `${m} has its time`);
  }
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
  await page.waitForSelector('body[data-shown-ms]', { state: 'attached', timeout: 20000 });
  for (const sel of ['[data-testid=sensitivity-map]', '[data-testid=pade-strip]', '[data-testid=export-json]', '#plots canvas', '[data-testid=method-table]', 'footer']) assert.ok(await page.locator(sel).first().isVisible(), `${sel} is shown`);
  assert.ok(Number(await page.getAttribute('body', 'data-shown-ms')) >= Number(await page.getAttribute('body', 'data-ready-ms')), 'shown after the first point');
  await page.screenshot({ path: path.join(artifacts, 'main-view.png'), fullPage: true });
});

e2e('a ?sample= link opens that sample, not the one the page preloads and starts early', async ({ page }) => {
  assert.equal(await page.inputValue('[data-testid=sample-select]'), 'goland.json');
  assert.match(await page.textContent('#dataset-name'), /goland/i);
  const want = onset(cli(['analyze', 'www/data/goland.json', '--json']));
  // the page shows SI; the wing's data (and the command line) are in ft/s
  const toSI = await page.evaluate(() => window.flutterlab.info.to_si.velocity);
  const v = await value(page, 'flutter-velocity');
  assert.ok(rel(v / toSI, want.velocity) < 1e-6, `V ${v / toSI} vs ${want.velocity}`);
}, { path: '?sample=goland.json' });

e2e('a sample switch loads that sample and its flutter point', async ({ page }) => {
  await selectSample(page, 'goland.json');
  const want = onset(cli(['analyze', 'www/data/goland.json', '--json']));
  // Goland is stored in US units (ft/s); data-value is SI (m/s)
  assert.ok(rel(await value(page, 'flutter-velocity'), want.velocity * 0.3048) < 1e-6, `V ${await value(page, 'flutter-velocity')} vs ${want.velocity * 0.3048}`);
  assert.ok(rel(await value(page, 'flutter-frequency'), want.frequency) < 1e-6);
  assert.ok(rel(await value(page, 'flutter-dynamic-pressure'), want.dynamic_pressure * 47.88025898033584) < 1e-6);
  await page.selectOption('[data-testid=units]', 'US');
  // the page redraws in its next animation frame
  await page.waitForFunction(() => /ft\/s.*kn/.test(document.querySelector('[data-testid=flutter-velocity]').textContent), null, { timeout: 5000 });
  assert.ok(rel(await value(page, 'flutter-velocity'), want.velocity * 0.3048) < 1e-6, 'display units never change data-value');
  await page.selectOption('[data-testid=units]', 'SI');
  await page.waitForFunction(() => /m\/s/.test(document.querySelector('[data-testid=flutter-velocity]').textContent), null, { timeout: 5000 });
  await page.screenshot({ path: path.join(artifacts, 'goland.png'), fullPage: true });
});

e2e('once loaded the page keeps working offline', async ({ page, context }) => {
  // the page's service worker controls it once it has started (sw.js claims the page)
  await page.waitForFunction(() => !!navigator.serviceWorker.controller, null, { timeout: 20000 });
  // a sample fetched through it, online, is in its cache (put there once the response came)
  await selectSample(page, 'typical-section.json');
  await page.evaluate(async () => {
    const t0 = Date.now();
    while (!(await caches.match('data/typical-section.json'))) {
      if (Date.now() - t0 > 20000) throw new Error('data/typical-section.json is not in the service worker\'s cache after 20 s');
      await new Promise((r) => requestAnimationFrame(r));
    }
  });
  await selectSample(page, 'goland.json');
  await context.setOffline(true);
  try {
    const before = await velocityText(page);
    await setWindowEnd(page, 0, 'kmax', 1);
    await flutterChange(page, before);
    assert.ok(Number.isFinite(await value(page, 'flutter-velocity')));
    // the sample fetched before is served by the page's service worker
    const b2 = await velocityText(page);
    await page.selectOption('[data-testid=sample-select]', 'typical-section.json');
    await flutterChange(page, b2);
    assert.equal(await page.isHidden('[data-testid=error]'), true);
    assert.equal(await page.textContent('#dataset-name'), 'typical-section');
  } finally {
    await context.setOffline(false);
  }
});
