// The page: loads the wasm core, a data set, and keeps the flutter point, the plots and the
// comparison table live while the windows move. Input events are merged into one update per
// animation frame.
import init, { Session, lastPanic, version, maxFileBytes } from '../pkg/flutterlab.js';
import { Plot, COLORS } from './plot.js';
import { Strips } from './strips.js';
import { toSI, display, fromDisplay, fmt, pct } from './units.js';
import { classify } from './nastran-set.js';

const $ = (id) => document.getElementById(id);
const TWO_PI = 2 * Math.PI;

const app = {
  session: null,
  info: null,
  settings: null,
  result: null,
  pk: null,
  system: 'SI',
  conv: null,
  pending: new Map(),
  frame: 0,
  invalid: new Set(),
  table: new Map(),
  tableTimer: 0,
  tableGen: 0,
  entry: [0, 0],
  fitDirty: true,
  closed: false,
  gain: NaN,
  ctlOriginal: '',
};

// ---------- errors ----------
function describe(e) {
  const msg = e && e.message ? e.message : String(e);
  if (e instanceof WebAssembly.RuntimeError) {
    const p = lastPanic();
    return `internal error in the solver${p ? `: ${p}` : ''} — please report it; reload the page to continue`;
  }
  return msg;
}
function showError(msg) {
  const el = $('error');
  el.textContent = msg;
  el.hidden = !msg;
}
window.addEventListener('error', (ev) => showError(`internal error: ${ev.message}`));
window.addEventListener('unhandledrejection', (ev) => showError(`internal error: ${describe(ev.reason)}`));

// ---------- units ----------
const velSI = (v) => v * app.conv.velocity;
const presSI = (q) => q * app.conv.pressure;
const densSI = (r) => r * app.conv.density;
function vText(vSI) {
  const [v, u] = display(vSI, 'velocity', app.system);
  let s = `${fmt(v, 6)} ${u}`;
  if (app.system === 'US') { const [kn, ku] = display(vSI, 'velocity2', 'US'); s += ` (${fmt(kn, 5)} ${ku})`; }
  return s;
}
const qText = (qSI) => { const [q, u] = display(qSI, 'pressure', app.system); return `${fmt(q, 6)} ${u}`; };
const wText = (w) => `${fmt(w, 6)} rad/s (${fmt(w / TWO_PI, 6)} Hz)`;

// ---------- plots ----------
let plots = null;
function makePlots() {
  const paramName = () => (app.settings && app.settings.sweep.kind === 'dynamic-pressure' ? 'q' : 'V');
  const modeName = (s) => s.name;
  plots = {
    locus: new Plot($('p-locus'), { xlabel: 'Re p (1/s)', ylabel: 'Im p (rad/s)', zeroLine: true,
      readout: (s, i) => `${modeName(s)}\nRe p ${fmt(s.x[i], 5)}, Im p ${fmt(s.y[i], 5)} rad/s\n${paramName()} = ${s.ptext ? s.ptext[i] : ''}` }),
    vg: new Plot($('p-vg'), { xlabel: '', ylabel: 'g', zeroLine: true,
      ylim: (a, b) => [Math.max(a, -0.6), Math.min(b, 0.4)],
      readout: (s, i) => `${modeName(s)}\n${paramName()} ${fmt(s.x[i], 6)}, g ${fmt(s.y[i], 4)}` }),
    vf: new Plot($('p-vf'), { xlabel: '', ylabel: 'f (Hz)',
      readout: (s, i) => `${modeName(s)}\n${paramName()} ${fmt(s.x[i], 6)}, f ${fmt(s.y[i], 5)} Hz (${fmt(s.y[i] * TWO_PI, 5)} rad/s)` }),
    fit: new Plot($('p-fit'), { xlabel: 'Re Q_ij', ylabel: 'Im Q_ij', height: 300,
      readout: (s, i) => `${s.name}${s.k ? ` k = ${fmt(s.k[i], 4)}` : ''}\n${fmt(s.x[i], 5)} ${s.y[i] >= 0 ? '+' : '−'} ${fmt(Math.abs(s.y[i]), 5)} i` }),
  };
}

function paramDisplay(x) {
  // the swept parameter of the analysis in display units
  if (app.settings.sweep.kind === 'dynamic-pressure') return display(presSI(x), 'pressure', app.system)[0];
  return display(velSI(x), 'velocity', app.system)[0];
}
function paramUnit() {
  return app.settings.sweep.kind === 'dynamic-pressure' ? display(1, 'pressure', app.system)[1] : display(1, 'velocity', app.system)[1];
}

function modeLabel(m) {
  const mo = app.info.modes[m];
  return mo ? `${m}: ${mo.name}` : `row ${m}`;
}

