// `npm run bench`: criterion (native), then NumPy/SciPy on the same eigen work when python3 has
// scipy (with the ratios from this run), then the browser benchmark. Prints; never fails on speed.
import fs from 'node:fs';
import path from 'node:path';
import os from 'node:os';
import { spawnSync } from 'node:child_process';
import { root, run, targetDir } from './lib.mjs';

run('cargo', ['bench', '--bench', 'core']);
const py = spawnSync('python3', ['-c', 'import scipy, numpy'], { stdio: 'ignore' });
if (py.status === 0) {
  // (the matrices in a folder of their own, removed when the script ends: `run` exits the
  // process on a failure)
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'flutterlab-companions-'));
  process.on('exit', () => fs.rmSync(dir, { recursive: true, force: true }));
  const comp = path.join(dir, 'companions.json');
  run('cargo', ['run', '--release', '--example', 'companions', '--', comp]);
  run('python3', [path.join(root, 'scripts', 'bench_scipy.py'), comp, path.join(targetDir, 'criterion')]);
} else {
  console.log('\nflutterlab: python3 with scipy not found; the SciPy comparison is skipped');
}
run('node', [path.join(root, 'scripts', 'bench-browser.mjs')]);
