// Number formatting and display units. The unit factors come from Rust (info.to_si: stored
// units to SI; info.display: the display systems), set once per data set with `useSystems`;
// stored numbers never change.

let SYSTEMS = null;

/** The display systems of the data set's info (`info.display`). */
export function useSystems(systems) {
  SYSTEMS = systems;
}

/** Convert an SI value of a quantity to the display system: returns [value, unit]. */
export function display(si, quantity, system) {
  const [unit, f] = SYSTEMS[system][quantity];
  return [si / f, unit];
}

/** Convert a display value back to SI. */
export function fromDisplay(v, quantity, system) {
  return v * SYSTEMS[system][quantity][1];
}

/** Whether the system has a second velocity unit (knots). */
export const hasVelocity2 = (system) => !!SYSTEMS[system].velocity2;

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
