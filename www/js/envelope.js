// The flight envelope: at each altitude of the standard atmosphere the matched point (Rust's
// envelope::matched_point, as `flutterlab envelope` computes it), one altitude a call in the
// table's worker, drawn as it comes: the flutter speed (EAS or TAS) against altitude, the dive
// speed's line (the lower of V_D and M_D a) and the margin's line above it; the readout gives
// each point's matched Mach and what the matching found. Every number is Rust's.
import { store, schedule } from './store.js';
import { Plot } from './plot.js';
import { fmt, display, fromDisplay } from './units.js';
import { velSI } from './quantities.js';

const FT = 0.3048;

export function makeEnvelope($, tableRpc) {
  // display length (m or ft) per data altitude unit (m for SI data, ft for US)
  const altFactor = () => (store.info.units === 'US' ? FT : 1) / (store.system === 'US' ? FT : 1);
  const plot = new Plot($('p-envelope'), { schedule, xlabel: 'flutter speed', ylabel: 'altitude', height: 280,
    readout: (s, i) => (s.notes ? `${s.name}\n${s.notes[i]}` : `${s.name}\n${fmt(s.x[i], 5)} at ${fmt(s.y[i], 5)}`) });
  let running = 0;
  $('env-stop').addEventListener('click', () => { running = 0; });
  const units = () => {
    $('env-alt-u').textContent = store.system === 'US' ? 'ft' : 'm';
    $('env-vd-u').textContent = display(1, 'velocity', store.system)[1];
  };
  const draw = (points, limits) => {
    const tas = $('env-speed').value === 'tas';
    const vu = display(1, 'velocity', store.system)[1];
    const v = (x) => (Number.isFinite(x) ? display(velSI(x), 'velocity', store.system)[0] : NaN);
    const h = (p) => p.altitude * altFactor();
    const speed = (p) => (p.velocity == null ? NaN : v(tas ? p.velocity : p.eas));
    const line = (p, key) => { const x = p[tas ? key : `${key}_eas`]; return x == null ? NaN : v(x); };
    const matched = points.filter((p) => p.matched);
    const other = points.filter((p) => !p.matched && p.velocity != null);
    const series = [
      { name: `V_F matched (${tas ? 'TAS' : 'EAS'})`, key: 'matched', color: '#1f77b4', x: matched.map(speed), y: matched.map(h), width: 2, notes: matched.map(note) },
      { name: 'V_F not matched (see its note)', key: 'unmatched', color: '#d62728', x: other.map(speed), y: other.map(h), mode: 'points', radius: 3, notes: other.map(note) },
    ];
    if (limits.vd || limits.md) {
      const dive = points.map((p) => line(p, 'dive_speed'));
      series.push({ name: 'dive speed (the lower of V_D and M_D a)', key: 'dive', color: '#000', x: dive, y: points.map(h), width: 1.5 });
      series.push({ name: `${fmt(100 * limits.margin, 3)} % margin`, key: 'margin', color: '#000', x: points.map((p) => line(p, 'required')), y: points.map(h), dash: [5, 4], width: 1 });
    }
    plot.opts.xlabel = `flutter speed, ${tas ? 'TAS' : 'EAS'} (${vu})`;
    plot.opts.ylabel = `altitude (${store.system === 'US' ? 'ft' : 'm'})`;
    plot.setData(series);
    plot.request();
  };
  const note = (p) => `${fmt(p.altitude, 6)} ${p.altitude_unit}: ${p.matching}${p.margin != null ? `; margin over the dive speed ${fmt(100 * p.margin, 3)} %${p.margin_ok === false ? ' (below the required)' : ''}` : ''}`;
  $('env-speed').addEventListener('change', () => { const d = $('p-envelope').dataset.points; if (d) draw(JSON.parse(d), JSON.parse($('p-envelope').dataset.limits)); });
  $('env-run').addEventListener('click', async () => {
    const out = $('env-status');
    if (!store.view || !store.info) return;
    if (store.view.state.sweep.kind !== 'velocity') { out.textContent = 'envelope: the envelope sweeps the velocity at each altitude\'s density; set the sweep to velocity'; return; }
    const c = store.info.to_si;
    const num = (id) => { const t = $(id).value.trim(); return t === '' ? NaN : parseFloat(t); };
    const vdIn = num('env-vd');
    const vd = Number.isFinite(vdIn) ? fromDisplay(vdIn, 'velocity', store.system) / c.velocity : NaN;
    const md = num('env-md');
    const margin = Number.isFinite(num('env-margin')) ? num('env-margin') / 100 : 0.15;
    const mine = ++running;
    $('env-stop').hidden = false;
    try {
      const hs = Array.from(await tableRpc.call('envelopeAltitudes', $('env-altitudes').value)).map((x) => x / altFactor());
      const limits = { vd: Number.isFinite(vd) ? vd : null, md: Number.isFinite(md) ? md : null, margin };
      const points = [];
      const t0 = performance.now();
      for (let i = 0; i < hs.length && running === mine; i++) {
        out.textContent = `altitude ${i + 1} of ${hs.length}…`;
        const p = await tableRpc.call('envelopePoint', hs[i], $('env-method').value, vd, md, margin, store.view.state);
        points.push(p);
        $('p-envelope').dataset.points = JSON.stringify(points);
        $('p-envelope').dataset.limits = JSON.stringify(limits);
        draw(points, limits);
      }
      const low = points.filter((p) => p.margin_ok === false).length;
      const unmatched = points.filter((p) => !p.matched).length;
      out.textContent = `${points.length} altitudes in ${fmt((performance.now() - t0) / 1000, 3)} s${unmatched ? `; ${unmatched} not matched (red: see each point's note)` : ''}${low ? `; ${low} below the margin` : ''}${running === mine ? '' : ', stopped'}`;
    } catch (e) {
      out.textContent = `envelope: ${e.message}`;
    } finally {
      if (running === mine) running = 0;
      $('env-stop').hidden = true;
    }
  });
  return { units };
}
