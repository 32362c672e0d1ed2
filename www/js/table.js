// The method comparison table. Its rows are computed in the table's worker (client.js Table),
// one at a time with progress, and cancelled by a new drag; the live row is the live result.
// A data set may bring rows of another one (store.refRows: the deck sample's p-k on the
// OUTPUT4 sample, MSC's own QHH), drawn as the method rows are.
import { store, renderer, invalidate } from './store.js';
import { fmt, pct } from './units.js';
import { velSI, presSI, vText, qText, isQ, TWO_PI } from './quantities.js';

// The rows come from the methods' registry in Rust (store.info.methods: {key, label, family,
// windows, closed_loop}), one entry per method.
const methodRows = () => (store.info && store.info.methods) || [];
const rowOf = (key) => methodRows().find((r) => r.key === key.split('@')[0]);

export const liveKey = () => (store.closed ? 'nonpade@cl' : 'nonpade');
export const refKey = () => (store.closed ? 'pk@cl' : 'pk');
export function tableKeys() {
  const keys = [];
  for (const r of methodRows()) { keys.push(r.key); if (store.closed && r.closed_loop) keys.push(`${r.key}@cl`); }
  // rows of another data set at this one's sweep (`sample:FILE:METHOD`, store.refRows: the deck
  // sample's reference, p-k on the OUTPUT4 sample), after the methods
  for (const r of store.refRows || []) keys.push(r.key);
  return keys;
}
export const rationalKeys = () => tableKeys().filter((m) => (rowOf(m) || {}).family === 'rational');
/** The rows that depend on the windows (a drag makes them stale), but the live one. */
export const windowKeys = () => tableKeys().filter((m) => (rowOf(m) || {}).windows && m !== liveKey());

export function makeTable($, tableClient) {
  /** Ask for rows at the live state; the live row is the live result. */
  const request = (keys) => {
    const want = keys.filter((k) => k !== liveKey());
    for (const k of want) store.table.delete(k);
    store.tableVersion = (store.tableVersion || 0) + 1;
    invalidate('table');
    tableClient.run(want, store.view.state);
  };
  renderer('table', () => render($), $('compare'));
  return { request };
}

let lastVersion = -1;
let lastKeys = '';
let lastLive = null;

function render($) {
  const body = $('method-table').querySelector('tbody');
  const had = store.table.get(liveKey());
  if (store.result && !(had && had.an === store.result && had.ms === store.ms)) store.table.set(liveKey(), { an: store.result, ms: store.ms });
  // (the DOM is touched only where something changed: a drag marks the table at every move,
  // and a layout and paint of it would run beside the worker's computation)
  const status = $('table-status');
  if (status.textContent !== store.tableStatus) status.textContent = store.tableStatus;
  const keys = tableKeys().join() + store.system;
  const live = store.table.get(liveKey());
  if (keys === lastKeys && store.tableVersion === lastVersion) {
    if (live === lastLive) return;
    // only the live row changed (a drag): that row alone is rebuilt
    const tr = body.querySelector(`tr[data-method="${liveKey()}"]`);
    if (tr) { lastLive = live; tr.replaceWith(row(liveKey())); return; }
  }
  lastKeys = keys;
  lastVersion = store.tableVersion;
  lastLive = live;
  body.replaceChildren(...tableKeys().map(row));
}

function row(m) {
  const refRow = store.table.get(refKey());
  const ref = refRow && refRow.an && refRow.an.flutter_point;
  const key = isQ() ? 'dynamic_pressure' : 'velocity';
  const labels = Object.fromEntries([...methodRows().map((r) => [r.key, r.label]), ...(store.refRows || []).map((r) => [r.key, r.label])]);
  const [name, cl] = m.split('@');
  const label = `${labels[name]}${cl ? ' — closed loop' : store.closed ? ' — open loop' : ''}`;
  const tr = document.createElement('tr');
  tr.dataset.method = m;
  if (m === refKey()) tr.className = 'ref';
  if (m === liveKey()) tr.className = 'live';
  if (m.startsWith('sample:')) tr.className = 'other';
  const r = store.table.get(m);
  const range = r && r.an && r.an.pade_range;
  const states = r && r.an && r.an.method.startsWith('ms:') ? ` N = ${r.an.method.slice(3)}` : '';
  const cells = [range ? `${label}${states}, k ${fmt(range[0], 3)} to ${fmt(range[1], 3)}` : label];
  if (!r) cells.push('…', '', '', '', '', '', '');
  else if (r.error) cells.push({ err: r.error });
  else {
    const f = r.an.flutter_point;
    if (f) cells.push(vText(velSI(f.velocity)), qText(presSI(f.dynamic_pressure)), fmt(f.frequency, 6), fmt(f.frequency / TWO_PI, 6), m === refKey() ? '—' : ref ? pct(f[key], ref[key]) : '…');
    else cells.push('no flutter', '', '', '', '');
    cells.push(String(r.an.order), Number.isFinite(r.ms) ? r.ms.toFixed(1) : '');
  }
  for (const c of cells) {
    const td = document.createElement('td');
    if (c && c.err) { td.colSpan = 7; td.className = 'err'; td.textContent = c.err; } else td.textContent = c;
    tr.append(td);
  }
  if (r && Number.isFinite(r.ms)) tr.dataset.ms = String(r.ms);
  if (r && r.an) {
    const f = r.an.flutter_point;
    tr.dataset.velocity = f ? String(velSI(f.velocity)) : '';
    tr.dataset.frequency = f ? String(f.frequency) : '';
    tr.dataset.order = String(r.an.order);
    if (range) tr.dataset.padeRange = range.join(',');
  }
  return tr;
}
