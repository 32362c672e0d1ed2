import test from 'node:test';
import assert from 'node:assert/strict';
import { snap, step, shiftWindow, axis, nearestIndex } from '../../www/js/windows.js';

const K = [0.001, 0.05, 0.1, 0.2, 0.5, 1, 1.2, 1.5, 2, 3];

test('snap and step move to tabular k', () => {
  assert.equal(snap(K, 0.16), 0.2);
  assert.equal(snap(K, 0.14), 0.1);
  assert.equal(step(K, 0.2, 1), 0.5);
  assert.equal(step(K, 0.2, -1), 0.1);
  assert.equal(step(K, 3, 1), 3);
  assert.equal(step(K, 0.001, -1), 0.001);
  assert.equal(step(K, 0.3, 1), 0.5);
  assert.equal(nearestIndex(K, 1.05), 5);
  // a typed k a rounding away from a tabular k steps from that k
  assert.equal(step(K, 0.2 + 1e-12, 1), 0.5);
  assert.equal(step(K, 0.2 - 1e-12, -1), 0.1);
});

test('a body drag keeps the number of points and stays in the table', () => {
  assert.deepEqual(shiftWindow(K, 0.05, 0.5, 2), [0.2, 1.2]);
  assert.deepEqual(shiftWindow(K, 0.05, 0.5, -5), [0.001, 0.2]);
  assert.deepEqual(shiftWindow(K, 0.05, 0.5, 20), [1.2, 3]);
});

test('axes map the table ends to 0 and 1 and invert', () => {
  for (const log of [false, true]) {
    const a = axis(K, log);
    assert.ok(Math.abs(a.to(0.001)) < 1e-12);
    assert.ok(Math.abs(a.to(3) - 1) < 1e-12);
    assert.ok(Math.abs(a.from(a.to(0.5)) - 0.5) < 1e-12);
  }
  // k = 0 in a table sits at the left edge of a log axis
  const z = axis([0, 0.02, 0.04, 2], true);
  assert.ok(z.to(0) === z.to(0.01) && z.to(0) <= 0);
});
