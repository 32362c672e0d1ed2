// The four plots of the page: root locus, V-g, V-f (live non-Padé solid, dotted where its roots
// are the fit's extrapolation; p-k dashed) and the fit quality of one entry. Roots arrive as columns (typed arrays per branch); a real root's g
// is NaN (Rust's rule), so V-g and V-f leave it out and the locus keeps it.
import { Plot, COLORS } from './plot.js';
import { store, renderer, schedule } from './store.js';
import { fmt } from './units.js';
import { TWO_PI, isQ, paramDisplay, paramUnit, modeLabel, velSI, presSI, vDisplay, qDisplay } from './quantities.js';
import { ticks } from './plot.js';
import { splitExtrapolated } from './paths.js';

let plots = null;

export function makePlots($) {
  const pname = () => (isQ() ? 'q' : 'V');
  plots = {
    locus: new Plot($('p-locus'), { schedule, xlabel: 'Re p (1/s)', ylabel: 'Im p (rad/s)', zeroLine: true,
      readout: (s, i) => `${s.name}\nRe p ${fmt(s.x[i], 5)}, Im p ${fmt(s.y[i], 5)} rad/s` + (s.vel ? `\nV = ${fmt(vDisplay(s.vel[i])[0], 6)} ${vDisplay(1)[1]}, q_D = ${fmt(qDisplay(s.pres[i])[0], 6)} ${qDisplay(1)[1]}` : '') }),
    vg: new Plot($('p-vg'), { schedule, xlabel: '', ylabel: 'g', zeroLine: true,
      ylim: (a, b) => [Math.max(a, -0.6), Math.min(b, 0.4)],
      readout: (s, i) => `${s.name}\n${pname()} ${fmt(s.x[i], 6)}, g ${fmt(s.y[i], 4)}` }),
    vf: new Plot($('p-vf'), { schedule, xlabel: '', ylabel: 'f (Hz)',
      readout: (s, i) => `${s.name}\n${pname()} ${fmt(s.x[i], 6)}, f ${fmt(s.y[i], 5)} Hz (${fmt(s.y[i] * TWO_PI, 5)} rad/s)` }),
    fit: new Plot($('p-fit'), { schedule, xlabel: 'Re Q_ij', ylabel: 'Im Q_ij', height: 300,
      readout: (s, i) => `${s.name}${s.k ? ` k = ${fmt(s.k[i], 4)}` : ''}\n${fmt(s.x[i], 5)} ${s.y[i] >= 0 ? '+' : '−'} ${fmt(Math.abs(s.y[i]), 5)} i` }),
  };
  // the locus is labelled along each branch by V or by q_D, with arrows the way it grows
  $('locus-param').addEventListener('change', () => { plots.locus.dirty = true; drawPlots(); });
  renderer('plots', drawPlots, $('plots'));
  renderer('fit', () => plots.fit.draw(), $('plots'));
  renderer('units', () => { for (const p of Object.values(plots)) p.dirty = true; drawPlots(); }, $('plots'));
  return plots;
}

function branchSeries(an, dashed) {
  const vg = [], vf = [], loc = [];
  // the first frame holds the structural roots: rigid-body roots, and roots far above every
  // natural frequency (actuator and law poles), are reached by zooming out
  let wmax = 1e-6;
  for (const w of store.info.natural_frequencies) if (w > wmax) wmax = w;
  for (const [bi, b] of an.branches.entries()) {
    const n = b.im.length;
    const param = new Float64Array(n);
    let osc = 0, far = true;
    for (let j = 0; j < n; j++) {
      param[j] = paramDisplay(b.param[j]);
      if (Number.isFinite(b.g[j])) osc++;
      if (far && !(Math.hypot(b.im[j], b.re[j]) > 3 * wmax)) far = false;
    }
    const color = COLORS[b.mode % COLORS.length];
    const name = `${dashed ? 'p-k ' : ''}${modeLabel(b.mode)}`;
    const rigid = store.info.modes[b.mode] && store.info.modes[b.mode].kind === 'rigid';
    const base = { color, name, dash: dashed ? [5, 4] : null, width: dashed ? 1.2 : 1.8, key: `mode-${b.mode}`, legend: modeLabel(b.mode), frame: !(rigid || far) };
    if (osc) {
      // (columns of the oscillatory points: a real root's g is NaN)
      const x = new Float64Array(osc), yg = new Float64Array(osc), yf = new Float64Array(osc), ex = new Uint8Array(osc);
      for (let j = 0, k = 0; j < n; j++) if (Number.isFinite(b.g[j])) { x[k] = param[j]; yg[k] = b.g[j]; yf[k] = b.im[j] / TWO_PI; ex[k] = b.extrapolated && b.extrapolated[j] ? 1 : 0; k++; }
      // (the dotted parts are the live method's: p-k's reference stays dashed throughout)
      for (const [list, y] of [[vg, yg], [vf, yf]]) list.push(...(dashed ? [{ ...base, x, y }] : splitExtrapolated(base, x, y, ex)));
    }
    if (!dashed && n) {
      // the locus: every point as a marker (the readout, the labels and arrows along it), its
      // line solid where the fit holds and dotted where it extrapolates
      const full = { ...base, x: b.re, y: b.im, mode: 'both', radius: 1.8, param, vel: b.velocity, pres: b.dynamic_pressure, branch: bi };
      const parts = splitExtrapolated(base, b.re, b.im, Uint8Array.from(b.extrapolated || [], (v) => (v ? 1 : 0)));
      if (parts.length === 1) loc.push(full);
      else loc.push({ ...full, mode: 'points' }, ...parts.map((p) => ({ ...p, mode: 'line' })));
    }
  }
  return { vg, vf, loc };
}

let lastLive = null;

