// `npm test`: every test of the project.
import { run, ensureCargo } from './lib.mjs';

ensureCargo();
// all Rust unit and integration tests (release profile: the sweeps are numerical work)
run('cargo', ['test', '--release', '--all-targets']);