function branchSeries(an, dashed) {
  const vg = [], vf = [], loc = [];
  const oscill = 1e-6 * Math.max(...app.info.natural_frequencies, 1e-6);
  an.branches.forEach((b) => {
    const x = [], g = [], f = [], re = [], im = [], pt = [];
    for (let j = 0; j < b.im.length; j++) {
      const px = paramDisplay(b.param[j]);
      // the locus shows every root (real ones too: divergence, rigid modes, actuator and law
      // poles); V-g and V-f only the oscillatory ones
      re.push(b.re[j]); im.push(b.im[j]); pt.push(fmt(px, 5));
      if (b.im[j] <= oscill) continue;
      x.push(px); g.push(b.g[j]); f.push(b.im[j] / TWO_PI);
    }
    if (!re.length) return;
    const color = COLORS[b.mode % COLORS.length];
    const name = `${dashed ? 'p-k ' : ''}${modeLabel(b.mode)}`;
    const base = { color, name, dash: dashed ? [5, 4] : null, width: dashed ? 1.2 : 1.8 };
    if (x.length) { vg.push({ ...base, x, y: g }); vf.push({ ...base, x, y: f }); }
    if (!dashed) loc.push({ ...base, x: re, y: im, mode: 'both', radius: 1.8, ptext: pt });
  });
  return { vg, vf, loc };
}

function drawPlots() {
  const an = app.result;
  if (!an || !plots) return;
  const live = branchSeries(an, false);
  const ref = app.pk ? branchSeries(app.pk, true) : { vg: [], vf: [] };
  const fp = an.flutter_point;
  const rp = app.pk && app.pk.flutter_point;
  const xl = `${app.settings.sweep.kind === 'dynamic-pressure' ? 'dynamic pressure' : 'velocity'} (${paramUnit()})`;
  plots.vg.opts.xlabel = xl; plots.vf.opts.xlabel = xl;
  const px = (f) => paramDisplay(app.settings.sweep.kind === 'dynamic-pressure' ? f.dynamic_pressure : f.velocity);
  const marks = (f, y, label, color) => (f ? [{ x: px(f), y, label, color }] : []);
  plots.vg.setData([...ref.vg, ...live.vg], [...marks(fp, 0, 'non-Padé', '#000'), ...marks(rp, 0, 'p-k', '#777')]);
  plots.vf.setData([...ref.vf, ...live.vf], [...marks(fp, fp ? fp.frequency / TWO_PI : 0, 'flutter', '#000')]);
  plots.locus.setData(live.loc, fp ? [{ x: 0, y: fp.frequency, label: 'flutter', color: '#000' }] : []);
  for (const p of ['vg', 'vf', 'locus']) plots[p].draw();
}

function drawFit() {
  if (!app.session || !plots) return;
  const [i, j] = app.entry;
  try {
    const c = app.session.fitCurves(i, j, 120);
    // tabular points inside the view (the window and two tabular k on each side)
    const idx = Array.from(c.k.keys()).filter((t) => c.k[t] >= c.view_lo && c.k[t] <= c.view_hi);
    const pick = (arr) => idx.map((t) => arr[t]);
    const labels = pick(Array.from(c.k, (k) => fmt(k, 3)));
    plots.fit.setData([
      { name: 'table', color: '#333', x: pick(c.table_re), y: pick(c.table_im), mode: 'points', radius: 3, labels, k: pick(c.k) },
      { name: 'non-Padé', color: '#1f77b4', x: c.fit_re, y: c.fit_im, width: 2.2, k: c.k_fit },
      { name: 'Padé n_L = 2', color: '#d62728', x: c.pade_re, y: c.pade_im, dash: [6, 4], k: c.k_pade },
    ]);
    $('fit-err').textContent = `rms error: non-Padé ${fmt(100 * c.error_nonpade, 3)} % over its window, Padé ${fmt(100 * c.error_pade, 3)} % over its fit range (non-Padé solid, Padé dashed)`;
  } catch (e) {
    $('fit-err').textContent = describe(e);
  }
  plots.fit.draw();
  app.fitDirty = false;
}

// ---------- summary ----------
function setField(id, text, value) {
  const el = $(id);
  el.textContent = text;
  el.dataset.value = value === null || value === undefined ? '' : String(value);
}

