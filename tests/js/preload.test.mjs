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
  const text = fs.readFileSync(path.join(root, file), 'utf8');
  // static imports and re-exports (with or without bindings, either quote) and dynamic ones
  const specs = [...text.matchAll(/^\s*(?:import|export)\s(?:[^'"]*?\sfrom\s*)?['"](\.{1,2}\/[^'"]+)['"]/gm), ...text.matchAll(/\bimport\(\s*['"](\.{1,2}\/[^'"]+)['"]\s*\)/g)];
  for (const m of specs) graph(root, path.posix.join(path.posix.dirname(file), m[1]), seen);
  return seen;
}

test('the built page preloads every module it imports, and the worker imports none (both bundled)', () => {
  assert.ok(fs.existsSync(path.join(dist, 'index.html')), 'dist/ is missing: run npm run build (npm test builds it first)');
  const html = fs.readFileSync(path.join(dist, 'index.html'), 'utf8');
  const preloaded = new Set([...html.matchAll(/<link rel="modulepreload" href="([^"]+)">/g)].map((m) => m[1]));
  const used = graph(dist, 'js/main.js');
  assert.deepEqual([...used].filter((f) => !preloaded.has(f)), [], 'imported but not preloaded');
  assert.deepEqual([...preloaded].filter((f) => !used.has(f)), [], 'preloaded but not imported');
  assert.deepEqual([...graph(dist, 'js/worker.js')], ['js/worker.js'], "the worker's imports (its glue is bundled in)");
  // the source stays small modules: the bundle holds the page's whole graph
  const sources = graph(www, 'js/main.js');
  assert.ok(sources.size > 10, `the page's source graph has ${sources.size} modules`);
  const bundle = fs.readFileSync(path.join(dist, 'js/main.js'), 'utf8');
  // (esbuild heads each module's code with a comment naming its file)
  for (const f of sources) assert.match(bundle, new RegExp(`^// \\S*\\b${f.replace(/[.]/g, '\\.')}$`, 'm'), `${f} is in the bundle`);
});
