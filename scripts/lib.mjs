// Shared helpers of the npm scripts: run a command, stop on failure, install what is missing.
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import fs from 'node:fs';
import path from 'node:path';

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
/** Cargo's target folder (CARGO_TARGET_DIR when set, as cargo itself reads it). */
export const targetDir = process.env.CARGO_TARGET_DIR ? path.resolve(root, process.env.CARGO_TARGET_DIR) : path.join(root, 'target');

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

/** The test files of a folder of the repository (`tests/js`, `tests/e2e`): its *.test.mjs. */
export const testFiles = (dir) => fs.readdirSync(path.join(root, dir)).filter((f) => f.endsWith('.test.mjs')).sort().map((f) => path.join(dir, f));

/** The command that runs the end-to-end tests: one file at a time (each starts a browser, and
 *  the machine may have two cores), in the Chromium found by chromium.mjs. */
export const e2eCommand = (chromium) => [process.execPath, ['--test', '--test-concurrency=1', ...testFiles('tests/e2e')], { env: { ...process.env, CHROMIUM: chromium } }];

function output(cmd, args) {
  const r = spawnSync(cmd, args, { encoding: 'utf8', cwd: root });
  return r.error || r.status !== 0 ? null : r.stdout;
}

export function ensureCargo() {
  if (output('cargo', ['--version']) === null) {
    console.error('flutterlab: cargo is missing. Install Rust with rustup (https://rustup.rs), then run this again.');
    process.exit(1);
  }
}

/** The wasm-bindgen version pinned in Cargo.lock (the CLI must match it exactly). */
export function wasmBindgenVersion() {
  const lock = fs.readFileSync(path.join(root, 'Cargo.lock'), 'utf8');
  const m = lock.match(/name = "wasm-bindgen"\nversion = "([^"]+)"/);
  if (!m) throw new Error('Cargo.lock has no wasm-bindgen entry');
  return m[1];
}

const cargoBin = path.join(process.env.CARGO_HOME || path.join(process.env.HOME || '/root', '.cargo'), 'bin');

/** wasm32 target and wasm-bindgen-cli at the Cargo.lock version; returns the CLI path. */
export function ensureWasmTools() {
  ensureCargo();
  const targets = output('rustup', ['target', 'list', '--installed']);
  if (targets === null) {
    console.error('flutterlab: rustup is missing; install Rust with rustup (https://rustup.rs) to get the wasm32 target.');
    process.exit(1);
  }
  if (!targets.split('\n').includes('wasm32-unknown-unknown')) run('rustup', ['target', 'add', 'wasm32-unknown-unknown']);
  const want = wasmBindgenVersion();
  const candidates = [path.join(cargoBin, 'wasm-bindgen'), 'wasm-bindgen'];
  for (const c of candidates) {
    const v = output(c, ['--version']);
    if (v && v.trim().split(/\s+/)[1] === want) return c;
  }
  console.log(`flutterlab: installing wasm-bindgen-cli ${want} (the version in Cargo.lock) with cargo install`);
  // --locked is not used: one of the CLI's locked dependencies (webpki-roots) has been yanked
  run('cargo', ['install', 'wasm-bindgen-cli', '--version', `=${want}`, '--force']);
  const v = output(path.join(cargoBin, 'wasm-bindgen'), ['--version']);
  if (!v || v.trim().split(/\s+/)[1] !== want) {
    console.error(`flutterlab: wasm-bindgen ${want} is still not available in ${cargoBin}`);
    process.exit(1);
  }
  return path.join(cargoBin, 'wasm-bindgen');
}

/** npm packages from package.json (npm ci when a lock file exists). */
export function ensureNpm() {
  const need = ['playwright-core', 'axe-core', 'esbuild'];
  if (need.every((p) => fs.existsSync(path.join(root, 'node_modules', p, 'package.json')))) return;
  const lock = fs.existsSync(path.join(root, 'package-lock.json'));
  run('npm', [lock ? 'ci' : 'install', '--no-audit', '--no-fund']);
}
