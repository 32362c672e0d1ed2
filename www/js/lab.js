// The typical-section lab: sliders and number inputs for the section's parameters. Each change
// makes the data again in the live worker with the generator of `flutterlab generate
// typical-section` and opens it there (its text stays in the worker), so everything follows. The study draws U_F / (b omega_theta)
// and omega_F / omega_theta against one parameter, exact and non-Padé, computed in Rust.
import { Plot } from './plot.js';
import { schedule } from './store.js';
import { fmt } from './units.js';

// slider ranges (a view choice; the defaults come from the generator, which validates the values)
const PARAMS = [
  ['a', 'a', -0.9, 0.9, 'elastic axis aft of midchord, in semichords'],
  ['x_theta', 'x-theta', -0.5, 0.5, 'centre of mass aft of the elastic axis, in semichords'],
  ['mu', 'mu', 2, 200, 'mass ratio m / (π ρ b²)'],
  ['r2', 'r2', 0.02, 2, 'squared radius of gyration about the elastic axis, in semichords²'],
  ['sigma', 'sigma', 0.05, 2, 'plunge to pitch frequency ratio ω_h / ω_θ'],
  ['omega_theta', 'omega-theta', 10, 1000, 'pitch frequency ω_θ (rad/s)'],
  ['b', 'b', 0.1, 5, 'semichord b (m)'],
  ['density', 'density', 0.05, 3, 'air density ρ (kg/m³)'],
];
const FLAP = [
  ['c', 'c', -0.9, 0.95, 'flap hinge aft of midchord, in semichords'],
  ['x_beta', 'x-beta', -0.05, 0.1, 'flap centre of mass aft of the hinge, in semichords (S_β = m b x_β)'],
  ['r2_beta', 'r2-beta', 0.0005, 0.05, 'flap radius of gyration squared about the hinge, semichords² (I_β = m b² r_β²)'],
  ['omega_beta', 'omega-beta', 10, 1000, 'flap hinge-spring frequency ω_β (rad/s)'],
];

