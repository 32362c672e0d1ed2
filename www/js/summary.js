// The summary cards: the live flutter point, the p-k reference, the difference, divergence and
// the roots unstable at the start. Every number is Rust's (flutter_point, divergence, the
// warnings); this file only formats them.
import { store, renderer } from './store.js';
import { fmt, pct } from './units.js';
import { velSI, presSI, vText, qText, wText, isQ, modeLabel } from './quantities.js';
import { splineNote } from './sweep-form.js';

let kWarnings = [];
function fillKWarnings($) {
  const list = $('k-outside-list');
  const key = kWarnings.join('\n');
  if (list.dataset.key === key) return;
  list.dataset.key = key;
  list.replaceChildren(...kWarnings.map((t) => { const li = document.createElement('li'); li.textContent = t; return li; }));
}

// Rust's line of one crossing at an extrapolated k (flutter::outside_fit): "the onset|recovery at
// velocity V (root r, mode m) has k = ..., <the range it left>[; not listed as ...]"
const CROSSING = /^the (onset|recovery) at velocity (\S+) \(root \d+,/;
/** Whether the crossings at extrapolated k leave the flutter point `f` as it is: every line is
 *  one crossing, a recovery or an onset above the flutter point's velocity (the flutter point is
 *  the lowest onset; it is not one of them, and none would come before it). Not so without a
 *  flutter point, or with another line (the sweep beyond the table: every root extrapolated). */
function untouched(f, lines) {
  return !!f && lines.every((t) => {
    const m = CROSSING.exec(t);
    return m && (m[1] === 'recovery' || parseFloat(m[2]) > f.velocity * (1 + 1e-5));
  });
}
/** The crossings' plain words when they leave the flutter point alone (from the lines' own facts). */
function calmNote(f, lines) {
  const where = [];
  if (lines.some((t) => t.includes('outside the window'))) where.push('outside its mode\'s fit window');
  if (lines.some((t) => t.includes('outside the fit range'))) where.push('outside the fit\'s k range');
  if (lines.some((t) => /(above|below) the table's/.test(t))) where.push('beyond the table\'s k');
  const aside = lines.every((t) => t.includes('; not listed as'));
  const one = lines.length === 1;
  return `: there a root's damping g passes zero at a k ${where.join(' or ') || 'outside the data'}, where the aerodynamics are only a guess${aside ? `, so the page leaves ${one ? 'it' : 'them'} out` : ''}. `
    + `${one ? 'It is not' : 'None of them is'} the flutter point (k = ${fmt(f.k, 5)}, inside the data): the flutter point is not affected.`;
}

export function makeSummary($, strips) {
  $('k-outside').addEventListener('toggle', () => { if ($('k-outside').open) fillKWarnings($); });
  const setField = (id, text, value) => {
    const el = $(id);
    el.textContent = text;
    el.dataset.value = value === null || value === undefined ? '' : String(value);
  };
  renderer('summary', () => {
    const an = store.result;
    const f = an && an.flutter_point;
    $('order').textContent = an ? `(order ${an.order})` : '';
    if (f) {
      setField('fv', vText(velSI(f.velocity)), velSI(f.velocity));
      setField('fq', qText(presSI(f.dynamic_pressure)), presSI(f.dynamic_pressure));
      setField('fw', wText(f.frequency), f.frequency);
      $('fk').textContent = fmt(f.k, 5);
      $('fm').textContent = `${f.root_label}, there dominated by ${f.mode_label}`;
    } else {
      const none = an ? 'no flutter in the sweep range' : '—';
      setField('fv', none, null); setField('fq', none, null); setField('fw', none, null);
      $('fk').textContent = '—'; $('fm').textContent = '—';
    }
    // at an altitude (the standard atmosphere): the flight Mach number and EAS, Rust's
    const air = an && an.atmosphere;
    $('fa').hidden = $('fa-l').hidden = !air;
    $('fa').textContent = air && f ? `Mach ${fmt(f.flight_mach, 4)}, EAS ${vText(velSI(f.eas))} at ${fmt(air.altitude, 6)} ${air.altitude_unit}` : air ? `${fmt(air.altitude, 6)} ${air.altitude_unit}` : '';
    $('fa').dataset.mach = air && f ? String(f.flight_mach) : '';
    const r = store.pk && store.pk.flutter_point;
    $('pk-spline').textContent = store.view ? splineNote(store.view.state.spline) : '';
    $('rv').textContent = r ? vText(velSI(r.velocity)) : store.pk ? 'no flutter in the sweep range' : 'computing…';
    $('rq').textContent = r ? qText(presSI(r.dynamic_pressure)) : '—';
    $('rw').textContent = r ? wText(r.frequency) : '—';
    const key = isQ() ? 'dynamic_pressure' : 'velocity';
    $('rd').textContent = f && r ? `${pct(f[key], r[key])} in ${key === 'velocity' ? 'V' : 'q'}, ${pct(f.frequency, r.frequency)} in ω` : '—';
    const d = an && an.divergence[0];
    const rd = an && an.root_divergence && an.root_divergence[0];
    const warn = (an && an.divergence_warnings) || [];
    $('divergence').textContent = (d ? `static divergence: ${vText(velSI(d.velocity))}, q ${qText(presSI(d.dynamic_pressure))}` : an ? 'no static divergence in the sweep range' : '')
      + (warn.length && rd ? ` (the fit's real root crosses zero at ${vText(velSI(rd.velocity))})` : '');
    $('divergence').title = warn.join('\n');
    const un = $('unstable');
    const list = an ? an.unstable_at_start || [] : [];
    un.hidden = list.length === 0;
    un.textContent = list.length ? `unstable already at the start of the sweep (${list.map((b) => `root ${b + 1}, from ${modeLabel(an.branches[b].mode)}`).join('; ')}): its flutter lies below the range — lower “from”` : '';
    // the crossings at a k the method's data does not check (Rust's k_warnings: outside the
    // table, or the fit's window or range): a one-line head, the lines themselves only while
    // the list is open (a drag changes them at every frame)
    const kw = $('k-outside');
    const kl = an ? an.k_warnings || [] : [];
    kw.hidden = kl.length === 0;
    const calm = kl.length > 0 && untouched(f, kl);
    const head = !kl.length ? '' : `${kl.length} crossing${kl.length > 1 ? 's' : ''} where the aerodynamics are extrapolated${calm ? calmNote(f, kl) : ' (not checked by the data)'}`;
    if ($('k-outside-head').textContent !== head) $('k-outside-head').textContent = head;
    // an alarm only when the flutter point may be one of them
    kw.classList.toggle('warn-text', !calm);
    kw.classList.toggle('note-text', calm);
    kWarnings = kl;
    if (kw.open) fillKWarnings($);
    strips.setMark(f ? f.k : null);
    const um = $('update-ms');
    if (Number.isFinite(store.ms)) {
      um.textContent = `${store.ms.toFixed(1)} ms`;
      um.dataset.value = String(store.ms);
    }
    const es = store.stats;
    if (es) {
      const ahead = Number.isFinite(store.aheadMs) ? `; computed ahead (the drag's next tabular k, ${store.aheadMs.toFixed(1)} ms while the worker waited for it)` : '';
      um.title = `round trip to the live worker${Number.isFinite(store.workerMs) ? ` (${store.workerMs.toFixed(1)} ms of it in the worker)` : ''}${ahead}; sweep points: ${es.full} solved in full, ${es.continued} continued along the sweep, ${es.from_frame} from the last frame`;
      um.dataset.full = String(es.full);
      um.dataset.ahead = Number.isFinite(store.aheadMs) ? String(store.aheadMs) : '';
      um.dataset.worker = Number.isFinite(store.workerMs) ? String(store.workerMs) : '';
    }
  });
}
