// The numbers, in a module worker: one wasm session per worker. The page posts {id, op, args}
// and receives {id, ok: true, value} or {id, ok: false, error}. Every rule lives in Rust; this
// file passes intents in and results out, and decides when a drag's next step is computed
// ahead (below).
import { deflateUpTo } from './share.js';
import init, { Session, DeckJob, lastPanic, version, maxFileBytes, labDefaults, labExact, labStudy, nastranNeeds, wingDefaults, wingDeck, wingPoint, wingStripReference, WingJob, envelopeAltitudes } from '../pkg/flutterlab.js';

// the compiled module: the page compiles it once (js/boot.js) and boots every worker
// with it (the first message), so that a worker ended by a cancel comes back in a few
// milliseconds
let ready = null;
let session = null;

function describe(e) {
  if (e instanceof WebAssembly.RuntimeError) {
    const p = lastPanic();
    return `internal error in the solver${p ? `: ${p}` : ''} — please report it; reload the page to continue`;
  }
  return e && e.message ? e.message : String(e);
}

// a new data set replaces the old one only once it opened and analyzed
function open(make) {
  const t0 = performance.now();
  const s = make();
  const opened = { info: s.info(), view: s.view(), analysis: s.analyze(), stats: s.engineStats() };
  opened.worker_ms = performance.now() - t0;
  // (a step computed ahead on the old session, while a deck was being computed, goes with it)
  dropAhead();
  if (session) session.free();
  session = s;
  applied = '';
  return opened;
}

const need = () => { if (!session) throw new Error('no data set is open'); return session; };

// the table's worker computes each row at the live worker's state: it is applied when it
// differs from the last one applied here
let applied = '';
function at(state) {
  const s = need();
  const key = state ? JSON.stringify(state) : '';
  if (state && key !== applied) { s.apply({ type: 'state', state }); applied = key; }
  return s;
}

// The drag's next intent, computed ahead. Once the worker has answered a window intent that
// the page sent as a step of a move (a drag or an arrow key: `moving`; not a typed value), it
// applies the intent that would continue the move (Rust's `Session.nextIntent`: each end of
// the window on by the tabular k it just moved) to a copy of the session while it waits; when
// that intent comes next, the copy becomes the session and its result is the answer (the same
// numbers: the same state and intent, computed earlier). Any other call, or another intent,
// drops the copy. Only while an apply is short beside a frame: a long one computed ahead would
// hold up an intent that does not continue the drag.
const AHEAD_MAX_MS = 8;
let ahead = null;
let aheadOn = true;
let aheadMaxMs = AHEAD_MAX_MS;
// (every message counts, when it arrives: a copy scheduled by a call that a later message
// followed is not computed; `current` is the number of the call being carried out)
let calls = 0;
let current = 0;
// a panic in the solver while computing ahead (WebAssembly.RuntimeError): the next call says
// so, as a panic of its own would
let broken = null;
// (after a panic freeing may fail too: the instance is broken, and `broken` says so)
function release(s) {
  try { if (s) s.free(); } catch { /* see above */ }
}
function dropAhead() {
  const a = ahead;
  ahead = null;
  if (a) release(a.session);
}
const sameWindow = (a, b) => a.type === 'window' && b.type === 'window' && a.row === b.row && a.kmin === b.kmin && a.kmax === b.kmax;
const sameFit = (a, b) => (!a && !b) || (!!a && !!b && a.length === b.length && a.every((x, i) => x === b[i]));

// the intent's result, with the fit plot's curves of entry fit = [i, j, points] when the page
// asks (one message and one frame a change)
function applyTo(s, intent, fit) {
  const r = s.apply(intent);
  if (fit) {
    r.fit_of = fit;
    try { r.fit = s.fitCurves(...fit); } catch (e) { r.fit_error = describe(e); }
  }
  return r;
}

function computeAhead(seen, fit) {
  if (seen !== calls || !session || !aheadOn || broken) return;
  dropAhead();
  let copy = null;
  try {
    const next = session.nextIntent();
    if (!next) return;
    const t0 = performance.now();
    copy = session.fork();
    const value = applyTo(copy, next, fit);
    value.ahead_ms = performance.now() - t0;
    ahead = { intent: next, fit, session: copy, value };
    // (the page notes it: a test waits for the next step to be computed ahead before it moves)
    self.postMessage({ note: 'ahead' });
  } catch (e) {
    // a refused guess (the intent, if it comes, is refused by the session itself), or a panic
    if (e instanceof WebAssembly.RuntimeError) { broken = describe(e); aheadOn = false; return; }
    release(copy);
  }
}

/** A source with its files' texts (the page posts a user's files, not their texts:
 *  loading.js `forWorker`). */
async function texts(src) {
  if (!src.blobs) return src;
  const named = Object.fromEntries(await Promise.all(Object.entries(src.blobs).map(async ([n, b]) => [n, await b.text()])));
  return src.kind === 'json' ? { ...src, text: named[src.name] } : { ...src, map: named };
}