function renderSummary() {
  const an = app.result;
  const f = an && an.flutter_point;
  $('order').textContent = an ? `(order ${an.order})` : '';
  if (f) {
    setField('fv', vText(velSI(f.velocity)), velSI(f.velocity));
    setField('fq', qText(presSI(f.dynamic_pressure)), presSI(f.dynamic_pressure));
    setField('fw', wText(f.frequency), f.frequency);
    $('fk').textContent = fmt(f.k, 5);
    $('fm').textContent = f.mode_name ? `${f.mode}: ${f.mode_name}` : String(f.mode);
  } else {
    const none = an ? 'no flutter in the sweep range' : '—';
    setField('fv', none, null); setField('fq', none, null); setField('fw', none, null);
    $('fk').textContent = '—'; $('fm').textContent = '—';
  }
  const r = app.pk && app.pk.flutter_point;
  $('rv').textContent = r ? vText(velSI(r.velocity)) : app.pk ? 'no flutter in the sweep range' : 'computing…';
  $('rq').textContent = r ? qText(presSI(r.dynamic_pressure)) : '—';
  $('rw').textContent = r ? wText(r.frequency) : '—';
  const key = app.settings.sweep.kind === 'dynamic-pressure' ? 'dynamic_pressure' : 'velocity';
  $('rd').textContent = f && r ? `${pct(f[key], r[key])} in ${key === 'velocity' ? 'V' : 'q'}, ${pct(f.frequency, r.frequency)} in ω` : '—';
  const d = an && an.divergence[0];
  const rd = an && an.root_divergence && an.root_divergence[0];
  const warn = (an && an.divergence_warnings) || [];
  // the static divergence (the table at k = 0, the same for every method), and the live
  // method's own real root when the two differ (the rule and its 0.5 % live in Rust)
  $('divergence').textContent = (d ? `static divergence: ${vText(velSI(d.velocity))}, q ${qText(presSI(d.dynamic_pressure))}` : an ? 'no static divergence in the sweep range' : '')
    + (warn.length && rd ? ` (the fit's real root crosses zero at ${vText(velSI(rd.velocity))})` : '');
  $('divergence').title = warn.join('\n');
  const un = $('unstable');
  const list = an ? an.unstable_at_start || [] : [];
  un.hidden = list.length === 0;
  un.textContent = list.length ? `unstable already at the start of the sweep (${list.map((b) => modeLabel(an.branches[b].mode)).join('; ')}): its flutter lies below the range — lower “from”` : '';
  if (app.strips) app.strips.setMark(f ? f.k : null);
}

// ---------- live update ----------
function schedule() {
  if (!app.frame) app.frame = requestAnimationFrame(update);
}

function update() {
  app.frame = 0;
  if (!app.session) return;
  const t0 = performance.now();
  let err = '';
  for (const [i, [lo, hi]] of app.pending) {
    try {
      app.session.setWindow(i, lo, hi);
      app.invalid.delete(i);
    } catch (e) {
      app.invalid.add(i);
      err = describe(e);
    }
  }
  const moved = app.pending.size > 0;
  app.pending.clear();
  try {
    app.result = app.session.analyze();
  } catch (e) {
    err = describe(e);
  }
  renderSummary();
  drawPlots();
  if (moved || app.fitDirty) drawFit();
  const ms = performance.now() - t0;
  const um = $('update-ms');
  um.textContent = `${ms.toFixed(1)} ms`;
  um.dataset.value = String(ms);
  try { const es = app.session.engineStats(); um.title = `sweep points: ${es.full} solved in full, ${es.continued} continued along the sweep, ${es.from_frame} from the last frame`; um.dataset.full = String(es.full); } catch { /* no live result */ }
  showError(err);
  if (moved) scheduleTable(app.closed ? ['nonpade-real', 'nonpade-real@cl', 'nonpade'] : ['nonpade-real']);
  updateLiveRow(ms);
}

// ---------- comparison table ----------
const METHODS = [
  ['pk', 'p-k (reference)'],
  ['nonpade', 'non-Padé, current windows'],
  ['nonpade-full', 'non-Padé, unrestricted (all k)'],
  ['nonpade-real', 'non-Padé, real coefficients'],
  ['pade:1', 'Padé n_L = 1'],
  ['pade:2', 'Padé n_L = 2'],
  ['pade:3', 'Padé n_L = 3'],
  ['pade:4', 'Padé n_L = 4'],
  ['ms', 'minimum-state'],
  ['k', 'k-method'],
];

const liveKey = () => (app.closed ? 'nonpade@cl' : 'nonpade');
const refKey = () => (app.closed ? 'pk@cl' : 'pk');
function tableKeys() {
  const keys = [];
  for (const [m] of METHODS) { keys.push(m); if (app.closed) keys.push(`${m}@cl`); }
  return keys;
}

function updateLiveRow(ms) {
  if (!app.result) return;
  app.table.set(liveKey(), { an: app.result, ms });
  renderTable(liveKey());
}

