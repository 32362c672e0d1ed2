// Unit conversion and number formatting for display. Stored numbers never change: the data's
// own units are converted to SI, then to the display system.

const LBF = 4.4482216152605; // N
const KNOT = 1852 / 3600; // m/s

/** Factors from the data's stored units to SI, from the model info (units, metres_per_length). */
export function toSI(info) {
  const L = info.metres_per_length || 1;
  if (info.units === 'SI') return { length: L, velocity: L, density: 1, pressure: 1 };
  return { length: L, velocity: L, density: LBF / L ** 4, pressure: LBF / L ** 2 };
}

/** Display systems: SI (m/s, Pa, kg/m^3) or US (ft/s and knots, psf, slug/ft^3). */
export const SYSTEMS = {
  SI: { velocity: ['m/s', 1], velocity2: null, pressure: ['Pa', 1], density: ['kg/m³', 1], length: ['m', 1] },
  US: {
    velocity: ['ft/s', 0.3048],
    velocity2: ['kn', KNOT],
    pressure: ['psf', LBF / 0.3048 ** 2],
    density: ['slug/ft³', LBF / 0.3048 ** 4],
    length: ['ft', 0.3048],
  },
};

/** Convert an SI value of a quantity to the display system: returns [value, unit]. */
export function display(si, quantity, system) {
  const [unit, f] = SYSTEMS[system][quantity];
  return [si / f, unit];
}

/** Convert a display value back to SI. */
export function fromDisplay(v, quantity, system) {
  return v * SYSTEMS[system][quantity][1];
}

/** A number with `digits` significant figures, plain notation for ordinary magnitudes. */
export function fmt(x, digits = 5) {
  if (x === null || x === undefined || !Number.isFinite(x)) return '—';
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e-3 && a < 1e7) {
    const d = Math.max(0, digits - 1 - Math.floor(Math.log10(a)));
    return x.toFixed(Math.min(d, 12));
  }
  return x.toExponential(digits - 1);
}

/** Percent difference of a from the reference b, signed, as text. */
export function pct(a, b) {
  if (!Number.isFinite(a) || !Number.isFinite(b) || b === 0) return '—';
  const d = (100 * (a - b)) / b;
  return `${d >= 0 ? '+' : ''}${d.toFixed(2)} %`;
}
