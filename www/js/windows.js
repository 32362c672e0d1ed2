// Pure view logic of the window strips: snapping to tabular k, stepping, axis mapping (the
// count of points in a window and its rule are the core's: view.window_points).

/** The tabular k nearest to x. */
export function snap(ks, x) {
  let best = ks[0];
  for (const k of ks) if (Math.abs(k - x) < Math.abs(best - x)) best = k;
  return best;
}

/** Index of the tabular k nearest to x. */
export function nearestIndex(ks, x) {
  let bi = 0;
  for (let i = 1; i < ks.length; i++) if (Math.abs(ks[i] - x) < Math.abs(ks[bi] - x)) bi = i;
  return bi;
}

/** The next tabular k above (dir = +1) or below (dir = -1) x, or x itself at the end. A
 * typed x within a millionth of the grid spacing of a tabular k counts as that k. */
export function step(ks, x, dir) {
  const i = nearestIndex(ks, x);
  const gap = ks.length > 1 ? Math.abs(ks[Math.min(i + 1, ks.length - 1)] - ks[Math.max(i - 1, 0)]) : 1;
  const on = Math.abs(ks[i] - x) <= 1e-6 * gap;
  const j = dir > 0 ? (on || ks[i] < x ? i + 1 : i) : (on || ks[i] > x ? i - 1 : i);
  return j >= 0 && j < ks.length ? ks[j] : x;
}

/** Move the window by a body drag from its position at drag start: both ends shift by the same
 * number of tabular points, clamped to the table. */
export function shiftWindow(ks, lo, hi, dx) {
  const i0 = nearestIndex(ks, lo);
  const i1 = nearestIndex(ks, hi);
  let d = dx;
  if (i0 + d < 0) d = -i0;
  if (i1 + d > ks.length - 1) d = ks.length - 1 - i1;
  return [ks[i0 + d], ks[i1 + d]];
}

/** An axis mapping k to [0, 1], linear or logarithmic (k <= 0 sits at the left edge). */
export function axis(ks, log) {
  const kmax = ks[ks.length - 1];
  const kmin = ks[0];
  if (!log) {
    const span = kmax - kmin || 1;
    return { to: (k) => (k - kmin) / span, from: (u) => kmin + u * span };
  }
  const pos = ks.filter((k) => k > 0);
  const floor = pos.length ? (pos[0] * 0.5) : 1e-3;
  const a = Math.log(Math.max(kmin, floor));
  const b = Math.log(Math.max(kmax, floor * 10));
  const span = b - a || 1;
  return {
    to: (k) => (Math.log(Math.max(k, floor)) - a) / span,
    from: (u) => Math.exp(a + u * span),
  };
}
