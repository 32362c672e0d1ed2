// Shared helpers of the npm scripts: run a command, stop on failure, check tools.
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

export function run(cmd, args, opts = {}) {
  console.log(`\n> ${cmd} ${args.join(' ')}`);
  const r = spawnSync(cmd, args, { stdio: 'inherit', cwd: root, ...opts });
  if (r.error) {
    console.error(`flutterlab: cannot run ${cmd}: ${r.error.message}`);
    process.exit(1);
  }
  if (r.status !== 0) {
    console.error(`flutterlab: ${cmd} ${args.join(' ')} failed with exit status ${r.status}`);
    process.exit(r.status ?? 1);
  }
}

export function ensureCargo() {
  const r = spawnSync('cargo', ['--version'], { stdio: 'pipe' });
  if (r.error || r.status !== 0) {
    console.error('flutterlab: cargo is missing. Install Rust with rustup (https://rustup.rs), then run this again.');
    process.exit(1);
  }
}
