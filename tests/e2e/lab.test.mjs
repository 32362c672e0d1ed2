// The typical-section lab: its data set is the command line's `generate typical-section` for
// the same parameters (with --flap, a third mode), its point meets the exact zero-damping solve,
// the study runs through the current point, and share links carry its parameters.
import assert from 'node:assert/strict';
import path from 'node:path';
import { e2e, cli, onset, rel, artifacts, value, velocityText, flutterChange, settled, labSolved, shareLink, tableDone } from './harness.mjs';

// the lab's parameters and the generator's options for them
const OPT = { a: '--a', x_theta: '--x-theta', mu: '--mu', r2: '--r2', sigma: '--sigma', omega_theta: '--omega-theta', b: '--b', density: '--density', c: '--c', x_beta: '--x-beta', r2_beta: '--r2-beta', omega_beta: '--omega-beta' };

/** The command line's flutter point of the section the lab's parameters describe now. */
async function generated(page, tmp, tag) {
  const p = await page.evaluate(() => window.flutterlab.labParams);
  const args = ['generate', 'typical-section', ...(p.flap ? ['--flap'] : [])];
  for (const [k, o] of Object.entries(OPT)) if (typeof p[k] === 'number') args.push(o, String(p[k]));
  const file = tmp(`lab-${tag}.json`);
  cli([...args, '-o', file]);
  return { p, want: onset(cli(['analyze', file, '--json'])) };
}

/** Open the lab and wait for its first section and exact solve. */
async function openLab(page) {
  await page.click('[data-testid=lab-open]');
  await labSolved(page);
  await settled(page);
}

/** Set a lab parameter (its number input, as typed: input then change) and wait until the page
 *  shows the section of it: its flutter point changed and its exact solve is of it. */
async function setParam(page, id, key, v) {
  const before = await velocityText(page);
  await page.fill(`[data-testid=lab-${id}]`, String(v));
  await page.dispatchEvent(`[data-testid=lab-${id}]`, 'change');
  await flutterChange(page, before);
  await labSolved(page, { [key]: v });
}

/** Run the study of `name` from `from` to `to` and return it, once the plot holds this study. */
async function study(page, name, from, to) {
  if (await page.inputValue('#lab-param') !== name) await page.selectOption('#lab-param', name);
  await page.fill('#lab-from', String(from));
  await page.fill('#lab-to', String(to));
  await page.click('[data-testid=lab-study]');
  await page.waitForFunction(([n, a, b]) => {
    const d = document.querySelector('#p-study').dataset;
    if (d.points !== '41' || !d.study) return false;
    const st = JSON.parse(d.study);
    const near = (x, y) => Math.abs(x - y) <= 1e-12 * Math.abs(y);
    return st.name === n && near(st.value[0], a) && near(st.value[st.value.length - 1], b);
  }, [name, from, to], { timeout: 60000 });
  return JSON.parse(await page.getAttribute('#p-study', 'data-study'));
}

e2e('the lab makes the command line\'s typical section, its point follows a parameter, and the study meets the exact solve', async ({ page, tmp, open }) => {
  await openLab(page);
  await setParam(page, 'mu', 'mu', 40);
  const { want } = await generated(page, tmp, 'mu40');
  const v = await value(page, 'flutter-velocity');
  assert.ok(rel(v, want.velocity) < 1e-6, `lab V ${v} vs generate + analyze ${want.velocity}`);
  // the non-Padé point with automatic windows meets the exact zero-damping solve (the method's
  // accuracy on Theodorsen's forces; the seed's claim for tight windows)
  const exact = parseFloat(await page.getAttribute('[data-testid=lab-exact]', 'data-u'));
  assert.ok(rel(v, exact) < 5e-3, `non-Padé ${v} vs exact ${exact}`);
  // the study over mu = 20 ... 60 passes through the current point
  const st = await study(page, 'mu', 20, 60);
  const i = st.value.findIndex((x) => Math.abs(x - 40) < 1e-9);
  assert.ok(i >= 0, 'mu = 40 is a study point');
  assert.ok(rel(st.nonpade_u[i], v / (1 * 100)) < 1e-6, `study ${st.nonpade_u[i]} vs the page's ${v / 100}`);
  assert.ok(rel(st.exact_u[i], exact / 100) < 1e-9);
  // the exact curve rises with mu (U_F / (b omega_theta) grows about as the root of the mass ratio)
  assert.ok(st.exact_u[40] > st.exact_u[0]);
  await page.screenshot({ path: path.join(artifacts, 'lab.png'), fullPage: true });
  // the share link carries the lab's parameters with its data set (the link of the latest
  // view: the one with sigma = 0.5)
  await setParam(page, 'sigma', 'sigma', 0.5);
  const href = await shareLink(page);
  const v2 = await value(page, 'flutter-velocity');
  const p2 = await open(href);
  assert.equal(await p2.inputValue('[data-testid=lab-mu]'), '40');
  assert.equal(await p2.inputValue('[data-testid=lab-sigma]'), '0.5');
  assert.equal(await p2.isVisible('[data-testid=lab-mu]'), true, 'the lab is open');
  assert.ok(rel(await value(p2, 'flutter-velocity'), v2) < 1e-9);
});

