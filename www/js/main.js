// The page: the numbers are computed in two module workers (client.js: the live one answers
// every intent with the new analysis; the table's computes the comparison rows and is
// cancelled by a drag). This file wires the controls to intents and the results to the store;
// everything is drawn in the store's one redraw per animation frame.
import { store, invalidate, slowest, note, setWaiting } from './store.js';
import { Rpc, Live, Table } from './client.js';
import { Strips } from './strips.js';
import { useSystems } from './units.js';
import { showError } from './errors.js';
import { makePlots, pin } from './plots.js';
import { wireExports } from './exports.js';
import { FitEntry } from './fit-entry.js';
import { makeSummary } from './summary.js';
import { makeTable, tableKeys, rationalKeys, windowKeys, refKey, liveKey } from './table.js';
import { fetchSample, sampleSource, isDeckAlone, sourceOfFiles, forWorker } from './loading.js';
import { fillSweepForm, sweepIntent } from './sweep-form.js';
import { makeControlPanel } from './control-panel.js';
import { makeLink, readLink, SHARE_DATA_LIMIT } from './share.js';
import { makeLab } from './lab.js';
import { makeWingLab } from './wing-lab.js';
import { makeEnvelope } from './envelope.js';
import { makeViewPanel } from './view-panel.js';
import { makeMap } from './sensitivity-map.js';
import { Settle } from './settle.js';
import { makeOp4Form } from './op4-form.js';
import { modeLabel } from './quantities.js';

const $ = (id) => document.getElementById(id);
const rpc = new Rpc(false, { adopt: true });
// the wing lab's second worker (started when the lab makes its first wing)
const wingHelper = new Rpc(true);
// the format's file limit, from the worker's first answer
let helloP = null;
let strips, padeStrip, tableApi, control, lab, wingLab, map, fit, op4Form, viewPanel, envelope;
// the rows that follow the windows' sensitivity: the four numbers a row, and the map's lines
const sensKeys = () => ['sensitivity', ...map.keys()];
let tableTok = 0;
// the table's starts scheduled for a data set and not yet made
let tableStarts = 0;
// the sample list (data/samples.json), once it arrived
let manifest = null;
const entryOf = (file) => (manifest ? manifest.samples.find((s) => s.file === file) : null);
// the opens, numbered (only the latest one's end touches the loading line), and the deck
// being computed in the live worker (its job number; 0: none)
let openSeq = 0;
let deckJobs = 0;
let deckJob = 0;
let deckName = '';
// whether the deck's job is still in its first step (the deck read, its modes, the lattice: one
// call that a cancel cannot stop between pairs)
let deckFirstStep = false;

const table = new Table(
  (key, row) => {
    if (key === 'sensitivity') { store.sensitivity = row.an || null; strips.setSensitivity(row.an ? row.an.rows : null, row.an ? '' : row.error); return; }
    if (key.startsWith('map:')) { map.setLine(key, row.an, row.error); return; }
    store.table.set(key, row);
    store.tableVersion = (store.tableVersion || 0) + 1;
    if (key === refKey()) { store.pk = row.an || null; invalidate('summary', 'plots'); }
    invalidate('table');
  },
  (text) => { store.tableStatus = text; $('table-cancel').hidden = !text; invalidate('table'); },
);

// the rows that an intent makes stale follow once the input rests (settle.js)
const settler = new Settle({
  held: () => strips.dragging || padeStrip.dragging,
  rows: (waiting, sens) => [...tableKeys().filter((k) => waiting.has(k)), ...(sens ? sensKeys() : [])],
  request: (rows) => tableApi.request(rows),
  staleSensitivity: () => strips.setSensitivity(null),
});
const live = new Live(rpc, onResult, onRefused, (kinds) => fit.want(kinds));
window.flutterlab = store; // for tests and the console: the store (info, view, result)
// (for the benchmark: intents applied in the live worker without the page, their times)
store.replay = (intents, gap = 0) => rpc.call('replay', intents, gap);
store.ahead = (on, maxMs) => rpc.call('ahead', on, maxMs);
store.slowest = slowest;
// (the result, by store.seq, whose drag's next step the live worker has computed ahead)
store.computedAhead = 0;
rpc.onNote = (n) => {
  if (n.note === 'ahead') store.computedAhead = store.seq;
  // a deck's import in the live worker: its progress in the loading line
  if (n.note === 'progress' && n.job === deckJob) {
    $('load-text').textContent = `${deckName}: ${n.text}`;
    deckFirstStep = !(n.total > 0);
  }
};
// (no row of the table is computing, queued, waiting for the input to rest or for its start)
store.tableIdle = () => !table.running && !settler.waiting && tableStarts === 0;

