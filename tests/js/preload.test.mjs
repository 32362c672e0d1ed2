import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';

// The built page (dist/, which `npm test` builds before these tests): its modules are bundled
// (scripts/build.mjs), and what the page's module script and the worker import must all be
// known when index.html is parsed: a module found only when its importer is parsed costs the
// load a round trip.
const dist = path.resolve(import.meta.dirname, '../../dist');
const www = path.resolve(import.meta.dirname, '../../www');

// every module an import graph reaches from `file`, found by reading the files under `root`
function graph(root, file, seen = new Set()) {
  if (seen.has(file)) return seen;
  seen.add(file);
  // (a file not under root, such as the worker's wasm-bindgen glue in www/, ends its branch: it
  // is named, not read)
  if (!fs.existsSync(path.join(root, file))) return seen;
  const text = fs.readFileSync(path.join(root, file), 'utf8');
  // static imports and re-exports (with or without bindings, either quote) and dynamic ones
  const specs = [...text.matchAll(/^\s*(?:import|export)\s(?:[^'"]*?\sfrom\s*)?['"](\.{1,2}\/[^'"]+)['"]/gm), ...text.matchAll(/\bimport\(\s*['"](\.{1,2}\/[^'"]+)['"]\s*\)/g)];
  for (const m of specs) graph(root, path.posix.join(path.posix.dirname(file), m[1]), seen);
  return seen;
}

test('the built page preloads its one module script, and the worker imports nothing (both bundled)', () => {
  assert.ok(fs.existsSync(path.join(dist, 'index.html')), 'dist/ is missing: run npm run build (npm test builds it first)');
  const html = fs.readFileSync(path.join(dist, 'index.html'), 'utf8');
  const head = html.slice(0, html.indexOf('</head>'));
  // the page's module script is preloaded from the head (found as the parser starts)
  const scripts = [...html.matchAll(/<script type="module" src="([^"]+)"/g)].map((m) => m[1]);
  assert.deepEqual(scripts, ['js/main.js'], "the page's module scripts");
  assert.deepEqual([...head.matchAll(/<link rel="modulepreload" href="([^"]+)">/g)].map((m) => m[1]), ['js/main.js'], 'preloaded in the head');
  // what it and the worker import: nothing (everything is in the bundles)
  assert.deepEqual([...graph(dist, 'js/main.js')], ['js/main.js'], "the page's imports");
  assert.deepEqual([...graph(dist, 'js/worker.js')], ['js/worker.js'], "the worker's imports (its glue is bundled in)");
  // the source stays small modules: each bundle holds its source's whole graph (its source map
  // names them)
  for (const [entry, min] of [['js/main.js', 10], ['js/worker.js', 1]]) {
    const sources = graph(www, entry);
    assert.ok(sources.size > min, `${entry}'s source graph has ${sources.size} modules`);
    const map = JSON.parse(fs.readFileSync(path.join(dist, `${entry}.map`), 'utf8'));
    const inMap = new Set(map.sources.map((f) => path.posix.join(path.posix.dirname(entry), f)));
    for (const f of sources) if (f.startsWith('js/')) assert.ok(inMap.has(f), `${f} is in ${entry}`);
  }
});