e2e('the lab\'s flap adds a third mode through the command line\'s --flap, its parameters move the point, and the study runs over them', async ({ page, tmp, open }) => {
  // (the section of the lab's first test: mu = 40, sigma = 0.5)
  await openLab(page);
  await setParam(page, 'mu', 'mu', 40);
  await setParam(page, 'sigma', 'sigma', 0.5);
  // the flap on: three rows, the command line's three-mode section
  // (the comparison rows arriving from the table's worker reflow the summary above the lab: wait
  // for them, so that the click lands where the box is)
  await tableDone(page, 60000);
  let before = await velocityText(page);
  await page.check('[data-testid=lab-flap]');
  await flutterChange(page, before);
  await labSolved(page, { flap: true });
  assert.equal(await page.evaluate(() => window.flutterlab.info.n), 3);
  let { want } = await generated(page, tmp, 'flap');
  assert.ok(rel(await value(page, 'flutter-velocity'), want.velocity) < 1e-6, `flap on: ${await value(page, 'flutter-velocity')} vs ${want.velocity}`);
  // a softer hinge spring: the flap's own frequency falls toward pitch and the point moves
  const v0 = await value(page, 'flutter-velocity');
  await setParam(page, 'omega-beta', 'omega_beta', 120);
  ({ want } = await generated(page, tmp, 'flap-soft'));
  const v = await value(page, 'flutter-velocity');
  assert.ok(rel(v, want.velocity) < 1e-6, `omega_beta 120: ${v} vs ${want.velocity}`);
  assert.ok(rel(v, v0) > 1e-4, `the point moved: ${v0} -> ${v}`);
  // the non-Padé point meets the three-mode exact zero-damping solve
  const exact = parseFloat(await page.getAttribute('[data-testid=lab-exact]', 'data-u'));
  assert.ok(rel(v, exact) < 1e-2, `non-Padé ${v} vs exact ${exact}`);
  // the study runs over a flap parameter and passes through the current point
  const st = await study(page, 'omega_beta', 80, 160);
  assert.equal(st.name, 'omega_beta');
  const i = st.value.findIndex((x) => Math.abs(x - 120) < 1e-9);
  const p = await page.evaluate(() => window.flutterlab.labParams);
  assert.ok(i >= 0 && rel(st.nonpade_u[i], v / (p.b * p.omega_theta)) < 1e-6, `study ${st.nonpade_u[i]} vs the page's ${v / (p.b * p.omega_theta)}`);
  assert.ok(rel(st.exact_u[i], exact / (p.b * p.omega_theta)) < 1e-9);
  // the share link carries the flap: a fresh browser reopens the three modes and the point
  const href = await shareLink(page);
  const q = await open(href);
  assert.ok(rel(await value(q, 'flutter-velocity'), v) < 1e-9, 'the link gives the same flutter point');
  assert.equal(await q.isChecked('[data-testid=lab-flap]'), true);
  assert.equal(parseFloat(await q.inputValue('[data-testid=lab-omega-beta]')), 120);
  assert.equal(await q.evaluate(() => window.flutterlab.info.n), 3);
  // off again: two modes
  before = await velocityText(page);
  await page.uncheck('[data-testid=lab-flap]');
  await flutterChange(page, before);
  assert.equal(await page.evaluate(() => window.flutterlab.info.n), 2);
});
