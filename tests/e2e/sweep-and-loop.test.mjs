// The sweep form (dynamic-pressure sweeps, the table's interpolation, ranges without flutter
// and refused entries) and the closed loop (toggle, gain, a root unstable at the start),
// against the command line's --sweep, --spline, --closed-loop and --gain.
import assert from 'node:assert/strict';
import path from 'node:path';
import { e2e, cli, onset, rel, artifacts, value, velocityText, selectSample, flutterChange, settled } from './harness.mjs';

e2e('a dynamic-pressure sweep gives the command line\'s flutter dynamic pressure', async ({ page }) => {
  await selectSample(page, 'typical-section.json');
  const before = await page.getAttribute('[data-testid=flutter-dynamic-pressure]', 'data-value');
  await page.selectOption('[data-testid=sweep-kind]', 'dynamic-pressure');
  await page.fill('[data-testid=sweep-velocity]', '220');
  await page.click('#sweep-form button[type=submit]');
  await page.waitForFunction((b) => document.querySelector('[data-testid=flutter-dynamic-pressure]').dataset.value !== b, before, { timeout: 20000 });
  await settled(page);
  const from = await page.inputValue('[data-testid=sweep-from]');
  const to = await page.inputValue('[data-testid=sweep-to]');
  const points = await page.inputValue('[data-testid=sweep-points]');
  const want = onset(cli(['analyze', 'www/data/typical-section.json', '--sweep', 'dynamic-pressure', '--velocity', '220', '--from', from, '--to', to, '--points', points, '--json']));
  assert.ok(rel(await value(page, 'flutter-dynamic-pressure'), want.dynamic_pressure) < 1e-6, `q ${await value(page, 'flutter-dynamic-pressure')} vs ${want.dynamic_pressure}`);
});

e2e('the interpolation selector gives the command line\'s --spline: p-k and the automatic windows\' exact point, and back', async ({ page }) => {
  for (const spline of ['nastran', 'linear', 'cubic']) {
    await page.selectOption('[data-testid=sweep-spline]', spline);
    await page.click('#sweep-form button[type=submit]');
    // the new state's p-k (the table's reference row, computed again for it)
    await page.waitForFunction((sp) => { const s = window.flutterlab; return s.view.state.spline === sp && s.pk && s.pk.flutter_point && document.body.dataset.live === 'idle'; }, spline, { timeout: 60000 });
    await settled(page);
    const args = spline === 'cubic' ? [] : ['--spline', spline];
    const pk = onset(cli(['analyze', 'www/data/bah-plane.json', '--method', 'pk', ...args, '--json']));
    const got = await page.evaluate(() => window.flutterlab.pk.flutter_point);
    assert.ok(rel(got.velocity, pk.velocity) < 1e-6 && rel(got.frequency, pk.frequency) < 1e-6, `${spline}: p-k ${got.velocity} vs ${pk.velocity}`);
    const want = cli(['analyze', 'www/data/bah-plane.json', ...args, '--json']);
    assert.ok(rel(await value(page, 'flutter-velocity'), onset(want).velocity) < 1e-6, `${spline}: V ${await value(page, 'flutter-velocity')} vs ${onset(want).velocity}`);
    assert.ok(rel(await page.evaluate(() => window.flutterlab.result.exact_k[0]), want.exact_k[0]) < 1e-6, `${spline}: exact k`);
    assert.equal(await page.textContent('[data-testid=pk-spline]'), { nastran: ' (NASTRAN-95 PK spline)', linear: ' (linear interpolation)', cubic: '' }[spline]);
    assert.equal(await page.inputValue('[data-testid=sweep-spline]'), spline);
  }
});

