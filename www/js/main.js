// The page: loads the wasm core, a data set, and keeps the flutter point, the plots and the
// comparison table live while the windows move. Input events are merged into one update per
// animation frame.
import init, { Session, lastPanic, version } from '../pkg/flutterlab.js';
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
      if (b.im[j] <= oscill) continue;
      const px = paramDisplay(b.param[j]);
      x.push(px); g.push(b.g[j]); f.push(b.im[j] / TWO_PI); re.push(b.re[j]); im.push(b.im[j]); pt.push(fmt(px, 5));
    }
    if (!x.length) return;
    const color = COLORS[b.mode % COLORS.length];
    const name = `${dashed ? 'p-k ' : ''}${modeLabel(b.mode)}`;
    const base = { color, name, dash: dashed ? [5, 4] : null, width: dashed ? 1.2 : 1.8 };
    vg.push({ ...base, x, y: g });
    vf.push({ ...base, x, y: f });
    if (!dashed) loc.push({ ...base, x: re, y: im, mode: 'both', radius: 1.8, ptext: pt });
  });
  return { vg, vf, loc };
}

function drawPlots() {
  const an = app.result;
  if (!an || !plots) return;
  const live = branchSeries(an, false);
  const ref = app.pk ? branchSeries(app.pk, true) : { vg: [], vf: [] };
  const fp = an.flutter.find((f) => f.kind === 'onset');
  const rp = app.pk && app.pk.flutter.find((f) => f.kind === 'onset');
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
    $('fit-err').textContent = `rms error: non-Padé ${fmt(100 * c.error_nonpade, 3)} % over its window, Padé ${fmt(100 * c.error_pade, 3)} % over the table (non-Padé solid, Padé dashed)`;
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
  const f = an && an.flutter.find((x) => x.kind === 'onset');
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
  const r = app.pk && app.pk.flutter.find((x) => x.kind === 'onset');
  $('rv').textContent = r ? vText(velSI(r.velocity)) : app.pk ? 'no flutter in the sweep range' : 'computing…';
  $('rq').textContent = r ? qText(presSI(r.dynamic_pressure)) : '—';
  $('rw').textContent = r ? wText(r.frequency) : '—';
  const key = app.settings.sweep.kind === 'dynamic-pressure' ? 'dynamic_pressure' : 'velocity';
  $('rd').textContent = f && r ? `${pct(f[key], r[key])} in ${key === 'velocity' ? 'V' : 'q'}, ${pct(f.frequency, r.frequency)} in ω` : '—';
  const d = an && an.divergence[0];
  $('divergence').textContent = d ? `divergence: ${vText(velSI(d.velocity))}, q ${qText(presSI(d.dynamic_pressure))}` : an ? 'no divergence in the sweep range' : '';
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
  showError(err);
  if (moved) scheduleTable(['nonpade-real']);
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
  ['k', 'k-method'],
];

function updateLiveRow(ms) {
  if (!app.result) return;
  app.table.set('nonpade', { an: app.result, ms });
  renderTable('nonpade');
}

function scheduleTable(which) {
  clearTimeout(app.tableTimer);
  const gen = ++app.tableGen;
  app.tableTimer = setTimeout(() => computeTable(which, gen), which.length < METHODS.length ? 150 : 0);
}