// rows asked for and not yet computed accumulate, so a later, smaller request (a drag) does not
// drop the rows of an earlier one; the order follows the table
function scheduleTable(which) {
  clearTimeout(app.tableTimer);
  const gen = ++app.tableGen;
  app.tableQueue = new Set([...(app.tableQueue || []), ...which]);
  app.tableTimerPending = true;
  app.tableTimer = setTimeout(() => {
    app.tableTimerPending = false;
    const all = app.tableQueue;
    app.tableQueue = new Set();
    computeTable(tableKeys().filter((m) => all.has(m)), gen);
  }, which.length < METHODS.length ? 150 : 0);
}

function computeTable(which, gen) {
  const list = which.filter((m) => m !== liveKey());
  const next = () => {
    if (!app.session) return;
    if (gen !== app.tableGen) {
      // a newer request took over: what this run had left goes back to the queue
      for (const m of list) app.tableQueue.add(m);
      if (!app.tableTimerPending && list.length) scheduleTable([]);
      return;
    }
    const m = list.shift();
    if (!m) { $('table-status').textContent = ''; return; }
    $('table-status').textContent = `computing ${m}…`;
    const t0 = performance.now();
    try {
      const [name, cl] = m.split('@');
      const an = app.session.analyzeMethod(name, cl === 'cl');
      app.table.set(m, { an, ms: performance.now() - t0 });
      if (m === refKey()) { app.pk = an; renderSummary(); drawPlots(); }
    } catch (e) {
      app.table.set(m, { error: describe(e), ms: performance.now() - t0 });
    }
    renderTable();
    setTimeout(next, 0);
  };
  next();
}

function renderTable(only) {
  const body = $('method-table').querySelector('tbody');
  const refRow = app.table.get(refKey());
  const ref = refRow && refRow.an && refRow.an.flutter_point;
  const key = app.settings && app.settings.sweep.kind === 'dynamic-pressure' ? 'dynamic_pressure' : 'velocity';
  const labels = Object.fromEntries(METHODS);
  const rows = tableKeys().filter((m) => !only || m === only).map((m) => {
    const [name, cl] = m.split('@');
    const label = `${labels[name]}${cl ? ' — closed loop' : app.closed ? ' — open loop' : ''}`;
    const tr = document.createElement('tr');
    tr.dataset.method = m;
    if (m === refKey()) tr.className = 'ref';
    if (m === liveKey()) tr.className = 'live';
    const r = app.table.get(m);
    const range = r && r.an && r.an.pade_range;
    const states = r && r.an && r.an.method.startsWith('ms:') ? ` N = ${r.an.method.slice(3)}` : '';
    const cells = [range ? `${label}${states}, k ${fmt(range[0], 3)} to ${fmt(range[1], 3)}` : label];
    if (!r) cells.push('…', '', '', '', '', '', '');
    else if (r.error) cells.push({ err: r.error });
    else {
      const f = r.an.flutter_point;
      if (f) cells.push(vText(velSI(f.velocity)), qText(presSI(f.dynamic_pressure)), fmt(f.frequency, 6), fmt(f.frequency / TWO_PI, 6), m === refKey() ? '—' : ref ? pct(f[key], ref[key]) : '…');
      else cells.push('no flutter', '', '', '', '');
      cells.push(String(r.an.order), r.ms.toFixed(1));
    }
    for (const c of cells) {
      const td = document.createElement('td');
      if (c && c.err) { td.colSpan = 7; td.className = 'err'; td.textContent = c.err; } else td.textContent = c;
      tr.append(td);
    }
    if (r && r.an) {
      const f = r.an.flutter_point;
      tr.dataset.velocity = f ? String(velSI(f.velocity)) : '';
      tr.dataset.frequency = f ? String(f.frequency) : '';
      tr.dataset.order = String(r.an.order);
      if (range) tr.dataset.padeRange = range.join(',');
    }
    return tr;
  });
  if (only) {
    const old = body.querySelector(`tr[data-method="${only}"]`);
    if (old) { old.replaceWith(rows[0]); return; }
    if (body.children.length) return;
  }
  if (!only) body.replaceChildren(...rows);
  else renderTable();
}

// ---------- data sets ----------
function adopt(session) {
  if (app.session) app.session.free();
  app.session = session;
  app.info = session.info();
  app.settings = session.settings();
  app.conv = toSI(app.info);
  app.pk = null;
  app.result = null;
  app.table = new Map();
  app.invalid.clear();
  app.pending.clear();
  app.closed = false;
  app.gain = NaN;
  fillControl();
  $('dataset-name').textContent = app.info.name || '(unnamed)';
  $('dataset-desc').textContent = app.info.description || '';
  $('dataset-desc').title = app.info.description || '';
  fillSweepForm();
  const n = app.info.n;
  app.strips.build(app.info.modes.slice(0, n), currentBlock().k, app.settings.windows, app.settings.zero_c0);
  app.strips.setLog($('w-log').checked);
  buildPadeStrip();
  app.fitDirty = false;
  update();
  fillEntries();
  drawFit();
  scheduleTable(tableKeys());
}