function busy() { document.body.dataset.live = live.idle ? 'idle' : 'busy'; }
setWaiting(() => !live.idle);

/** Send an intent to the live worker; `kind` says what follows its result. */
function send(intent, kind, moving = false) {
  if (kind === 'window' || kind === 'gain') settler.add(table.cancel());
  live.send(intent, kind, moving);
  busy();
}

function onResult(res, ms, kinds) {
  const t0 = performance.now();
  handle(res, ms, kinds);
  note('result', performance.now() - t0);
}

function handle(res, ms, kinds) {
  store.seq++;
  store.receivedAt = performance.now();
  store.view = res.view;
  if (res.analysis) { store.result = res.analysis; store.error = ''; } else store.error = res.error;
  store.ms = ms;
  store.workerMs = res.worker_ms;
  store.aheadMs = res.ahead_ms;
  store.stats = res.stats;
  showError(store.error);
  const has = (...k) => k.some((x) => kinds.has(x));
  if (has('sweep')) { buildStrips(); fillSweepForm($); if (envelope) envelope.units(); }
  if (live.idle) strips.setWindows(store.view.state.windows);
  strips.drawHeld();
  strips.setCounts(store.view.window_points, store.info.min_window_points);
  if (has('sweep', 'loop', 'gain', 'gain-set', 'pade')) buildPadeStrip();
  // (every row is stale: a row still being computed at the old state is ended, not shown)
  if (has('sweep', 'loop')) { table.cancel(); store.pk = null; store.table = new Map(); store.tableVersion++; settler.clear(); strips.setSensitivity(null); tableApi.request([...tableKeys(), ...sensKeys()]); }
  if (has('gain', 'gain-set')) {
    store.pk = store.closed ? null : store.pk;
    for (const k of [...store.table.keys()]) if (k.endsWith('@cl') && k !== liveKey()) store.table.delete(k);
    store.tableVersion++;
    settler.settle(tableKeys().filter((k) => k.endsWith('@cl')), 200);
  }
  if (has('window', 'rule', 'zero')) settler.settle(windowKeys(), 150);
  if (has('pade')) settler.settle(rationalKeys(), 150, false);
  // the fit plot's curves came with the result (the entry shown when the batch was sent: a
  // newer entry asks again)
  fit.received(res);
  invalidate('summary', 'plots', 'table', 'view3d');
  shareSoon();
  busy();
}

// The share link follows the view: it is made once the input rests (it deflates the state),
// and only for the latest view. Every change a link carries calls shareSoon, which numbers the
// view (store.shareSeq); a making that is overtaken by a newer view writes nothing (the newer
// view's own making follows). body[data-share] is the number of the view the link shows.
let shareTimer = 0;
function shareSoon() {
  const seq = ++store.shareSeq;
  clearTimeout(shareTimer);
  shareTimer = setTimeout(() => makeShareLink(seq), 300);
}

async function makeShareLink(seq) {
  const latest = () => seq === store.shareSeq;
  if (!store.view) return;
  // a user's data set travels in share links as the flutter-aero/1 text the core writes
  if (!store.sample && !store.wingParams && store.dataPacked === undefined && store.source) {
    const packed = await rpc.call('packed', SHARE_DATA_LIMIT);
    if (!latest()) return;
    store.dataPacked = packed;
  }
  const l = await makeLink({ state: store.view.state, units: store.system, sample: store.sample || null, packed: store.dataPacked, name: store.source && (store.source.name || store.source.bdf || store.source.op4), lab: store.labParams, wing: store.wingParams });
  if (!latest()) return;
  $('share-link').href = l.href;
  $('share-note').textContent = l.embedded ? '' : `your data set is over ${SHARE_DATA_LIMIT / 1024} KB deflated: the link names ${l.name}, which the reader opens to see this view`;
  document.body.dataset.share = String(seq);
}

