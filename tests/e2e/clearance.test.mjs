// The flutter clearance on the page: the sweep's ISA altitude and a Mach between the data's
// blocks (the table interpolated in Mach), and the flight envelope's matched points, each
// against the command line (analyze --altitude --mach, envelope --jsonl).
import assert from 'node:assert/strict';
import path from 'node:path';
import { e2e, cli, onset, rel, artifacts, value, settled } from './harness.mjs';

e2e('an altitude and a Mach between the blocks give the command line\'s flutter point, flight Mach and EAS', async ({ page }) => {
  const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.fill('[data-testid=sweep-altitude]', '2000');
  await page.fill('[data-testid=sweep-mach]', '0.1');
  await page.click('#sweep-form button[type=submit]');
  await page.waitForFunction((b) => document.querySelector('[data-testid=flutter-velocity]').dataset.value !== b && document.body.dataset.live === 'idle', before, { timeout: 30000 });
  await settled(page);
  const [from, to, points] = await Promise.all(['sweep-from', 'sweep-to', 'sweep-points'].map((id) => page.inputValue(`[data-testid=${id}]`)));
  const want = cli(['analyze', 'www/data/bah-plane.json', '--mach', '0.1', '--altitude', '2000', '--from', from, '--to', to, '--points', points, '--json']);
  assert.deepEqual(want.mach_interpolation.between, [0, 0.2]);
  const f = onset(want);
  assert.ok(rel(await value(page, 'flutter-velocity'), f.velocity) < 1e-6, `V ${await value(page, 'flutter-velocity')} vs ${f.velocity}`);
  const mach = parseFloat(await page.getAttribute('[data-testid=flutter-air]', 'data-mach'));
  assert.ok(rel(mach, f.flight_mach) < 1e-6, `flight Mach ${mach} vs ${f.flight_mach}`);
  assert.match(await page.textContent('[data-testid=flutter-air]'), /EAS .* at 2000(\.0*)? m/);
  // the density field shows the standard atmosphere's and waits while the altitude is given
  assert.ok(rel(parseFloat(await page.inputValue('[data-testid=sweep-density]')), want.atmosphere.density) < 1e-6);
  assert.equal(await page.isDisabled('[data-testid=sweep-density]'), true);
  // a Mach outside the blocks: one line, and the point stays
  const kept = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.fill('[data-testid=sweep-mach]', '0.5');
  await page.click('#sweep-form button[type=submit]');
  await page.waitForFunction(() => /Mach 0\.5/.test(document.querySelector('[data-testid=error]')?.textContent || ''), null, { timeout: 20000 });
  assert.match(await page.textContent('[data-testid=error]'), /never extrapolated/);
  assert.equal(await page.getAttribute('[data-testid=flutter-velocity]', 'data-value'), kept);
});

e2e('the envelope\'s matched points are the command line\'s', async ({ page }) => {
  await page.fill('[data-testid=envelope-altitudes]', '0,4000,8000');
  await page.selectOption('[data-testid=envelope-method]', 'pk');
  await page.fill('[data-testid=envelope-vd]', '200');
  await page.click('[data-testid=envelope-run]');
  await page.waitForFunction(() => /3 altitudes in/.test(document.querySelector('[data-testid=envelope-status]').textContent), null, { timeout: 120000 });
  await page.locator('[data-testid=envelope-plot]').scrollIntoViewIfNeeded();
  await page.screenshot({ path: path.join(artifacts, 'envelope.png'), fullPage: false });
  const got = JSON.parse(await page.getAttribute('[data-testid=envelope-plot]', 'data-points'));
  const text = cli(['envelope', 'www/data/bah-plane.json', '--altitudes', '0,4000,8000', '--method', 'pk', '--vd', '200', '--jsonl']);
  const want = text.trim().split('\n').map((l) => JSON.parse(l));
  assert.equal(got.length, 3);
  for (let i = 0; i < 3; i++) {
    assert.equal(got[i].altitude, want[i].altitude);
    assert.equal(got[i].matched, want[i].matched);
    assert.ok(rel(got[i].velocity, want[i].velocity) < 1e-6, `${want[i].altitude}: ${got[i].velocity} vs ${want[i].velocity}`);
    assert.ok(rel(got[i].required, want[i].required) < 1e-9);
    assert.equal(got[i].margin_ok, want[i].margin_ok);
  }
  // BAH's blocks stop at Mach 0.2: no point matched, each says why
  assert.match(await page.textContent('[data-testid=envelope-status]'), /3 not matched/);
  assert.equal(await page.locator('[data-testid=envelope-plot] canvas').count(), 1);
});

e2e('structural damping on the page is the command line\'s --damping-table with --kdamp, for the live fit and p-k', async ({ page }) => {
  const before = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.fill('[data-testid=sweep-damping]', 'CRIT 0:0.005, 10:0.015');
  await page.selectOption('[data-testid=sweep-kdamp]', '-1');
  await page.click('#sweep-form button[type=submit]');
  await page.waitForFunction((b) => { const s = window.flutterlab; return document.querySelector('[data-testid=flutter-velocity]').dataset.value !== b && s.pk && s.pk.flutter_point && document.body.dataset.live === 'idle'; }, before, { timeout: 60000 });
  await settled(page);
  const args = ['--damping-table', '0:0.005,10:0.015', '--damping-type', 'crit', '--kdamp', '-1'];
  const live = onset(cli(['analyze', 'www/data/bah-plane.json', ...args, '--json']));
  const pk = onset(cli(['analyze', 'www/data/bah-plane.json', '--method', 'pk', ...args, '--json']));
  assert.ok(rel(await value(page, 'flutter-velocity'), live.velocity) < 1e-6, `V ${await value(page, 'flutter-velocity')} vs ${live.velocity}`);
  const got = await page.evaluate(() => window.flutterlab.pk.flutter_point);
  assert.ok(rel(got.velocity, pk.velocity) < 1e-6, `p-k ${got.velocity} vs ${pk.velocity}`);
  assert.ok(got.velocity > parseFloat(before), 'damped above the undamped point');
  // the field shows Rust's form of it; a hostile value: one line, the point stays
  assert.equal(await page.inputValue('[data-testid=sweep-damping]'), 'CRIT 0:0.005, 10:0.015');
  const kept = await page.getAttribute('[data-testid=flutter-velocity]', 'data-value');
  await page.fill('[data-testid=sweep-damping]', '5');
  await page.click('#sweep-form button[type=submit]');
  await page.waitForFunction(() => /percentage/.test(document.querySelector('[data-testid=error]')?.textContent || ''), null, { timeout: 20000 });
  assert.equal(await page.getAttribute('[data-testid=flutter-velocity]', 'data-value'), kept);
});
