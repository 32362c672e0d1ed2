// Find Debian's chromium for the browser tests; install it with apt-get when missing and root.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';

export const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'];

function find() {
  for (const p of [process.env.CHROMIUM, '/usr/bin/chromium', '/usr/bin/chromium-browser'].filter(Boolean)) if (fs.existsSync(p)) return p;
  return null;
}

export function ensureChromium() {
  let exe = find();
  if (exe) return exe;
  const root = typeof process.getuid === 'function' && process.getuid() === 0;
  if (!root) {
    console.error('flutterlab: the browser tests need Chromium. Install Debian\'s package as root:\n    sudo apt-get update && sudo apt-get install -y chromium\nor set CHROMIUM=/path/to/chromium, then run npm test again.');
    process.exit(1);
  }
  console.log('\n> apt-get install -y chromium (for the browser tests)');
  const env = { ...process.env, DEBIAN_FRONTEND: 'noninteractive' };
  for (const args of [['update'], ['install', '-y', '--no-install-recommends', 'chromium']]) {
    const r = spawnSync('apt-get', args, { stdio: 'inherit', env });
    if (r.status !== 0) { console.error(`flutterlab: apt-get ${args.join(' ')} failed`); process.exit(1); }
  }
  exe = find();
  if (!exe) { console.error('flutterlab: chromium is still missing after apt-get'); process.exit(1); }
  return exe;
}
