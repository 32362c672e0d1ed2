// `npm run build`: the wasm core and the static page, written to dist/ (relative paths only;
// any static host serves it as is).
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { root, run, ensureWasmTools, ensureNpm, targetDir } from './lib.mjs';

export function build() {
  ensureNpm();
  const bindgen = ensureWasmTools();
  // (the `wasm` profile of Cargo.toml: `release` at opt-level "s")
  run('cargo', ['build', '--profile', 'wasm', '--lib', '--target', 'wasm32-unknown-unknown']);
  const dist = path.join(root, 'dist');
  fs.rmSync(dist, { recursive: true, force: true });
  fs.cpSync(path.join(root, 'www'), dist, { recursive: true });
  run(bindgen, ['--target', 'web', '--no-typescript', '--out-dir', path.join(dist, 'pkg'), path.join(targetDir, 'wasm32-unknown-unknown', 'wasm', 'flutterlab.wasm')]);
  bundle(dist);
  // the default sample (named once, in data/samples.json) is preloaded while the page parses,
  // so it is there when the worker is ready to open it
  const { default: first } = JSON.parse(fs.readFileSync(path.join(dist, 'data', 'samples.json'), 'utf8'));
  const html = path.join(dist, 'index.html');
  const marker = '<!-- the default sample: preloaded by the build -->';
  const text = fs.readFileSync(html, 'utf8');
  if (!text.includes(marker)) throw new Error(`www/index.html: the marker ${marker} is missing`);
  fs.writeFileSync(html, text.replace(marker, `<link rel="preload" href="data/${encodeURI(first)}" as="fetch" type="application/json" crossorigin>`));
  console.log(`\nflutterlab: built ${path.relative(process.cwd(), dist) || 'dist'}/ (open index.html through any static server)`);
  return dist;
}

/** The page's modules (www/js: small ES modules, one concept each) become two files in dist/js:
 *  main.js (the page, every module it imports) and worker.js (the worker with the wasm-bindgen
 *  glue), by esbuild, minified, each with its source map (js/*.map, read only by a debugger).
 *  A page of 24 modules costs 24 requests, each with its work in the browser's processes and the
 *  worker's glue queued behind the page's modules: on a fresh load of the BAH page about 300 ms
 *  more CPU on the two cores (1220 against 920 ms) and a later first flutter point
 *  (docs/benchmarks.md). Minifying saves about 40 ms of CPU a load (25 loads each way).
 *  boot.js stays a classic script. */
function bundle(dist) {
  const esbuild = createRequire(import.meta.url)('esbuild');
  const js = path.join(dist, 'js');
  const bundled = new Set();
  for (const entry of ['main.js', 'worker.js']) {
    const file = path.join(js, entry);
    const r = esbuild.buildSync({ entryPoints: [file], bundle: true, format: 'esm', outfile: file, allowOverwrite: true, charset: 'utf8', minify: true, sourcemap: true, metafile: true, logLevel: 'warning' });
    for (const input of Object.keys(r.metafile.inputs)) bundled.add(path.resolve(input));
  }
  // (the modules the two bundles hold are removed; the wasm-bindgen glue stays in pkg/ beside the wasm)
  for (const f of bundled) if (path.dirname(f) === js && !['main.js', 'worker.js'].includes(path.basename(f))) fs.rmSync(f);
}

if (import.meta.url === `file://${process.argv[1]}`) build();
