// Regenerate every sample in www/data/ from its recipe in www/data/samples.json.
// Usage: npm run samples   (tests/samples.rs checks that the checked-in files match)
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { root, run, targetDir } from './lib.mjs';

const manifest = JSON.parse(readFileSync(join(root, 'www/data/samples.json'), 'utf8'));
run('cargo', ['build', '--release', '--bin', 'flutterlab']);
const exe = join(targetDir, 'release', 'flutterlab');
for (const s of manifest.samples) {
  run(exe, [...s.args, '-o', join('www/data', s.file)]);
}
