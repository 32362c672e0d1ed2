// The error banner: one line, the core's own message (it names the file, the field or card,
// and the index).
const el = () => document.getElementById('error');

export function showError(msg) {
  el().textContent = msg || '';
  el().hidden = !msg;
}

export const describe = (e) => (e && e.message ? e.message : String(e));

window.addEventListener('error', (ev) => showError(`internal error: ${ev.message}`));
window.addEventListener('unhandledrejection', (ev) => { if (describe(ev.reason) !== 'cancelled') showError(`internal error: ${describe(ev.reason)}`); });
