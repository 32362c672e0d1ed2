// `npm run fuzz [-- SECONDS]`: the property tests of tests/fuzz.rs run for SECONDS each (60 by
// default) with fresh random seeds: mutated JSON, OUTPUT4, bulk data and f06 text fed to the
// readers, and mutated data sets to every method. A failure prints its input, shrunk; the run
// is bounded by the time given (six properties on two threads: about 3 SECONDS in all,
// plus the build).
import { run, ensureCargo } from './lib.mjs';

const seconds = Number(process.argv[2] ?? process.env.FUZZ_SECONDS ?? 60);
if (!(seconds > 0 && seconds <= 86400)) {
  console.error(`npm run fuzz: ${process.argv[2]}: expected a number of seconds per property (1 to 86400)`);
  process.exit(2);
}
ensureCargo();
run('cargo', ['test', '--release', '--test', 'fuzz', '--', '--test-threads', '2', '--nocapture'], { env: { ...process.env, FUZZ_SECONDS: String(seconds) } });
console.log(`\nflutterlab fuzz: no failure in ${seconds} s per property`);
