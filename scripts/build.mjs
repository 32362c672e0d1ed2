// `npm run build`: the wasm core and the static page, written to dist/ (relative paths only;
// any static host serves it as is).
import fs from 'node:fs';
import path from 'node:path';
import { root, run, ensureWasmTools, targetDir } from './lib.mjs';

export function build() {
  const bindgen = ensureWasmTools();
  run('cargo', ['build', '--release', '--lib', '--target', 'wasm32-unknown-unknown']);
  const dist = path.join(root, 'dist');
  fs.rmSync(dist, { recursive: true, force: true });
  fs.cpSync(path.join(root, 'www'), dist, { recursive: true });
  run(bindgen, ['--target', 'web', '--no-typescript', '--out-dir', path.join(dist, 'pkg'), path.join(targetDir, 'wasm32-unknown-unknown', 'release', 'flutterlab.wasm')]);
  console.log(`\nflutterlab: built ${path.relative(process.cwd(), dist) || 'dist'}/ (open index.html through any static server)`);
  return dist;
}

if (import.meta.url === `file://${process.argv[1]}`) build();
