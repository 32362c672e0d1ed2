// The first thing the page runs (a classic script in the head, before the stylesheet, so that
// nothing holds it back): the wasm compile, the live worker and, without a share link or a
// ?sample, the opening sample's open start here, while the page's own modules are still
// arriving and its controls are being built. client.js boots every worker from this one
// compile and adopts the worker (Rpc with `adopt`), main.js the open (`takeOpen`); where the
// worker or the open could not be started here, the page starts them itself.
(() => {
const base = document.currentScript ? document.currentScript.src : location.href;
const here = (p) => new URL(p, base);
const wasm = here('../pkg/flutterlab_bg.wasm');
// (a browser without compileStreaming, or a host that serves another type, compiles the bytes)
const compiled = Promise.resolve().then(() => WebAssembly.compileStreaming(fetch(wasm))).catch(async () => WebAssembly.compile(await (await fetch(wasm)).arrayBuffer()));
compiled.catch(() => {});
// the page has the compile even when what follows fails (the worker and the open are extras)
globalThis.flutterlabBoot = { compiled, adopt: () => null, takeOpen: () => null };
const worker = new Worker(here('./worker.js'), { type: 'module' });
// the boot message (id 0) goes first; the open (id -1) follows it
const booted = compiled.then((m) => worker.postMessage({ id: 0, op: 'boot', args: [m] }));
booted.catch(() => {});
let resolveOpen = null;
// the opening sample: the one the build preloads (its link is in the head, before this script)
const link = document.querySelector('link[rel=preload][as=fetch][href^="data/"]');
const name = link && location.hash.length <= 1 && !new URLSearchParams(location.search).has('sample') ? decodeURIComponent(link.getAttribute('href').slice(5)) : null;
let open = null;
let text = null;
if (name) {
  text = fetch(link.href).then((r) => {
    if (!r.ok) throw new Error(`data/${name}: HTTP ${r.status}`);
    return r.text();
  });
  text.catch(() => {});
  open = new Promise((resolve, reject) => { resolveOpen = { resolve, reject }; });
  open.catch(() => {});
  Promise.all([text, booted]).then(([t]) => {
    const at = performance.now();
    resolveOpen.at = at;
    worker.postMessage({ id: -1, op: 'open', args: [{ kind: 'json', text: t, name }] });
  }, (e) => resolveOpen.reject(e));
}
/** The reply to the early open (id -1), whoever holds the worker's onmessage by then. */
function deliver(data) {
  if (!resolveOpen) return;
  const r = resolveOpen;
  resolveOpen = null;
  if (data.ok) r.resolve({ res: data.value, at: r.at }); else r.reject(new Error(data.error));
}
worker.onmessage = (e) => { if (e.data.id === -1) deliver(e.data); };
let adopted = false;
Object.assign(globalThis.flutterlabBoot, {
  /** The live worker, once: {worker, booted, deliver} (null after the first call). */
  adopt() {
    if (adopted) return null;
    adopted = true;
    return { worker, booted, deliver };
  },
  /** The early open, once: {name, text, open} with open resolving to {res, at}, or null. */
  takeOpen() {
    if (!open) return null;
    const o = { name, text, open };
    open = null;
    return o;
  },
});
})();
