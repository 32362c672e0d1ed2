// Unit conversions against independent definitions (NIST: 1 ft = 0.3048 m, 1 lbf = 4.4482216152605 N,
// 1 kn = 1852 m / 3600 s, 1 slug/ft^3 = 515.3788 kg/m^3, 1 psf = 47.880259 Pa). The factors are
// Rust's (info.to_si, info.display), read through the built wasm module (dist/pkg) as the page
// reads them; units.js only applies them.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { useSystems, display, fromDisplay, fmt, pct } from '../../www/js/units.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const pkg = path.join(root, 'dist/pkg/flutterlab.js');
const { initSync, Session } = await import(pkg);
initSync({ module: fs.readFileSync(path.join(root, 'dist/pkg/flutterlab_bg.wasm')) });
const example = JSON.parse(fs.readFileSync(path.join(root, 'docs/example.json'), 'utf8'));
// (the example's density, sea level, in the units it is relabelled to: the core refuses a
// density far outside its units' range)
const SEA_LEVEL = { m: 1.225, ft: 1.225 / 515.378818, in: 1.225 / (175.126835 / 0.0254 ** 3) };
const info = (units, length) => {
  const rho = SEA_LEVEL[length];
  return Session.fromJson(JSON.stringify({ ...example, units, length_unit: length, density: rho, sweep: { ...example.sweep, density: rho } }), 'u.json').info();
};

const close = (a, b, r = 1e-9) => assert.ok(Math.abs(a - b) <= r * Math.abs(b), `${a} vs ${b}`);

test('US data in feet converts to SI', () => {
  const c = info('US', 'ft').to_si;
  close(c.velocity, 0.3048);
  close(c.density, 515.378818, 1e-8);
  close(c.pressure, 47.880259, 1e-7);
});

test('US data in inches converts to SI', () => {
  const c = info('US', 'in').to_si;
  close(c.pressure, 6894.757, 1e-6); // psi
  close(c.density, 175.126835 / 0.0254 ** 3, 1e-8); // 1 slinch = 175.126835 kg, per cubic inch
});

test('SI data is unchanged', () => {
  assert.deepEqual(info('SI', 'm').to_si, { length: 1, velocity: 1, density: 1, pressure: 1 });
});

test('display round trip and knots', () => {
  useSystems(info('SI', 'm').display);
  const [v, u] = display(137.16, 'velocity', 'US');
  assert.equal(u, 'ft/s');
  close(v, 450);
  close(display(1852 / 3600, 'velocity2', 'US')[0], 1);
  close(fromDisplay(v, 'velocity', 'US'), 137.16);
  close(display(47.880259, 'pressure', 'US')[0], 1, 1e-7);
  close(display(515.378818, 'density', 'US')[0], 1, 1e-8);
  assert.deepEqual(display(3, 'velocity', 'SI'), [3, 'm/s']);
});

test('number formatting never prints NaN', () => {
  assert.equal(fmt(NaN), '—');
  assert.equal(fmt(undefined), '—');
  assert.equal(fmt(394.1209), '394.12');
  assert.equal(fmt(0), '0');
  assert.equal(fmt(1.5e-7, 3), '1.50e-7');
  assert.equal(pct(101, 100), '+1.00 %');
  assert.equal(pct(1, 0), '—');
});