function currentBlock() {
  return app.info.blocks.find((b) => Math.abs(b.mach - app.settings.mach) < 1e-9) || app.info.blocks[0];
}

function fillEntries() {
  const sel = $('entry');
  sel.replaceChildren();
  const { n, ncols, modes } = app.info;
  for (let i = 0; i < n; i++) for (let j = 0; j < ncols; j++) {
    const o = document.createElement('option');
    o.value = `${i},${j}`;
    o.textContent = `Q[${i}][${j}]${i === j ? ` (${modes[i].name})` : ''}`;
    sel.append(o);
  }
  // default: the diagonal entry of the flutter mode once known, else Q[0][0]
  const f = app.result && app.result.flutter_point;
  app.entry = f ? [f.mode, f.mode] : [0, 0];
  sel.value = `${app.entry[0]},${app.entry[1]}`;
}

async function fetchSample(file) {
  const res = await fetch(`data/${file}`);
  if (!res.ok) throw new Error(`data/${file}: HTTP ${res.status}`);
  return res.text();
}

// `text`: the file's text when it is already on its way (the opening sample)
async function loadSample(file, text = null) {
  try {
    text = await (text || fetchSample(file));
    adopt(Session.fromJson(text, file));
    $('sample').value = file;
    showError('');
  } catch (e) {
    showError(describe(e));
    if (app.info) $('sample').value = app.currentSample || '';
    return;
  }
  app.currentSample = file;
}

async function loadFiles(list) {
  // the format's file limit, checked before a byte is read
  const big = Array.from(list).find((f) => f.size > maxFileBytes());
  if (big) { showError(`${big.name}: larger than the limit of ${maxFileBytes() / 2 ** 20} MB for one file`); return; }
  try {
    const files = await Promise.all(Array.from(list, async (f) => ({ name: f.name, text: await f.text() })));
    const c = classify(files);
    if (c.kind === 'error') throw new Error(c.message);
    const s = c.kind === 'json' ? Session.fromJson(c.file.text, c.file.name) : Session.fromNastran(c.map, c.bdf, c.op4, c.f06);
    adopt(s);
    app.currentSample = '';
    $('sample').value = '';
    showError('');
  } catch (e) {
    showError(describe(e));
  }
}

// ---------- sweep form ----------
function fillSweepForm() {
  const s = app.settings.sweep;
  $('sw-kind').value = s.kind;
  const isV = s.kind === 'velocity';
  const conv = (x) => (isV ? display(velSI(x), 'velocity', app.system)[0] : display(presSI(x), 'pressure', app.system)[0]);
  $('sw-from').value = +conv(s.from).toPrecision(8);
  $('sw-to').value = +conv(s.to).toPrecision(8);
  $('sw-unit').textContent = isV ? display(1, 'velocity', app.system)[1] : display(1, 'pressure', app.system)[1];
  $('sw-points').value = s.points;
  $('sw-density').value = +display(densSI(s.density), 'density', app.system)[0].toPrecision(8);
  $('sw-density-u').textContent = display(1, 'density', app.system)[1];
  $('sw-velocity').value = +display(velSI(s.velocity), 'velocity', app.system)[0].toPrecision(8);
  $('sw-velocity-u').textContent = display(1, 'velocity', app.system)[1];
  $('sw-density-l').hidden = !isV;
  $('sw-velocity-l').hidden = isV;
  const mach = $('sw-mach');
  mach.replaceChildren(...app.info.blocks.map((b) => { const o = document.createElement('option'); o.value = String(b.mach); o.textContent = String(b.mach); return o; }));
  mach.value = String(app.settings.mach);
}

function applySweep(ev) {
  ev.preventDefault();
  const kind = $('sw-kind').value;
  const isV = kind === 'velocity';
  const num = (id) => parseFloat($(id).value);
  const fields = [['sw-from', 'from'], ['sw-to', 'to'], ['sw-points', 'points'], [isV ? 'sw-density' : 'sw-velocity', isV ? 'density' : 'velocity']];
  const bad = fields.find(([id]) => !Number.isFinite(num(id)));
  if (bad) { showError(`sweep: “${bad[1]}” is not a number`); return; }
  const back = (x) => (isV ? fromDisplay(x, 'velocity', app.system) / app.conv.velocity : fromDisplay(x, 'pressure', app.system) / app.conv.pressure);
  let from = back(num('sw-from')), to = back(num('sw-to'));
  // switching kind: the range is carried over by the core, as `--sweep` does
  if (kind !== app.settings.sweep.kind) [from, to] = app.session.sweepForKind(kind);
  const density = fromDisplay(num('sw-density'), 'density', app.system) / app.conv.density;
  const velocity = fromDisplay(num('sw-velocity'), 'velocity', app.system) / app.conv.velocity;
  const points = parseInt($('sw-points').value, 10);
  try {
    app.session.setSweep(kind, from, to, points, density, velocity, parseFloat($('sw-mach').value), false);
  } catch (e) {
    showError(describe(e));
    return;
  }
  app.settings = app.session.settings();
  fillSweepForm();
  app.strips.build(app.info.modes.slice(0, app.info.n), currentBlock().k, app.settings.windows, app.settings.zero_c0);
  app.strips.setLog($('w-log').checked);
  buildPadeStrip();
  app.pk = null;
  app.table = new Map();
  app.fitDirty = true;
  update();
  scheduleTable(tableKeys());
}

