// `npm start`: build the command line and analyze the default example (the BAH plane,
// real Nastran data, Mach 0.2), printing its flutter point beside the p-k reference.
import { run, ensureCargo, root } from './lib.mjs';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

ensureCargo();
run('cargo', ['build', '--release', '--bin', 'flutterlab']);
const bin = path.join(root, 'target', 'release', 'flutterlab');
const data = path.join(root, 'tests', 'data', 'bah_plane');
const out = path.join(root, 'target', 'bah-plane.json');
run(bin, ['import', 'nastran', '--bdf', path.join(data, 'bah_plane_qhh.bdf'), '--op4', path.join(data, 'bah_plane_qhh.op4'), '--f06', path.join(data, 'bah_plane_qhh.f06'), '-o', out]);
const res = {};
for (const method of ['nonpade', 'pk']) {
  const r = spawnSync(bin, ['analyze', out, '--mach', '0.2', '--method', method, '--json'], { encoding: 'utf8' });
  if (r.status !== 0) { console.error(r.stderr); process.exit(1); }
  res[method] = JSON.parse(r.stdout);
}
const show = (name, a) => {
  const f = a.flutter.find((x) => x.kind === 'onset');
  if (!f) return console.log(`${name.padEnd(10)} no flutter in ${a.sweep.from}..${a.sweep.to}`);
  console.log(`${name.padEnd(10)} V = ${f.velocity.toFixed(2)} m/s  q = ${f.dynamic_pressure.toFixed(0)} Pa  omega = ${f.frequency.toFixed(3)} rad/s (${(f.frequency / 2 / Math.PI).toFixed(4)} Hz)  k = ${f.k.toFixed(4)}  order ${a.order}`);
  return f;
};
console.log('\nBAH plane, Mach 0.2, velocity sweep 30..450 m/s at rho = 1.225 (the Nastran deck\'s subcase 2)');
const a = show('non-Padé', res.nonpade);
const b = show('p-k', res.pk);
if (a && b) console.log(`difference ${(100 * (a.velocity - b.velocity) / b.velocity).toFixed(2)} % in V`);
console.log(`\nThe data set is in ${out}. Try: ${path.relative(process.cwd(), bin)} analyze ${path.relative(process.cwd(), out)} --mach 0.2`);
if (!fs.existsSync(path.join(root, 'www', 'index.html'))) {
  console.log('The browser page is not built yet (it is the next open issue); this command runs the command line.');
}
