// `npm test`: every test of the project.
//  1. cargo test (Rust unit and integration tests, release profile: the sweeps are numerical work)
//  2. the wasm build (dist/)
//  3. the JS unit tests (tests/js, node --test)
//  4. the end-to-end tests in headless Chromium (tests/e2e, playwright-core, Debian's chromium)
import { run, ensureCargo, ensureNpm } from './lib.mjs';
import { build } from './build.mjs';
import { ensureChromium } from './chromium.mjs';
import fs from 'node:fs';
import path from 'node:path';
import { root } from './lib.mjs';

ensureCargo();
ensureNpm();
run('cargo', ['test', '--release', '--all-targets']);
build();
const js = (dir) => fs.readdirSync(path.join(root, dir)).filter((f) => f.endsWith('.test.mjs')).map((f) => path.join(dir, f));
run(process.execPath, ['--test', ...js('tests/js')]);
const chromium = ensureChromium();
run(process.execPath, ['--test', '--test-concurrency=1', ...js('tests/e2e')], { env: { ...process.env, CHROMIUM: chromium } });
console.log('\nflutterlab: every test passed');