// ---------- control ----------
const PRESETS = [
  ['data', "the data's own section", null],
  ['act300', 'actuator: 3rd order, 300 rad/s', (c) => { c.actuator = act3(300); }],
  ['act1000', 'actuator: 3rd order, 1000 rad/s', (c) => { c.actuator = act3(1000); }],
  ['lag200', 'law: first-order lag 200 rad/s', (c) => { c.law = { num: [200], den: [1, 200] }; }],
  ['unit', 'law: 1 (no dynamics)', (c) => { c.law = { num: [1], den: [1] }; }],
];
function act3(w) { return { num: [w ** 3], den: [1, 2.4 * w, 2.4 * w * w, w ** 3] }; }
const polyText = (p) => (p ? p.map((x) => +x.toPrecision(10)).join(', ') : '');
const polyParse = (t) => t.split(',').map((x) => x.trim()).filter((x) => x !== '').map(Number);

function fillControl() {
  const sec = $('control');
  app.ctlOriginal = app.info.has_control ? app.session.controlJson() : '';
  sec.hidden = !app.info.has_control;
  if (!app.info.has_control) return;
  $('loop').checked = false;
  const sel = $('ctl-preset');
  if (!sel.options.length) sel.append(...PRESETS.map(([v, t]) => { const o = document.createElement('option'); o.value = v; o.textContent = t; return o; }));
  sel.value = 'data';
  showControl(JSON.parse(app.ctlOriginal));
}

function showControl(c) {
  $('act-num').value = polyText(c.actuator.num);
  $('act-den').value = polyText(c.actuator.den);
  const tf = c.law && c.law.num;
  $('law-num').value = tf ? polyText(c.law.num) : '(state space)';
  $('law-den').value = tf ? polyText(c.law.den) : '(state space)';
  $('law-num').disabled = !tf; $('law-den').disabled = !tf;
  const g = Number.isFinite(app.gain) ? app.gain : c.gain ?? 1;
  $('gain').value = g;
  const span = Math.max(1e-6, 3 * Math.abs(c.gain || 1));
  const sl = $('gain-slider');
  sl.min = String(-span); sl.max = String(span); sl.step = String(span / 500); sl.value = String(g);
  const n = app.info.n;
  const ms = $('sensor-mode');
  ms.replaceChildren();
  const shape = c.sensor.shape;
  const one = shape.filter((x) => x !== 0).length === 1 ? shape.findIndex((x) => x !== 0) : -1;
  const own = document.createElement('option'); own.value = 'data'; own.textContent = `the data's shape [${shape.map((x) => +x.toPrecision(4)).join(', ')}]`;
  ms.append(own);
  for (let i = 0; i < n; i++) { const o = document.createElement('option'); o.value = String(i); o.textContent = `mode ${i}: ${app.info.modes[i].name}`; ms.append(o); }
  ms.value = one >= 0 && shape[one] === 1 ? String(one) : 'data';
  $('sensor-qty').value = c.sensor.quantity;
  $('ctl-desc').textContent = `(surface “${c.surface}”; u = gain · law(s) · y, δ = actuator(s) · u)`;
}

function currentControl() {
  const c = JSON.parse(app.session.controlJson());
  c.actuator = { num: polyParse($('act-num').value), den: polyParse($('act-den').value) };
  if (!$('law-num').disabled) c.law = { num: polyParse($('law-num').value), den: polyParse($('law-den').value) };
  const m = $('sensor-mode').value;
  if (m !== 'data') c.sensor.shape = Array.from({ length: app.info.n }, (_, i) => (i === Number(m) ? 1 : 0));
  c.sensor.quantity = $('sensor-qty').value;
  return c;
}

function applyLoop() {
  try {
    app.session.setLoop(app.closed, app.gain);
    const before = JSON.stringify(app.settings.windows);
    app.settings = app.session.settings();
    if (JSON.stringify(app.settings.windows) !== before) { app.strips.setWindows(app.settings.windows); app.fitDirty = true; }
    buildPadeStrip();
  } catch (e) {
    showError(describe(e));
    app.closed = false; $('loop').checked = false;
    try { app.session.setLoop(false, NaN); } catch { /* open loop always works */ }
    return false;
  }
  return true;
}