e2e('no flutter in the range says so and leaves data-value empty', async ({ page }) => {
  await selectSample(page, 'typical-section.json');
  const want = onset(cli(['analyze', 'www/data/typical-section.json', '--json']));
  assert.ok(rel(await value(page, 'flutter-velocity'), want.velocity) < 1e-6);
  // a bad sweep entry is refused with a message (no NaN) and changes nothing
  await page.fill('[data-testid=sweep-to]', '');
  await page.click('#sweep-form button[type=submit]');
  await page.waitForFunction(() => /sweep: “to” is not a number/.test(document.querySelector('[data-testid=error]').textContent), null, { timeout: 20000 });
  assert.equal(await page.isHidden('[data-testid=error]'), false);
  assert.match(await page.textContent('[data-testid=error]'), /sweep: “to” is not a number/);
  await page.fill('[data-testid=sweep-to]', '1');
  await page.click('#sweep-form button[type=submit]');
  await page.waitForFunction(() => /sweep range/.test(document.querySelector('[data-testid=error]').textContent), null, { timeout: 20000 });
  assert.ok(rel(await value(page, 'flutter-velocity'), want.velocity) < 1e-6, 'the previous sweep stays');
  // a sweep that stops below the flutter speed
  await page.fill('[data-testid=sweep-to]', String(0.5 * want.velocity));
  await page.click('#sweep-form button[type=submit]');
  await page.waitForFunction(() => document.querySelector('[data-testid=flutter-velocity]').dataset.value === '', null, { timeout: 20000 });
  assert.match(await page.textContent('[data-testid=flutter-velocity]'), /no flutter/);
  assert.equal(await page.getAttribute('[data-testid=flutter-frequency]', 'data-value'), '');
  assert.doesNotMatch(await page.textContent('main'), /NaN/);
});

e2e('closing the loop on the flap sample moves the point to the command line\'s closed-loop value', async ({ page }) => {
  let before = await selectSample(page, 'typical-section-flap.json');
  const open = onset(cli(['analyze', 'www/data/typical-section-flap.json', '--json']));
  assert.ok(rel(await value(page, 'flutter-velocity'), open.velocity) < 1e-6);
  await page.check('[data-testid=loop-toggle]');
  await flutterChange(page, before);
  const cl = cli(['analyze', 'www/data/typical-section-flap.json', '--closed-loop', '--json']);
  assert.equal(cl.loop, 'closed');
  assert.ok(rel(await value(page, 'flutter-velocity'), onset(cl).velocity) < 1e-6, `closed loop ${await value(page, 'flutter-velocity')} vs ${onset(cl).velocity}`);
  assert.ok(rel(await value(page, 'flutter-frequency'), onset(cl).frequency) < 1e-6);
  assert.match(await page.textContent('#order'), new RegExp(`order ${cl.order}`));
  // the gain input applies on change and matches --gain
  before = await velocityText(page);
  await page.fill('[data-testid=gain]', '0.01');
  await page.dispatchEvent('[data-testid=gain]', 'change');
  await flutterChange(page, before);
  const g = onset(cli(['analyze', 'www/data/typical-section-flap.json', '--closed-loop', '--gain', '0.01', '--json']));
  assert.ok(rel(await value(page, 'flutter-velocity'), g.velocity) < 1e-6);
  // the table gets closed-loop rows beside the open-loop ones
  await page.waitForSelector('[data-testid=method-table] tr[data-method="pk@cl"][data-order]', { timeout: 60000 });
  await page.screenshot({ path: path.join(artifacts, 'closed-loop.png'), fullPage: true });
});

e2e('a root unstable before the sweep starts is flagged, not hidden', async ({ page }) => {
  await selectSample(page, 'goland.json');
  assert.equal(await page.isHidden('[data-testid=unstable-at-start]'), true);
  await page.check('[data-testid=loop-toggle]');
  await page.fill('[data-testid=gain]', '-0.05');
  await page.dispatchEvent('[data-testid=gain]', 'change');
  await page.waitForFunction(() => window.flutterlab.view.state.closed_loop && window.flutterlab.view.state.gain === -0.05 && document.body.dataset.live === 'idle', null, { timeout: 30000 });
  await page.waitForSelector('[data-testid=unstable-at-start]:not([hidden])', { timeout: 30000 });
  assert.match(await page.textContent('[data-testid=unstable-at-start]'), /torsion 1/);
  const r = cli(['analyze', 'www/data/goland.json', '--closed-loop', '--gain', '-0.05', '--json']);
  assert.equal(r.unstable_at_start.length, 1);
  await page.uncheck('[data-testid=loop-toggle]');
  await page.waitForSelector('[data-testid=unstable-at-start][hidden]', { state: 'attached', timeout: 30000 });
});