function onRefused(message, kinds) {
  showError(message);
  if (kinds.has('loop')) control.reopen();
  if (kinds.has('pade')) buildPadeStrip();
  // a window the core refused (too few tabular k): the strip shows it red, the row keeps its
  // last valid fit
  strips.drawHeld();
  if (store.view) strips.setCounts(store.view.window_points, store.info.min_window_points, true);
  // an entry chosen while the refused intent was in flight
  fit.received(null);
  busy();
}

function buildStrips() {
  const v = store.view;
  strips.build(store.info.modes.slice(0, store.info.n).map((m, i) => ({ ...m, label: modeLabel(i) })), v.k, v.state.windows, v.state.zero_c0);
  strips.setLog(store.log);
}

function buildPadeStrip() {
  const v = store.view;
  $('pade-exact').checked = v.state.pade_exact;
  if (!v.pade_range) { padeStrip.root.replaceChildren(); return; }
  padeStrip.build([{ name: v.pade_range_auto ? 'default rule' : 'your range', index: false }], v.k, [v.pade_range], []);
  padeStrip.setCounts([v.pade_range_points], 0);
  padeStrip.setLog(store.log);
}

/** Open a source in the live worker; on success everything follows it, on error what was open
 *  stays. `sample` is the sample's file name (or '' for the user's own). Resolves to whether it
 *  opened. */
async function open(source, sample, posted = null) {
  const mine = ++openSeq;
  // a deck still being computed is dropped: the latest open wins
  cancelDeck();
  // the status (with its cancel button) shows only for an open that takes a while: shown at
  // once it would move the page under the pointer at every lab change
  const status = setTimeout(() => { if (mine === openSeq) $('load-status').hidden = false; }, 250);
  const name = source.name || source.bdf || source.op4;
  $('load-text').textContent = `opening ${name}…`;
  document.body.dataset.live = 'busy';
  try {
    // (an open posted earlier, {res, at}, counts from when it was posted)
    const t0 = performance.now();
    let res;
    let at = t0;
    if (posted) ({ res, at } = await posted);
    else if (isDeckAlone(source)) {
      // a deck alone: its modes and Q(k) computed in the live worker, step by step with
      // progress (worker.js openDeck); once open it is its data set's text, which the table's
      // worker and a restart open as any JSON file
      const job = ++deckJobs;
      deckJob = job;
      deckFirstStep = true;
      deckName = name;
      try {
        res = await rpc.call('openDeck', forWorker(source), job);
      } finally {
        if (deckJob === job) deckJob = 0;
      }
      source = { kind: 'json', text: res.json, name, deck: res.deck };
      delete res.json;
    } else if (source.kind === 'wing' && store.wingK) {
      // the wing lab's wing: its pairs computed by the live worker and the wing helper at once
      // (worker.js openWing, wingHalf), alternate pairs each (the cost grows with k)
      if (!wingHelper.started) wingHelper.start();
      const pairs = store.wingK.map((_, i) => i);
      const mine = pairs.filter((i) => i % 2 === 0), theirs = pairs.filter((i) => i % 2 === 1);
      const ch = new MessageChannel();
      wingHelper.callTransfer([ch.port1], 'wingHalf', source.params, theirs, ch.port1).catch(() => {});
      res = await rpc.callTransfer([ch.port2], 'openWing', source.params, mine, theirs, ch.port2);
    } else res = await rpc.call('open', forWorker(source));
    // (what a deck's import computed: {boxes, modes, pairs, compute_ms})
    store.deck = res.deck || null;
    // the rows of another data set beside this one's in the table (a deck sample's reference)
    const entry = sample ? entryOf(sample) : null;
    store.refRows = entry && entry.reference ? [{ key: `sample:${entry.reference}:pk`, label: `p-k on ${(entryOf(entry.reference) || { title: entry.reference }).title}` }] : [];
    adopt(res, source);
    store.ms = performance.now() - at;
    store.workerMs = NaN;
    store.aheadMs = NaN;
    store.openMs = res.worker_ms;
    store.sample = sample;
    $('sample').value = sample;
    showError('');
    op4Form.hide();
    return true;
  } catch (e) {
    if (mine !== openSeq) return false;
    if (e.message !== 'cancelled') showError(e.message);
    $('sample').value = store.info ? store.sample || '' : '';
    return false;
  } finally {
    clearTimeout(status);
    if (mine === openSeq) $('load-status').hidden = true;
    busy();
  }
}