function computeTable(which, gen) {
  const list = which.filter((m) => m !== 'nonpade');
  const next = () => {
    if (gen !== app.tableGen || !app.session) return;
    const m = list.shift();
    if (!m) { $('table-status').textContent = ''; return; }
    $('table-status').textContent = `computing ${m}…`;
    const t0 = performance.now();
    try {
      const an = app.session.analyzeMethod(m);
      app.table.set(m, { an, ms: performance.now() - t0 });
      if (m === 'pk') { app.pk = an; renderSummary(); drawPlots(); }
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
  const refRow = app.table.get('pk');
  const ref = refRow && refRow.an && refRow.an.flutter.find((f) => f.kind === 'onset');
  const key = app.settings && app.settings.sweep.kind === 'dynamic-pressure' ? 'dynamic_pressure' : 'velocity';
  const rows = METHODS.filter(([m]) => !only || m === only).map(([m, label]) => {
    const tr = document.createElement('tr');
    tr.dataset.method = m;
    if (m === 'pk') tr.className = 'ref';
    if (m === 'nonpade') tr.className = 'live';
    const r = app.table.get(m);
    const cells = [label];
    if (!r) cells.push('…', '', '', '', '', '', '');
    else if (r.error) cells.push({ err: r.error });
    else {
      const f = r.an.flutter.find((x) => x.kind === 'onset');
      if (f) cells.push(vText(velSI(f.velocity)), qText(presSI(f.dynamic_pressure)), fmt(f.frequency, 6), fmt(f.frequency / TWO_PI, 6), m === 'pk' ? '—' : ref ? pct(f[key], ref[key]) : '…');
      else cells.push('no flutter', '', '', '', '');
      cells.push(String(r.an.order), r.ms.toFixed(1));
    }
    for (const c of cells) {
      const td = document.createElement('td');
      if (c && c.err) { td.colSpan = 7; td.className = 'err'; td.textContent = c.err; } else td.textContent = c;
      tr.append(td);
    }
    if (r && r.an) {
      const f = r.an.flutter.find((x) => x.kind === 'onset');
      tr.dataset.velocity = f ? String(velSI(f.velocity)) : '';
      tr.dataset.frequency = f ? String(f.frequency) : '';
      tr.dataset.order = String(r.an.order);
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
  $('dataset-name').textContent = app.info.name || '(unnamed)';
  $('dataset-desc').textContent = app.info.description || '';
  $('dataset-desc').title = app.info.description || '';
  fillSweepForm();
  const n = app.info.n;
  app.strips.build(app.info.modes.slice(0, n), currentBlock().k, app.settings.windows, app.settings.zero_c0);
  app.strips.setLog($('w-log').checked);
  app.fitDirty = false;
  update();
  fillEntries();
  drawFit();
  scheduleTable(METHODS.map((m) => m[0]));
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
  const f = app.result && app.result.flutter.find((x) => x.kind === 'onset');
  app.entry = f ? [f.mode, f.mode] : [0, 0];
  sel.value = `${app.entry[0]},${app.entry[1]}`;
}

async function loadSample(file) {
  try {
    const res = await fetch(`data/${file}`);
    if (!res.ok) throw new Error(`data/${file}: HTTP ${res.status}`);
    const text = await res.text();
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
  const files = await Promise.all(Array.from(list, async (f) => ({ name: f.name, text: await f.text() })));
  const c = classify(files);
  try {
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
  const back = (x) => (isV ? fromDisplay(x, 'velocity', app.system) / app.conv.velocity : fromDisplay(x, 'pressure', app.system) / app.conv.pressure);
  const old = app.settings.sweep;
  let from = back(num('sw-from')), to = back(num('sw-to'));
  if (kind !== old.kind) {
    // switching kind: carry the range over at the current density / velocity
    const rho = old.density, v = old.velocity;
    if (isV) { from = Math.sqrt(2 * Math.max(old.from, 0) / rho) || 0.02 * Math.sqrt(2 * old.to / rho); to = Math.sqrt(2 * old.to / rho); } else { from = 0.5 * rho * old.from * old.from; to = 0.5 * rho * old.to * old.to; }
    void v;
  }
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
  app.pk = null;
  app.table = new Map();
  app.fitDirty = true;
  update();
  scheduleTable(METHODS.map((m) => m[0]));
}

// ---------- wiring ----------
function wire() {
  app.strips = new Strips($('strips'), {
    onWindow: (i, lo, hi) => { app.pending.set(i, [lo, hi]); schedule(); },
    onZeroC0: (i, on) => {
      try { app.session.setZeroC0(i, on); app.settings = app.session.settings(); } catch (e) { showError(describe(e)); return; }
      app.fitDirty = true; schedule(); scheduleTable(['nonpade-real']);
    },
    onReset: (i) => { const w = app.settings.auto[i]; app.strips.rows[i].lo = w[0]; app.strips.rows[i].hi = w[1]; app.strips.sync(i); app.pending.set(i, w); schedule(); },
  });
  const setAll = (ws) => {
    try { app.session.setWindows(new Float64Array(ws.flat())); } catch (e) { showError(describe(e)); return; }
    app.strips.setWindows(ws);
    app.fitDirty = true;
    schedule();
    scheduleTable(['nonpade-real']);
  };
  $('w-auto').addEventListener('click', () => setAll(app.settings.auto));
  $('w-full').addEventListener('click', () => { const k = currentBlock().k; setAll(app.settings.windows.map(() => [k[0], k[k.length - 1]])); });
  $('w-log').addEventListener('change', () => app.strips.setLog($('w-log').checked));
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
  makePlots();
  wire();
  await init({ module_or_path: new URL('../pkg/flutterlab_bg.wasm', import.meta.url) });
  $('version').textContent = version();
  const res = await fetch('data/samples.json');
  const manifest = await res.json();
  const sel = $('sample');
  const blank = document.createElement('option');
  blank.value = ''; blank.textContent = '(your file)'; blank.disabled = true;
  sel.append(blank, ...manifest.samples.map((s) => { const o = document.createElement('option'); o.value = s.file; o.textContent = s.title; return o; }));
  const wanted = new URLSearchParams(location.search).get('sample');
  await loadSample(manifest.samples.some((s) => s.file === wanted) ? wanted : manifest.default);
  document.body.dataset.ready = 'true';
  if ('serviceWorker' in navigator && location.protocol !== 'file:') navigator.serviceWorker.register('sw.js').catch(() => {});
}

window.flutterlab = app; app.debug = { drawPlots: () => drawPlots(), renderSummary: () => renderSummary(), renderTable: () => renderTable(), drawFit: () => drawFit(), plots: () => plots }; // for the benchmark script and for curious users (the console)
main().catch((e) => showError(describe(e)));