function loopChanged(full) {
  if (!applyLoop()) return;
  app.pk = null;
  if (full) app.table = new Map();
  renderTable();
  update();
  scheduleTable(full ? tableKeys() : tableKeys().filter((k) => k.endsWith('@cl')));
}

function wireControl() {
  $('loop').addEventListener('change', () => { app.closed = $('loop').checked; loopChanged(true); });
  // the slider is live (one update per frame, windows kept); a typed gain or the slider's
  // release also lets automatic windows follow the new flutter point, as the command line does
  const setGain = (g, from, live) => {
    if (!Number.isFinite(g)) return;
    app.gain = g;
    if (from !== 'input') $('gain').value = String(+g.toPrecision(8));
    if (from !== 'slider') $('gain-slider').value = String(g);
    if (live) { try { app.session.setGain(g); } catch (e) { showError(describe(e)); return; } } else if (!applyLoop()) return;
    if (!app.closed) return;
    app.pk = null;
    // closed-loop rows of the old gain are stale: show them as pending until recomputed
    for (const k of [...app.table.keys()]) if (k.endsWith('@cl') && k !== liveKey()) app.table.delete(k);
    renderTable();
    schedule();
    clearTimeout(app.gainTimer);
    app.gainTimer = setTimeout(() => scheduleTable(tableKeys().filter((k) => k.endsWith('@cl'))), 200);
  };
  $('gain').addEventListener('change', () => setGain(parseFloat($('gain').value), 'input', false));
  $('gain-slider').addEventListener('input', () => setGain(parseFloat($('gain-slider').value), 'slider', true));
  $('gain-slider').addEventListener('change', () => setGain(parseFloat($('gain-slider').value), 'slider', false));
  $('ctl-preset').addEventListener('change', () => {
    const p = PRESETS.find((x) => x[0] === $('ctl-preset').value);
    const c = p && p[2] ? currentControl() : JSON.parse(app.ctlOriginal);
    if (p && p[2]) p[2](c);
    if (!p || !p[2]) app.gain = NaN;
    showControl(c);
  });
  $('ctl-apply').addEventListener('click', () => {
    let c;
    try {
      c = currentControl();
      if (c.actuator.num.some((x) => !Number.isFinite(x)) || c.actuator.den.some((x) => !Number.isFinite(x))) throw new Error('control.actuator: the coefficients must be numbers separated by commas');
      if (c.law.num && (c.law.num.some((x) => !Number.isFinite(x)) || c.law.den.some((x) => !Number.isFinite(x)))) throw new Error('control.law: the coefficients must be numbers separated by commas');
      app.session.setControl(JSON.stringify(c));
    } catch (e) { showError(describe(e)); return; }
    showError('');
    loopChanged(true);
  });
}

// ---------- Padé fit range ----------
const RATIONAL = ['pade:1', 'pade:2', 'pade:3', 'pade:4', 'ms'];
const rationalKeys = () => tableKeys().filter((m) => RATIONAL.includes(m.split('@')[0]));
const padeRangeName = () => (app.settings.pade_range_auto ? 'default rule' : 'your range');

function buildPadeStrip() {
  $('pade-exact').checked = app.settings.pade_exact;
  const r = app.settings.pade_range;
  if (!r) { app.padeStrip.root.replaceChildren(); return; }
  app.padeStrip.build([{ name: padeRangeName(), index: false }], currentBlock().k, [r], []);
  app.padeStrip.setLog($('w-log').checked);
}

// a drag moves the range a tabular k at a time; the rational rows (and the fit plot) are
// recomputed once the range rests (they are not the live row)
function setPadeRange(lo, hi) {
  try { app.session.setPadeRange(lo, hi); } catch (e) { showError(describe(e)); app.settings = app.session.settings(); buildPadeStrip(); return; }
  app.settings = app.session.settings();
  const name = app.padeStrip.root.querySelector('.strip-name');
  if (name) name.textContent = padeRangeName();
  app.fitDirty = true;
  drawFit();
  scheduleTable(rationalKeys());
}