export async function makeLab($, rpc, openLab, onParams) {
  const defaults = await rpc.call('labDefaults');
  const inputs = {};
  const flapInputs = {};
  const flapBox = $('lab-flap');
  const addRow = (grid, into, def, [key, id, lo, hi, what]) => {
    const row = document.createElement('label');
    row.className = 'lab-row';
    row.title = what;
    const range = Object.assign(document.createElement('input'), { type: 'range', min: String(lo), max: String(hi), step: String((hi - lo) / 400), value: String(def) });
    range.setAttribute('aria-label', `${key}: ${what}`);
    const num = Object.assign(document.createElement('input'), { type: 'number', step: 'any', value: String(def) });
    num.dataset.testid = `lab-${id}`;
    num.setAttribute('aria-label', `${key} value`);
    row.append(Object.assign(document.createElement('span'), { textContent: key }), range, num);
    grid.append(row);
    into[key] = num;
    range.addEventListener('input', () => { num.value = range.value; apply(); });
    for (const ev of ['change', 'input']) num.addEventListener(ev, () => { if (Number.isFinite(parseFloat(num.value))) { range.value = num.value; apply(); } });
  };
  for (const p of PARAMS) addRow($('lab-grid'), inputs, defaults[p[0]], p);
  for (const p of FLAP) addRow($('lab-flap-grid'), flapInputs, defaults.flap[p[0]], p);
  const sel = $('lab-param');
  // the study's parameters: the section's, and the flap's while it is on
  const studyParams = () => (flapBox.checked ? [...PARAMS, ...FLAP] : PARAMS);
  const fillStudy = () => {
    const keep = sel.value || 'mu';
    sel.replaceChildren(...studyParams().map(([key]) => Object.assign(document.createElement('option'), { value: key, textContent: key })));
    sel.value = studyParams().some((p) => p[0] === keep) ? keep : 'mu';
    if (sel.value !== keep || !$('lab-from').value) sel.dispatchEvent(new Event('change'));
  };
  sel.addEventListener('change', () => { const p = studyParams().find((x) => x[0] === sel.value); $('lab-from').value = p[2]; $('lab-to').value = p[3]; });
  fillStudy();
  const showFlap = () => { for (const id of ['lab-flap-grid', 'lab-flap-note']) $(id).hidden = !flapBox.checked; fillStudy(); };
  flapBox.addEventListener('change', () => { showFlap(); apply(); });
  const params = () => {
    const p = Object.fromEntries(Object.entries(inputs).map(([k, el]) => [k, parseFloat(el.value)]));
    if (flapBox.checked) { p.flap = true; for (const [k, el] of Object.entries(flapInputs)) p[k] = parseFloat(el.value); }
    return p;
  };

  // one regeneration in flight; the latest parameters follow it
  let flying = false, again = false;
  async function apply() {
    if (flying) { again = true; return; }
    flying = true;
    const p = params();
    const out = $('lab-exact');
    try {
      await openLab(p);
      onParams(p);
      const ex = await rpc.call('labExact', p);
      out.dataset.u = String(ex.u); out.dataset.omega = String(ex.omega);
      out.textContent = `exact (zero-damping solve): U_F = ${fmt(ex.u, 6)} m/s = ${fmt(ex.u / (p.b * p.omega_theta), 5)} b ω_θ, ω_F = ${fmt(ex.omega, 6)} rad/s = ${fmt(ex.omega / p.omega_theta, 5)} ω_θ`;
    } catch (e) {
      out.textContent = e.message;
      out.dataset.u = '';
    } finally {
      // the parameters the line is for (a test waits for the solve of the ones it set)
      out.dataset.params = JSON.stringify(p);
      flying = false;
      if (again) { again = false; apply(); }
    }
  }

  const plot = new Plot($('p-study'), { schedule, xlabel: 'parameter', ylabel: 'U_F / (b ω_θ) and ω_F / ω_θ', height: 260,
    readout: (s, i) => `${s.name}\n${fmt(s.x[i], 5)}: ${fmt(s.y[i], 5)}` });
  $('lab-study').addEventListener('click', async () => {
    const p = params();
    const name = sel.value;
    try {
      const s = await rpc.call('labStudy', p, name, parseFloat($('lab-from').value), parseFloat($('lab-to').value), 41);
      plot.opts.xlabel = name;
      plot.setData([
        { name: 'U_F / (b ω_θ), exact', color: '#1f77b4', x: s.value, y: s.exact_u, width: 2 },
        { name: 'U_F / (b ω_θ), non-Padé', color: '#1f77b4', x: s.value, y: s.nonpade_u, mode: 'points', radius: 2.5 },
        { name: 'ω_F / ω_θ, exact', color: '#d62728', x: s.value, y: s.exact_w, width: 2 },
        { name: 'ω_F / ω_θ, non-Padé', color: '#d62728', x: s.value, y: s.nonpade_w, mode: 'points', radius: 2.5 },
      ], [{ x: p[name], y: 0, label: 'now', color: '#000' }]);
      plot.request();
      $('p-study').dataset.points = String(s.value.length);
      $('p-study').dataset.study = JSON.stringify({ name, value: [...s.value], exact_u: [...s.exact_u], nonpade_u: [...s.nonpade_u] });
    } catch (e) { $('lab-exact').textContent = e.message; }
  });
  const show = (open) => { $('lab-body').hidden = !open; $('lab-open').setAttribute('aria-expanded', String(open)); };
  $('lab-open').addEventListener('click', () => {
    const body = $('lab-body');
    body.hidden = !body.hidden;
    $('lab-open').setAttribute('aria-expanded', String(!body.hidden));
    if (!body.hidden) apply();
  });
  return {
    /** Show these parameters (a share link's) without making the data again. */
    setParams(p) {
      flapBox.checked = !!p.flap;
      showFlap();
      for (const [k, v] of Object.entries(p)) {
        const el = inputs[k] || flapInputs[k];
        if (el && typeof v === 'number') { el.value = String(v); el.previousElementSibling.value = String(v); }
      }
      show(true);
    },
  };
}