/** Stop the deck being computed in the live worker, if any (the data set open stays). */
function cancelDeck() {
  if (!deckJob) return false;
  rpc.call('cancelDeck', deckJob).catch(() => {});
  deckJob = 0;
  return true;
}

function adopt(res, source) {
  store.seq++;
  store.receivedAt = performance.now();
  store.info = res.info;
  store.view = res.view;
  store.result = res.analysis;
  store.stats = res.stats;
  store.ms = NaN;
  store.error = '';
  store.source = source;
  // (its text for share links is asked for when a link is made)
  store.dataPacked = undefined;
  // the lab's parameters hold while its own data set is open
  if (!(source.name === 'typical-section (lab)')) store.labParams = null;
  if (!(source.name === 'wing (lab)')) store.wingParams = null;
  store.pk = null;
  store.table = new Map();
  store.tableVersion = (store.tableVersion || 0) + 1;
  store.closed = false;
  store.gain = NaN;
  store.ctlOriginal = res.view.state.control;
  settler.clear();
  useSystems(store.info.display);
  control.fill();
  $('dataset-name').textContent = store.info.name || '(unnamed)';
  // the description's first sentence; the rest (provenance, license) opens on request
  const desc = store.info.description || '';
  const cut = desc.search(/[.!?](\s|$)/);
  const first = cut >= 0 ? desc.slice(0, cut + 1) : desc;
  $('dataset-desc').textContent = first;
  $('dataset-rest').textContent = desc.slice(first.length).trim();
  $('dataset-more').hidden = !$('dataset-rest').textContent;
  $('dataset-more').open = false;
  fillSweepForm($);
  buildStrips();
  strips.setCounts(store.view.window_points, store.info.min_window_points);
  buildPadeStrip();
  fit.fill();
  fit.draw();
  strips.setSensitivity(null);
  const f = store.result && store.result.flutter_point;
  map.reset(store.info.modes.slice(0, store.info.n).map((m, i) => ({ ...m, label: modeLabel(i) })), store.info.min_window_points, f ? f.mode : 0);
  // the table's worker follows: while the lab's inputs move it waits until they rest, so the
  // live worker has the machine;
  // otherwise it starts once the next frame has drawn this result (it shares two cores with the
  // live worker and the page's thread); a later data set replaces a start not yet made
  const tok = ++tableTok;
  tableStarts++;
  const startTable = () => { tableStarts--; if (tok === tableTok) { table.open(source); tableApi.request([...tableKeys(), ...sensKeys()]); } };
  table.halt();
  if (source.kind === 'lab' || source.kind === 'wing') setTimeout(startTable, 200); else requestAnimationFrame(() => setTimeout(startTable, 0));
  viewPanel.opened();
  invalidate('summary', 'plots', 'table', 'view3d');
  shareSoon();
}