// ---------- wiring ----------
function wire() {
  app.padeStrip = new Strips($('pade-strip'), {
    onWindow: (_, lo, hi) => setPadeRange(lo, hi),
    onZeroC0: () => {},
    onReset: () => { setPadeRange(NaN, NaN); buildPadeStrip(); },
  }, { prefix: 'pade-range', zeroC0: false, label: () => 'the Padé and minimum-state fit range' });
  app.strips = new Strips($('strips'), {
    onWindow: (i, lo, hi) => { app.pending.set(i, [lo, hi]); schedule(); },
    onZeroC0: (i, on) => {
      try { app.session.setZeroC0(i, on); app.settings = app.session.settings(); } catch (e) { showError(describe(e)); return; }
      app.fitDirty = true; schedule(); scheduleTable(app.closed ? ['nonpade-real', 'nonpade-real@cl', 'nonpade'] : ['nonpade-real']);
    },
    onReset: (i) => { const w = app.settings.auto[i]; app.strips.rows[i].lo = w[0]; app.strips.rows[i].hi = w[1]; app.strips.sync(i); app.pending.set(i, w); schedule(); },
  });
  const setAll = (ws) => {
    try { app.session.setWindows(new Float64Array(ws.flat())); } catch (e) { showError(describe(e)); return; }
    app.strips.setWindows(ws);
    app.fitDirty = true;
    schedule();
    scheduleTable(app.closed ? ['nonpade-real', 'nonpade-real@cl', 'nonpade'] : ['nonpade-real']);
  };
  $('w-auto').addEventListener('click', () => setAll(app.settings.auto));
  $('w-seed').addEventListener('click', () => { try { setAll(app.session.seedWindows()); } catch (e) { showError(describe(e)); } });
  $('w-full').addEventListener('click', () => { const k = currentBlock().k; setAll(app.settings.windows.map(() => [k[0], k[k.length - 1]])); });
  $('pade-exact').addEventListener('change', () => {
    app.session.setPadeExact($('pade-exact').checked);
    app.settings = app.session.settings();
    scheduleTable(rationalKeys());
  });
  $('w-log').addEventListener('change', () => { app.strips.setLog($('w-log').checked); app.padeStrip.setLog($('w-log').checked); });
  wireControl();
  $('sweep-form').addEventListener('submit', applySweep);
  $('sw-kind').addEventListener('change', () => { $('sw-density-l').hidden = $('sw-kind').value !== 'velocity'; $('sw-velocity-l').hidden = $('sw-kind').value === 'velocity'; });
  $('units').addEventListener('change', () => {
    app.system = $('units').value;
    fillSweepForm(); renderSummary(); renderTable();
    for (const p of Object.values(plots)) p.dirty = true;
    drawPlots();
  });
  $('entry').addEventListener('change', () => { app.entry = $('entry').value.split(',').map(Number); drawFit(); });
  $('sample').addEventListener('change', () => { if ($('sample').value) loadSample($('sample').value); });
  $('file').addEventListener('change', async () => { const f = $('file').files; if (f && f.length) await loadFiles(f); $('file').value = ''; });
  document.addEventListener('dragover', (e) => { e.preventDefault(); document.body.classList.add('dragging'); });
  document.addEventListener('dragleave', (e) => { if (e.target === document.documentElement || e.target === document.body) document.body.classList.remove('dragging'); });
  document.addEventListener('drop', (e) => {
    e.preventDefault();
    document.body.classList.remove('dragging');
    if (e.dataTransfer && e.dataTransfer.files.length) loadFiles(e.dataTransfer.files);
  });
}

async function main() {
  performance.mark('flutterlab-start');
  // the wasm module compiles while the sample list and the opening sample arrive, and while
  // the page builds its plots
  const manifestP = fetch('data/samples.json').then((r) => r.json());
  const wanted = new URLSearchParams(location.search).get('sample');
  const firstP = manifestP.then((m) => (m.samples.some((s) => s.file === wanted) ? wanted : m.default));
  const textP = firstP.then(fetchSample);
  textP.catch(() => {}); // a failed fetch is reported by loadSample
  const wasmP = init({ module_or_path: new URL('../pkg/flutterlab_bg.wasm', import.meta.url) });
  makePlots();
  wire();
  const [, manifest] = await Promise.all([wasmP, manifestP]);
  performance.mark('flutterlab-wasm');
  $('version').textContent = version();
  const sel = $('sample');
  const blank = document.createElement('option');
  blank.value = ''; blank.textContent = '(your file)'; blank.disabled = true;
  sel.append(blank, ...manifest.samples.map((s) => { const o = document.createElement('option'); o.value = s.file; o.textContent = s.title; return o; }));
  await loadSample(await firstP, textP);
  // the time from navigation to the first flutter point on screen (the load benchmark reads it)
  document.body.dataset.readyMs = String(performance.now());
  document.body.dataset.ready = 'true';
  if ('serviceWorker' in navigator && location.protocol !== 'file:') navigator.serviceWorker.register('sw.js').catch(() => {});
}

window.flutterlab = app; app.debug = { drawPlots: () => drawPlots(), renderSummary: () => renderSummary(), renderTable: () => renderTable(), drawFit: () => drawFit(), plots: () => plots }; // for the benchmark script and for curious users (the console)
main().catch((e) => showError(describe(e)));