const ops = {
  hello: () => ({ version: version(), maxFileBytes: maxFileBytes() }),
  open: async (given) => {
    const src = await texts(given);
    return open(() => (src.kind === 'json' ? Session.fromJson(src.text, src.name) : src.kind === 'lab' ? Session.fromLab(src.params) : src.kind === 'wing' ? Session.fromWing(src.params) : Session.fromNastran(src.map, src.bdf, src.op4, src.f06, src.options)));
  },
  // what a Nastran set leaves to the options of an OUTPUT4 file without the deck's AERO and
  // MKAERO cards (Rust's `options_needed`: with a deck only its files are read, else the op4)
  needs: async (given) => {
    const wanted = (n) => (given.bdf ? n !== given.op4 && n !== given.f06 : n === given.op4);
    const src = await texts(given.blobs ? { ...given, blobs: Object.fromEntries(Object.entries(given.blobs).filter(([n]) => wanted(n))) } : given);
    return nastranNeeds(src.map, src.bdf, src.op4 ?? '');
  },
  // the time of the apply in the worker travels with its result (the page shows it beside the
  // round trip; `ahead_ms` when it was computed ahead)
  apply: (intent, fit, moving) => {
    applied = '';
    if (broken) throw new Error(broken);
    const t0 = performance.now();
    let r;
    if (ahead && sameWindow(ahead.intent, intent) && sameFit(ahead.fit, fit)) {
      need().free();
      ({ session, value: r } = ahead);
      ahead = null;
    } else {
      dropAhead();
      r = applyTo(need(), intent, fit);
    }
    r.worker_ms = performance.now() - t0;
    if (moving && intent.type === 'window' && (r.ahead_ms ?? r.worker_ms) < aheadMaxMs) {
      const seen = current;
      setTimeout(() => computeAhead(seen, fit), 0);
    }
    return r;
  },
  // (computing ahead on or off, and below which apply time: the benchmark measures both, a
  // test lifts the time limit)
  ahead: (on, maxMs = AHEAD_MAX_MS) => { aheadOn = !!on; aheadMaxMs = maxMs; dropAhead(); return aheadOn; },
  // (for the benchmark: these intents applied in turn, back to back or `gap` ms apart, in this
  // worker; the apply times in ms. The state is put back afterwards.)
  replay: async (intents, gap) => {
    const s = need();
    const state = s.view().state;
    const times = [];
    try {
      for (const intent of intents) {
        if (gap) await new Promise((r) => setTimeout(r, gap));
        const t0 = performance.now();
        s.apply(intent);
        times.push(performance.now() - t0);
      }
    } finally {
      s.apply({ type: 'state', state });
    }
    return times;
  },
  // a table row at a given state (the live worker's): the state is applied first when it differs
  method: (name, closed, state) => at(state).analyzeMethod(name, closed),
  // the flight envelope: its altitudes, then one matched point a call (envelope.js)
  envelopeAltitudes: (text) => envelopeAltitudes(text),
  envelopePoint: (h, method, vd, md, margin, state) => at(state).envelopePoint(h, method, vd, md, margin),
  // a row of another data set, a sample of data/ (the deck sample's reference: the OUTPUT4
  // sample), at the sweep, Mach and interpolation of the given state; the sample stays open in
  // this worker for the next row
  sampleMethod: async (file, name, state) => {
    let s = samples.get(file);
    if (!s) {
      const res = await fetch(new URL(`../data/${file}`, self.location.href));
      if (!res.ok) throw new Error(`data/${file}: HTTP ${res.status}`);
      s = Session.fromJson(await res.text(), file);
      samples.set(file, s);
    }
    if (state) s.apply({ type: 'sweep', sweep: state.sweep, mach: state.mach, spline: state.spline });
    return s.analyzeMethod(name, false);
  },
  fit: (i, j, points) => need().fitCurves(i, j, points),
  // the sensitivity to every window at a given state (the table's worker computes it)
  sensitivity: (state) => at(state).sensitivity(),
  // one k_min line of the window map of a row
  mapLine: (row, a, state) => at(state).windowMapLine(row, a),
  report: (what) => (what === 'csv' ? need().reportCsv() : need().reportJson()),
  toJson: () => need().toJson(),
  // the data set's text for a share link, deflated here (a 100-mode model's 30 MB text would be a
  // 100 ms copy into the page), or null once it is over the link's limit
  packed: (limit) => deflateUpTo(need().toJson(), limit),
  // the typical-section lab: the generator's defaults, the exact point and the study (its data
  // set opens through `open` with {kind: 'lab', params})
  labDefaults: () => labDefaults(),
  labExact: (p) => labExact(p),
  labStudy: (p, name, from, to, n) => labStudy(p, name, from, to, n),
  // the wing lab: its defaults, its deck, one wing's flutter points (the study's), the strip-theory
  // Goland point (its data set opens through `open` with {kind: 'wing', params})
  wingDefaults: () => wingDefaults(),
  wingDeck: (p) => wingDeck(p),
  wingPoint: (p) => wingPoint(p),
  wingStripReference: () => wingStripReference(),
  // the wing lab's wing made by two workers (the live one and the page's wing helper): each
  // computes Q at its own pairs; the helper posts its Q through `port` (wingHalf), and the live
  // worker, once its own are computed, takes them and opens the wing (openWing)
  wingHalf: (params, pairs, port) => {
    let job = null;
    try {
      job = new WingJob(params);
      job.compute(Uint32Array.from(pairs));
      const forces = job.forces(Uint32Array.from(pairs));
      port.postMessage({ ok: true, forces }, [forces.buffer]);
    } catch (e) {
      port.postMessage({ ok: false, error: describe(e) });
    } finally {
      release(job);
      port.close();
    }
    return true;
  },
  openWing: async (params, mine, theirs, port) => {
    const got = new Promise((r) => { port.onmessage = (e) => r(e.data); });
    let job = null;
    try {
      job = new WingJob(params);
      job.compute(Uint32Array.from(mine));
      const g = await got;
      if (!g.ok) throw new Error(g.error);
      job.set_forces(Uint32Array.from(theirs), g.forces);
      return open(() => job.finish());
    } finally {
      release(job);
      port.close();
    }
  },
  // the open data set's geometry for the 3-D view (null without)
  geometry: () => need().geometry(),
};