/** Pin the live curves as ghosts (or, with `off`, drop the ghosts). */
export function pin(off) {
  const ghost = (list) => list.map((x) => ({ ...x, ghost: true, key: null, frame: false, name: `pinned ${x.name}` }));
  store.pinned = off || !lastLive ? null : { vg: ghost(lastLive.vg), vf: ghost(lastLive.vf), loc: ghost(lastLive.loc) };
}

function drawPlots() {
  const an = store.result;
  if (!an || !plots) return;
  const live = branchSeries(an, false);
  const ref = store.pk ? branchSeries(store.pk, true) : { vg: [], vf: [] };
  const fp = an.flutter_point;
  const rp = store.pk && store.pk.flutter_point;
  const xl = `${isQ() ? 'dynamic pressure' : 'velocity'} (${paramUnit()})`;
  plots.vg.opts.xlabel = xl; plots.vf.opts.xlabel = xl;
  const px = (f) => (isQ() ? paramDisplay(f.dynamic_pressure) : paramDisplay(f.velocity));
  const marks = (f, y, label, color) => (f ? [{ x: px(f), y, label, color }] : []);
  // pinned curves stay as faded ghosts
  const g = store.pinned || { vg: [], vf: [], loc: [] };
  // humps (Rust's: damping rising to within the margin of zero and falling back), at their peak
  const humps = (an.humps || []).map((h) => ({ x: px(h), y: h.g, label: 'hump', color: '#9a4a00' }));
  plots.vg.setData([...g.vg, ...ref.vg, ...live.vg], [...marks(fp, 0, 'non-Padé', '#000'), ...marks(rp, 0, 'p-k', '#777'), ...humps]);
  plots.vf.setData([...g.vf, ...ref.vf, ...live.vf], [...marks(fp, fp ? fp.frequency / TWO_PI : 0, 'flutter', '#000')]);
  // the locus's labels: nice values of V or q_D (display units) along every structural branch
  const byQ = document.getElementById('locus-param').value === 'q';
  const conv = byQ ? qDisplay : vDisplay;
  let lo = Infinity, hi = -Infinity;
  const along = live.loc.filter((s) => s.vel);
  for (const s of along) {
    s.along = { v: Float64Array.from(byQ ? s.pres : s.vel, (x) => conv(x)[0]), at: null, name: byQ ? 'q_D' : 'V' };
    if (s.frame) for (const x of s.along.v) { if (x < lo) lo = x; if (x > hi) hi = x; }
  }
  const at = Number.isFinite(lo) && hi > lo ? ticks(lo, hi, 5).filter((t) => t > lo && t <= hi) : [];
  // the values are written along the flutter branch (or the first structural one); the other
  // branches carry the arrows, and the readout gives V and q_D at every point
  const named = fp ? fp.branch : (along.find((s) => s.frame) || {}).branch;
  for (const s of along) { s.along.at = at; s.along.unit = conv(1)[1]; s.along.text = s.branch === named; }
  plots.locus.opts.xlabel = `Re p (1/s); labels and arrows: ${byQ ? 'q_D' : 'V'} (${conv(1)[1]}) increasing`;
  plots.locus.setData([...g.loc, ...live.loc], fp ? [{ x: 0, y: fp.frequency, label: 'flutter', color: '#000' }] : []);
  lastLive = live;
  // (a large model's plots, once they have taken PLOTS_FRAME_MS of this frame, are drawn in the
  // frames after it, each in a redraw pass of its own: a hundred modes' three plots at once were
  // one task of 60 ms)
  const t0 = performance.now();
  for (const p of ['vg', 'vf', 'locus']) {
    if (performance.now() - t0 > PLOTS_FRAME_MS) requestAnimationFrame(() => plots[p].request());
    else plots[p].draw();
  }
}
const PLOTS_FRAME_MS = 12;

/** The fit-quality curves of entry Q_ij (from the live worker) into the fit plot. */
export function setFitCurves(c, errEl) {
  if (!plots) return;
  if (!c) { errEl.textContent = ''; return; }
  // tabular points inside the view (the window and two tabular k on each side)
  const idx = Array.from(c.k.keys()).filter((t) => c.k[t] >= c.view_lo && c.k[t] <= c.view_hi);
  const pick = (arr) => Float64Array.from(idx, (t) => arr[t]);
  plots.fit.setData([
    { name: 'table', color: '#333', x: pick(c.table_re), y: pick(c.table_im), mode: 'points', radius: 3, labels: idx.map((t) => fmt(c.k[t], 3)), k: pick(c.k) },
    { name: 'non-Padé', color: '#1f77b4', x: c.fit_re, y: c.fit_im, width: 2.2, k: c.k_fit },
    { name: 'Padé n_L = 2', color: '#d62728', x: c.pade_re, y: c.pade_im, dash: [6, 4], k: c.k_pade },
    // the automatic windows' exact point: the table interpolated at k_F (as p-k interpolates it)
    ...(Number.isFinite(c.exact_k) ? [{ name: 'exact point', color: '#2ca02c', x: Float64Array.of(c.exact_re), y: Float64Array.of(c.exact_im), mode: 'points', radius: 4, k: Float64Array.of(c.exact_k) }] : []),
  ]);
  const ex = Number.isFinite(c.exact_k) ? `; the Auto fit passes through the table interpolated at k_F = ${fmt(c.exact_k, 5)} (green)` : '';
  errEl.textContent = `rms error: non-Padé ${fmt(100 * c.error_nonpade, 3)} % over its window, Padé ${fmt(100 * c.error_pade, 3)} % over its fit range (non-Padé solid, Padé dashed)${ex}`;
}

export { velSI, presSI };

/** A plot's SVG document (the export). */
export const plotSVG = (name) => plots[name].toSVG();