function wire() {
  padeStrip = new Strips($('pade-strip'), {
    onWindow: (_, lo, hi) => send({ type: 'pade-range', range: [lo, hi] }, 'pade'),
    onZeroC0: () => {},
    onReset: () => send({ type: 'pade-range', range: null }, 'pade'),
    onRelease: () => settler.released(),
  }, { prefix: 'pade-range', zeroC0: false, label: () => 'the Padé and minimum-state fit range' });
  strips = new Strips($('strips'), {
    // (a drag's or an arrow key's move may go on: the worker computes the next one ahead)
    onWindow: (i, lo, hi, moving) => send({ type: 'window', row: i, kmin: lo, kmax: hi }, 'window', moving),
    onZeroC0: (i, on) => send({ type: 'zero-c0', col: i, on }, 'zero'),
    onReset: (i) => send({ type: 'reset', row: i }, 'window'),
    onRelease: () => settler.released(),
  });
  for (const rule of ['auto', 'seed', 'full']) $(`w-${rule}`).addEventListener('click', () => send({ type: 'rule', rule }, 'rule'));
  $('pade-exact').addEventListener('change', () => send({ type: 'pade-exact', on: $('pade-exact').checked }, 'pade'));
  $('w-log').addEventListener('change', () => { store.log = $('w-log').checked; strips.setLog(store.log); padeStrip.setLog(store.log); });
  control = makeControlPanel($, send);
  $('sweep-form').addEventListener('submit', (ev) => { ev.preventDefault(); const i = sweepIntent($); if (i) send(i, 'sweep'); });
  $('sw-kind').addEventListener('change', () => { $('sw-density-l').hidden = $('sw-kind').value !== 'velocity'; $('sw-altitude-l').hidden = $('sw-kind').value !== 'velocity'; $('sw-velocity-l').hidden = $('sw-kind').value === 'velocity'; });
  // an altitude gives the density (the standard atmosphere's, in Rust): the density field waits
  $('sw-altitude').addEventListener('input', () => { $('sw-density').disabled = $('sw-altitude').value.trim() !== ''; });
  $('units').addEventListener('change', () => { store.system = $('units').value; fillSweepForm($); if (envelope) envelope.units(); invalidate('summary', 'table', 'units'); });
  fit = new FitEntry($, rpc, () => live.idle);
  $('sample').addEventListener('change', async () => {
    const f = $('sample').value;
    if (!f) return;
    try { await open(await sampleSource(entryOf(f) || { file: f }), f); } catch (e) { showError(e.message); }
  });
  // a Nastran set without what a deck gives (no deck, or one without AERO or MKAERO cards)
  // opens through the form of those values (op4-form.js)
  op4Form = makeOp4Form($, (source) => open(source, ''));
  viewPanel = makeViewPanel($, rpc);
  const files = async (list) => {
    op4Form.hide();
    try {
      const source = await sourceOfFiles(list, (await helloP).maxFileBytes);
      if (source.kind === 'nastran') {
        const needs = await rpc.call('needs', forWorker(source));
        if (needs.required) { showError(''); op4Form.show(source, needs); return; }
      }
      await open(source, '');
    } catch (e) { showError(e.message); }
  };
  $('file').addEventListener('change', async () => { const f = $('file').files; if (f && f.length) await files(f); $('file').value = ''; });
  document.addEventListener('dragover', (e) => { e.preventDefault(); document.body.classList.add('dragging'); });
  document.addEventListener('dragleave', (e) => { if (e.target === document.documentElement || e.target === document.body) document.body.classList.remove('dragging'); });
  document.addEventListener('drop', (e) => {
    e.preventDefault();
    document.body.classList.remove('dragging');
    if (e.dataTransfer && e.dataTransfer.files.length) files(e.dataTransfer.files);
  });
  // a load that takes long can be stopped: a deck being computed stops before its next step;
  // otherwise the worker is ended and what was open comes back
  $('load-cancel').addEventListener('click', () => {
    // a deck between its pairs stops before the next; in its first step (the modes of a large
    // structure can take seconds) the worker is ended as for any other load
    const first = deckJob && deckFirstStep;
    if (cancelDeck() && !first) return;
    rpc.restart();
    if (store.source) rpc.call('open', forWorker(store.source)).then((res) => { adopt(res, store.source); }).catch((e) => showError(e.message));
  });
  $('table-cancel').addEventListener('click', () => { table.cancel(); settler.clear(); });
  wireExports($, rpc);
  $('share-copy').addEventListener('click', async () => {
    try { await navigator.clipboard.writeText($('share-link').href); $('share-note').textContent = 'copied'; } catch { $('share-note').textContent = 'select the link and copy it (the browser refused the clipboard)'; }
  });
  $('units').addEventListener('change', shareSoon);
  $('pin').addEventListener('click', () => { pin(false); invalidate('plots'); });
  $('unpin').addEventListener('click', () => { pin(true); invalidate('plots'); });
  // the lab's controls are made once the worker gives the generator's defaults
  lab = makeLab($, rpc, (params) => open({ kind: 'lab', params, name: 'typical-section (lab)' }, ''), (p) => { store.labParams = p; shareSoon(); });
  wingLab = makeWingLab($, rpc, (params) => open({ kind: 'wing', params, name: 'wing (lab)' }, ''), (p) => { store.wingParams = p; shareSoon(); });
  map = makeMap($, { onUse: (row, kmin, kmax) => send({ type: 'window', row, kmin, kmax }, 'window') });
  $('sensitivity-map-row').addEventListener('change', () => { tableApi.request(map.keys()); });
  makePlots($);
  makeSummary($, strips);
  tableApi = makeTable($, table);
  envelope = makeEnvelope($, table.rpc);
}

