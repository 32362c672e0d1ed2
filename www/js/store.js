// The page's one store and its one redraw: every change marks the parts it affects, and a
// single requestAnimationFrame pass redraws the marked parts in a fixed order (like uPlot's
// batched commit). The numbers in the store come from the workers; the store only adds the
// view choices (display units, the fit entry shown, the log axis).

export const store = {
  info: null, // the data set (names, blocks, unit factors, presets): from Rust
  view: null, // the settings and what the controls show: from Rust
  result: null, // the live analysis
  error: '', // the live analysis's error, if any
  pk: null, // the p-k reference of the current loop
  table: new Map(), // key -> {an | error, ms}
  tableVersion: 0, // counts changes of the rows other than the live one
  tableStatus: '',
  system: 'SI', // display units
  entry: [0, 0], // the Q entry of the fit plot
  log: true, // log k axis of the strips
  closed: false,
  gain: NaN,
  ms: NaN, // round trip of the last live update
  openMs: NaN, // the last open's time in the worker (reading, the automatic windows, the result)
  stats: null,
  source: null, // what was opened (for the table's worker)
  seq: 0, // counts the results received
  drawn: null, // {seq, at}: the last result drawn, and when
  receivedAt: NaN, // when the last result arrived
  shareSeq: 0, // numbers the views a share link carries (main.js shareSoon)
};

const order = [];
const dirty = new Set();
let frame = 0;
// a part out of view is drawn in a frame after its last change, once no intent is waiting for
// its result, so that what the screen shows comes first (at the page's load the plots and the
// table lie below the first screen) and a drag's results are not delayed by drawing what
// cannot be seen (the plots out of view wait for the drag to pause). Whether a part is in view
// is read at the start of the pass, once for every part that said where it draws (the layout it
// needs is the frame's own); a part that did not say counts as in view.
const placeOf = new Map();
const late = new Set();
let waiting = () => false;

/** `fn()` tells whether an intent is waiting for its result (the live worker is busy). */
export function setWaiting(fn) {
  waiting = fn;
}

/** Register the renderer of a part (called in the order of registration); `el`, when given,
 *  is where the part is drawn: out of view, it is drawn in a later frame (see above). */
export function renderer(part, fn, el = null) {
  order.push([part, fn]);
  if (el) placeOf.set(part, el);
}

function outOfView(parts) {
  const out = new Set();
  const h = window.innerHeight || document.documentElement.clientHeight;
  for (const p of parts) {
    const el = placeOf.get(p);
    if (!el) continue;
    const r = el.getBoundingClientRect();
    if (r.bottom < 0 || r.top > h || (r.width === 0 && r.height === 0)) out.add(p);
  }
  return out;
}

/** Mark parts for the next frame's redraw. */
export function invalidate(...parts) {
  for (const p of parts) dirty.add(p);
  if (!frame) frame = requestAnimationFrame(flush);
}

const extra = new Map();

/** Run `fn` in the next redraw pass, once per `key` (a canvas's hover or resize redraw). */
export function schedule(key, fn) {
  extra.set(key, fn);
  if (!frame) frame = requestAnimationFrame(flush);
}

function flush() {
  frame = 0;
  const now = new Set(dirty);
  dirty.clear();
  // (the parts put off are drawn now, in view or not, unless changed again or a result is
  // awaited)
  const wait = waiting();
  let shown = false;
  const hidden = outOfView(order.map(([p]) => p).filter((p) => now.has(p) || now.has('all')));
  for (const [part, fn] of order) {
    const changed = now.has(part) || now.has('all');
    if (!(changed || (!wait && late.has(part)))) continue;
    if (changed && hidden.has(part)) { late.add(part); continue; }
    late.delete(part);
    const t0 = performance.now();
    fn();
    note(part, performance.now() - t0);
    if (part === 'summary' || part === 'plots') shown = true;
  }
  if (late.size && !frame) frame = requestAnimationFrame(flush);
  const more = [...extra.values()];
  extra.clear();
  for (const fn of more) fn();
  // which result this frame shows (its flutter point, in the summary or the plots), and when
  // it was drawn (the benchmarks read it)
  if (shown) store.drawn = { seq: store.seq, at: performance.now() };
}

/** The longest run of each part of the page's work (window.flutterlab.slowest: for tests). */
export const slowest = {};
export function note(part, ms) {
  if (!(slowest[part] >= ms)) slowest[part] = ms;
}