// the branch columns of an analysis are views into one buffer (src/wasm.rs): it is moved to the
// page, not copied
function moved(v) {
  const an = v && (v.analysis || (v.branches ? v : null));
  const b = an && an.branches && an.branches[0];
  return b && b.re && b.re.buffer instanceof ArrayBuffer ? [b.re.buffer] : [];
}

const samples = new Map();

// A deck alone (no OUTPUT4 file): its import in steps (Rust's DeckJob: the deck read, the modes,
// the lattice and the boxes' motions; then one (Mach, k) pair a step; then the session). Each
// step is one turn of the queue below, and the worker yields between steps, so that the calls
// that arrive meanwhile are answered between them (the open data set keeps working until the
// new one replaces it), the page hears the progress ({note: 'progress', job, text}) and a
// cancel (`cancelDeck`, outside the queue) stops the job before its next step. The session
// open before stays open unless the job finishes; the reply carries the data set's text, so
// that the table's worker (and a restart) opens it without computing it again.
let deckCancelled = 0;
const yieldTurn = () => new Promise((r) => setTimeout(r));
function openDeck(id, given, job) {
  const t0 = performance.now();
  let dj = null;
  let sizes = null;
  let computeMs = 0;
  const progress = (text, done, total) => self.postMessage({ note: 'progress', job, text, done, total });
  const turn = (fn) => new Promise((resolve, reject) => { queue = queue.then(async () => { try { resolve(await fn()); } catch (e) { reject(e); } }); });
  const timed = (fn) => { const t = performance.now(); try { return fn(); } finally { computeMs += performance.now() - t; } };
  const stopped = () => { if (job <= deckCancelled) throw new Error('cancelled'); };
  (async () => {
    try {
      const total = await turn(async () => {
        if (!ready) throw new Error('openDeck before the worker was booted');
        await ready;
        const src = await texts(given);
        stopped();
        progress('reading the deck, the modes and the lattice…', 0, 0);
        await yieldTurn();
        stopped();
        dj = timed(() => new DeckJob(src.map, src.bdf, src.options));
        sizes = dj.sizes();
        return dj.total();
      });
      const what = `${sizes.boxes} boxes, ${sizes.modes} modes`;
      progress(`modes and lattice: ${what}`, 0, total);
      for (let done = 0; done < total;) {
        await yieldTurn();
        done = await turn(() => { stopped(); return timed(() => dj.step()); });
        progress(`Q(k): pair ${done} of ${total} (${what})`, done, total);
      }
      await yieldTurn();
      const opened = await turn(() => {
        stopped();
        const o = open(() => timed(() => dj.finish()));
        o.json = session.toJson();
        o.deck = { ...sizes, pairs: total, compute_ms: computeMs };
        o.worker_ms = performance.now() - t0;
        return o;
      });
      self.postMessage({ id, ok: true, value: opened }, moved(opened));
    } catch (err) {
      self.postMessage({ id, ok: false, error: describe(err) });
    } finally {
      release(dj);
    }
  })();
}

// one call at a time, in the order sent (`replay` waits between its applies; a deck's import
// takes one turn a step, above)
let queue = Promise.resolve();
self.onmessage = (e) => {
  const { id, op, args } = e.data;
  if (op === 'cancelDeck') { deckCancelled = Math.max(deckCancelled, args[0]); self.postMessage({ id, ok: true, value: true }); return; }
  const mine = ++calls;
  if (op !== 'apply') dropAhead();
  if (op === 'boot') ready = init({ module_or_path: args[0] });
  if (op === 'openDeck') { openDeck(id, ...args); return; }
  queue = queue.then(async () => {
    try {
      if (!ready) throw new Error(`${op} before the worker was booted`);
      await ready;
      current = mine;
      const value = op === 'boot' ? true : await ops[op](...args);
      self.postMessage({ id, ok: true, value }, moved(value));
    } catch (err) {
      self.postMessage({ id, ok: false, error: describe(err) });
    }
  });
};
