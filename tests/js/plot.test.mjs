import test from 'node:test';
import assert from 'node:assert/strict';
import { ticks } from '../../www/js/plot.js';

test('ticks are round numbers covering the range', () => {
  assert.deepEqual(ticks(0, 10, 5), [0, 2, 4, 6, 8, 10]);
  const t = ticks(-0.37, 0.12, 5);
  assert.ok(t[0] >= -0.37 && t[t.length - 1] <= 0.12 && t.includes(0));
  assert.deepEqual(ticks(5, 5), [5]);
});
