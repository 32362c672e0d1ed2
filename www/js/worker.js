// The numbers, in a module worker: one wasm session per worker. The page posts {id, op, args}
// and receives {id, ok: true, value} or {id, ok: false, error}. Every rule lives in Rust; this
// file only passes intents in and results out.
import init, { Session, lastPanic, version, maxFileBytes, labModel, labExact, labStudy } from '../pkg/flutterlab.js';

const ready = init({ module_or_path: new URL('../pkg/flutterlab_bg.wasm', import.meta.url) });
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
  const s = make();
  const opened = { info: s.info(), view: s.view(), analysis: s.analyze(), stats: s.engineStats() };
  if (session) session.free();
  session = s;
  return opened;
}

const need = () => { if (!session) throw new Error('no data set is open'); return session; };

const ops = {
  hello: () => ({ version: version(), maxFileBytes: maxFileBytes() }),
  open: (src) => open(() => (src.kind === 'json' ? Session.fromJson(src.text, src.name) : Session.fromNastran(src.map, src.bdf, src.op4, src.f06))),
  // the time of the apply in the worker travels with its result (the page shows it beside the
  // round trip)
  apply: (intent) => { const t0 = performance.now(); const r = need().apply(intent); r.worker_ms = performance.now() - t0; return r; },
  // a table row at a given state (the live worker's): the state is applied first when it differs
  method: (name, closed, state) => { const s = need(); if (state) s.apply({ type: 'state', state }); return s.analyzeMethod(name, closed); },
  fit: (i, j, points) => need().fitCurves(i, j, points),
  // the sensitivity to every window at a given state (the table's worker computes it)
  sensitivity: (state) => { const s = need(); if (state) s.apply({ type: 'state', state }); return s.sensitivity(); },
  report: (what) => (what === 'csv' ? need().reportCsv() : need().reportJson()),
  toJson: () => need().toJson(),
  // the typical-section lab: its data (the generator's text), exact point and study
  labModel: (p) => labModel(p),
  labExact: (p) => labExact(p),
  labStudy: (p, name, from, to, n) => labStudy(p, name, from, to, n),
};

self.onmessage = async (e) => {
  const { id, op, args } = e.data;
  try {
    await ready;
    const value = ops[op](...args);
    self.postMessage({ id, ok: true, value });
  } catch (err) {
    self.postMessage({ id, ok: false, error: describe(err) });
  }
};
