import test from 'node:test';
import assert from 'node:assert/strict';
import { Settle } from '../../www/js/settle.js';

const wait = (ms) => new Promise((r) => setTimeout(r, ms));

function make() {
  const st = { held: false, requested: [] };
  st.settle = new Settle({
    held: () => st.held,
    rows: (waiting) => [...waiting],
    request: (rows) => st.requested.push(rows),
    staleSensitivity: () => {},
  });
  return st;
}

test('rows follow once the input rests', async () => {
  const st = make();
  st.settle.settle(['pk'], 20, false);
  assert.equal(st.requested.length, 0);
  await wait(60);
  assert.deepEqual(st.requested, [['pk']]);
});

test('a strip grabbed while the rest timer runs holds the rows until its release', async () => {
  const st = make();
  st.settle.settle(['pk'], 20, false);
  // grabbed before the timer fired (an earlier input's rows were waiting)
  st.held = true;
  await wait(60);
  assert.deepEqual(st.requested, [], 'nothing is computed while the strip is held');
  st.held = false;
  st.settle.released();
  assert.deepEqual(st.requested, [], 'the release waits for the rest as well');
  await wait(60);
  assert.deepEqual(st.requested, [['pk']]);
});
