// The sweep form: kind, range, points, density or velocity, Mach, the table's interpolation. It shows the view's sweep in
// display units and sends a sweep intent; changing the kind lets Rust carry the range over.
import { store } from './store.js';
import { display, fromDisplay } from './units.js';
import { velSI, presSI, densSI } from './quantities.js';
import { showError } from './errors.js';

export function fillSweepForm($) {
  const s = store.view.state.sweep;
  $('sw-kind').value = s.kind;
  const isV = s.kind === 'velocity';
  const conv = (x) => (isV ? display(velSI(x), 'velocity', store.system)[0] : display(presSI(x), 'pressure', store.system)[0]);
  $('sw-from').value = +conv(s.from).toPrecision(8);
  $('sw-to').value = +conv(s.to).toPrecision(8);
  $('sw-unit').textContent = isV ? display(1, 'velocity', store.system)[1] : display(1, 'pressure', store.system)[1];
  $('sw-points').value = s.points;
  $('sw-density').value = +display(densSI(s.density), 'density', store.system)[0].toPrecision(8);
  $('sw-density-u').textContent = display(1, 'density', store.system)[1];
  $('sw-velocity').value = +display(velSI(s.velocity), 'velocity', store.system)[0].toPrecision(8);
  $('sw-velocity-u').textContent = display(1, 'velocity', store.system)[1];
  $('sw-density-l').hidden = !isV;
  $('sw-velocity-l').hidden = isV;
  const h = s.altitude;
  $('sw-altitude').value = h == null ? '' : +(h * altitudeFactor(store.info.units, store.system)).toPrecision(8);
  $('sw-altitude-u').textContent = store.system === 'US' ? 'ft' : 'm';
  $('sw-altitude-l').hidden = !isV;
  $('sw-density').disabled = h != null;
  // the data's Mach numbers offered; one between them interpolates their tables (in Rust)
  $('sw-mach-list').replaceChildren(...store.info.blocks.map((b) => { const o = document.createElement('option'); o.value = String(b.mach); return o; }));
  $('sw-mach').value = String(store.view.state.mach);
  $('sw-spline').value = store.view.state.spline;
  // the structural damping in its text form, Rust's
  $('sw-damping').value = store.view.state.damping_text || '';
  $('sw-kdamp').value = store.view.state.damping && store.view.state.damping.kdamp === -1 ? '-1' : '1';
}

const FT = 0.3048;
/** Display altitude units per data altitude unit (m for SI data, ft for US; display m or ft). */
function altitudeFactor(dataUnits, system) {
  const metresPerData = dataUnits === 'US' ? FT : 1;
  return metresPerData / (system === 'US' ? FT : 1);
}

/** The interpolation's name beside the p-k card's title ('' for the default natural cubic). */
export function splineNote(spline) {
  return { linear: ' (linear interpolation)', nastran: ' (NASTRAN-95 PK spline)' }[spline] || '';
}

/** The sweep intent of the form, or null (with the error shown) when a field is not a number. */
export function sweepIntent($) {
  const kind = $('sw-kind').value;
  const isV = kind === 'velocity';
  const num = (id) => parseFloat($(id).value);
  const fields = [['sw-from', 'from'], ['sw-to', 'to'], ['sw-points', 'points'], [isV ? 'sw-density' : 'sw-velocity', isV ? 'density' : 'velocity']];
  const bad = fields.find(([id]) => !Number.isFinite(num(id)));
  if (bad) { showError(`sweep: “${bad[1]}” is not a number`); return null; }
  const alt = $('sw-altitude').value.trim();
  if (isV && alt !== '' && !Number.isFinite(parseFloat(alt))) { showError('sweep: “altitude” is not a number'); return null; }
  if (!Number.isFinite(num('sw-mach'))) { showError('sweep: “Mach” is not a number'); return null; }
  const c = store.info.to_si;
  const back = (x) => (isV ? fromDisplay(x, 'velocity', store.system) / c.velocity : fromDisplay(x, 'pressure', store.system) / c.pressure);
  const sweep = {
    kind,
    from: back(num('sw-from')),
    to: back(num('sw-to')),
    points: parseInt($('sw-points').value, 10),
    density: fromDisplay(num('sw-density'), 'density', store.system) / c.density,
    velocity: fromDisplay(num('sw-velocity'), 'velocity', store.system) / c.velocity,
    // (the density then comes from the standard atmosphere, in Rust)
    altitude: isV && alt !== '' ? parseFloat(alt) / altitudeFactor(store.info.units, store.system) : null,
  };
  // switching kind: the range is carried over by the core, as `--sweep` does
  return { type: 'sweep', sweep, mach: parseFloat($('sw-mach').value), carry: kind !== store.view.state.sweep.kind, spline: $('sw-spline').value, damping: $('sw-damping').value, kdamp: parseInt($('sw-kdamp').value, 10) };
}