async function main() {
  performance.mark('flutterlab-start');
  document.body.dataset.live = 'busy';
  // the page compiles the wasm module while the live worker starts and the sample list and the
  // opening sample arrive
  helloP = rpc.call('hello');
  const manifestP = fetch('data/samples.json').then((r) => r.json());
  const wanted = new URLSearchParams(location.search).get('sample');
  const firstP = manifestP.then((m) => (m.samples.some((s) => s.file === wanted) ? wanted : m.default));
  // (a deck sample is computed, not fetched as a data set: no early open)
  const firstDeckP = Promise.all([manifestP, firstP]).then(([m, f]) => !!m.samples.find((s) => s.file === f).deck);
  // boot.js has usually fetched the opening sample and posted its open already, before this
  // module arrived
  const early = globalThis.flutterlabBoot ? globalThis.flutterlabBoot.takeOpen() : null;
  const textP = Promise.all([firstP, firstDeckP]).then(([name, deck]) => (early && name === early.name ? early.text : deck ? null : fetchSample(name)));
  textP.catch(() => {});
  // without a share link the opening sample goes to the worker as soon as it arrives (the worker
  // answers in order: after its boot and the first calls, before anything the page asks later)
  const firstOpen = location.hash.length > 1 ? null : Promise.all([textP, firstP, firstDeckP]).then(([text, name, deck]) => {
    if (early && name === early.name) return early.open;
    if (deck) return null;
    const at = performance.now();
    return rpc.call('open', { kind: 'json', text, name }).then((res) => ({ res, at }));
  });
  if (firstOpen) firstOpen.catch(() => {});
  wire();
  const [hello] = await Promise.all([helloP, manifestP]);
  manifest = await manifestP;
  $('version').textContent = hello.version;
  const sel = $('sample');
  const blank = document.createElement('option');
  blank.value = ''; blank.textContent = '(your file)'; blank.disabled = true;
  sel.append(blank, ...manifest.samples.map((s) => { const o = document.createElement('option'); o.value = s.file; o.textContent = s.title; return o; }));
  // a share link opens its own view; a damaged one says so and the default opens
  const link = await readLink(location.hash).catch((e) => { showError(e.message); return null; });
  const first = link && link.sample && manifest.samples.some((x) => x.file === link.sample) ? link.sample : await firstP;
  try {
    if (link && link.data) await open({ kind: 'json', text: link.data, name: link.name }, '');
    else if (link && link.wing) { await wingLab; await open({ kind: 'wing', params: link.wing, name: 'wing (lab)' }, ''); }
    else if (entryOf(first).deck) await open(await sampleSource(entryOf(first)), first);
    else if (firstOpen) await open({ kind: 'json', text: await textP, name: first }, first, firstOpen);
    else await open({ kind: 'json', text: first === (await firstP) ? await textP : await fetchSample(first), name: first }, first);
  } catch (e) { showError(e.message); }
  if (link && link.lab) { store.labParams = link.lab; (await lab).setParams(link.lab); }
  if (link && link.wing) { store.wingParams = link.wing; (await wingLab).setParams(link.wing); }
  if (link && (link.sample || link.data || link.wing)) {
    store.system = link.units;
    $('units').value = link.units;
    store.closed = !!link.state.closed_loop;
    store.gain = link.state.gain ?? NaN;
    $('loop').checked = store.closed;
    send({ type: 'state', state: link.state }, 'sweep');
    await new Promise((r) => { const poll = () => (live.idle ? r() : setTimeout(poll, 5)); poll(); });
    fillSweepForm($);
    invalidate('summary', 'table', 'units');
  } else if (link) showError(`this link's view is of ${link.name}: open that file, then the link again`);
  // the time from navigation to the first flutter point on screen (the load benchmark reads it)
  await new Promise((r) => requestAnimationFrame(() => r()));
  document.body.dataset.readyMs = String(performance.now());
  document.body.dataset.ready = 'true';
  if ('serviceWorker' in navigator && location.protocol !== 'file:') navigator.serviceWorker.register('sw.js').catch(() => {});
}

// What shows results below the strips is laid out from the frame after the one that drew the
// first point (style.css, .with-result; main ends right after it), and when that was (the
// benchmark prints it beside the first point); at once when the page could not start.
function reveal() {
  requestAnimationFrame(() => {
    document.body.dataset.shown = '';
    requestAnimationFrame(() => { document.body.dataset.shownMs = String(performance.now()); });
  });
}

main().catch((e) => showError(e.message)).finally(reveal);
