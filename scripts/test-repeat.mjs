// `npm run test:repeat -- N`: the end-to-end tests (tests/e2e) N times in a row (10 by
// default), to catch a test that races: the release binary and dist/ are built once first,
// then each run is the one `npm test` makes. It stops at the first run that fails and prints
// how many runs passed.
import { spawnSync } from 'node:child_process';
import { run, ensureCargo, ensureNpm, root, e2eCommand } from './lib.mjs';
import { build } from './build.mjs';
import { ensureChromium } from './chromium.mjs';

const n = Number(process.argv[2] ?? 10);
if (!(Number.isInteger(n) && n >= 1 && n <= 1000)) {
  console.error(`npm run test:repeat: ${process.argv[2]}: expected a number of runs (1 to 1000)`);
  process.exit(2);
}
ensureCargo();
ensureNpm();
run('cargo', ['build', '--release', '--bin', 'flutterlab']);
build();
const [cmd, args, opts] = e2eCommand(ensureChromium());
for (let i = 1; i <= n; i++) {
  console.log(`\nflutterlab test:repeat: run ${i} of ${n}`);
  const t0 = Date.now();
  const r = spawnSync(cmd, args, { stdio: 'inherit', cwd: root, ...opts });
  const s = ((Date.now() - t0) / 1000).toFixed(0);
  if (r.status !== 0) {
    console.error(`\nflutterlab test:repeat: run ${i} of ${n} failed (${s} s); ${i - 1} passed before it`);
    process.exit(1);
  }
  console.log(`flutterlab test:repeat: run ${i} of ${n} passed (${s} s)`);
}
console.log(`\nflutterlab test:repeat: ${n} of ${n} runs passed`);
