// `npm test`: every test of the project.
//  1. cargo test (Rust unit and integration tests, release profile: the sweeps are numerical work)
//  2. the wasm build (dist/)
//  3. the JS unit tests (tests/js, node --test)
//  4. the end-to-end tests in headless Chromium (tests/e2e, playwright-core, Debian's chromium)
//  (`npm run test:repeat -- N` runs step 4 N times in a row: scripts/test-repeat.mjs)
import { run, ensureCargo, ensureNpm, testFiles, e2eCommand } from './lib.mjs';
import { build } from './build.mjs';
import { ensureChromium } from './chromium.mjs';

ensureCargo();
ensureNpm();
run('cargo', ['test', '--release', '--all-targets']);
build();
run(process.execPath, ['--test', ...testFiles('tests/js')]);
run(...e2eCommand(ensureChromium()));
console.log('\nflutterlab: every test passed');
