// The rows' rest rule (www/js/settle.js) on mocked timers: each step is the time it names, not
// a race between real timers.
import test, { mock, beforeEach, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { Settle } from '../../www/js/settle.js';

beforeEach(() => mock.timers.enable({ apis: ['setTimeout'] }));
afterEach(() => mock.timers.reset());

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

test('rows follow once the input rests', () => {
  const st = make();
  st.settle.settle(['pk'], 20, false);
  assert.equal(st.settle.waiting, true);
  mock.timers.tick(19);
  assert.equal(st.requested.length, 0, 'not before the rest');
  mock.timers.tick(1);
  assert.deepEqual(st.requested, [['pk']]);
  assert.equal(st.settle.waiting, false);
});

test('a newer input restarts the rest, and its rows join the waiting ones', () => {
  const st = make();
  st.settle.settle(['pk'], 20, false);
  mock.timers.tick(15);
  st.settle.settle(['k'], 20, false);
  mock.timers.tick(15);
  assert.deepEqual(st.requested, [], 'the rest counts from the last input');
  mock.timers.tick(5);
  assert.deepEqual(st.requested, [['pk', 'k']]);
});

test('a strip grabbed while the rest timer runs holds the rows until its release', () => {
  const st = make();
  st.settle.settle(['pk'], 20, false);
  // grabbed before the timer fired (an earlier input's rows were waiting)
  st.held = true;
  mock.timers.tick(60);
  assert.deepEqual(st.requested, [], 'nothing is computed while the strip is held');
  assert.equal(st.settle.waiting, true, 'the rows wait for the release');
  st.held = false;
  st.settle.released();
  assert.deepEqual(st.requested, [], 'the release waits for the rest as well');
  mock.timers.tick(20);
  assert.deepEqual(st.requested, [['pk']]);
  assert.equal(st.settle.waiting, false);
});

test('cleared rows do not follow: nothing waits and nothing is asked for at the next rest', () => {
  const st = make();
  st.settle.settle(['pk'], 20, false);
  st.settle.clear();
  assert.equal(st.settle.waiting, false);
  mock.timers.tick(60);
  assert.deepEqual(st.requested, []);
  // (a strip held when its rows were cleared: its release asks for nothing)
  st.held = true;
  st.settle.settle(['k'], 20, false);
  st.settle.clear();
  st.held = false;
  st.settle.released();
  mock.timers.tick(60);
  assert.deepEqual(st.requested, []);
});
