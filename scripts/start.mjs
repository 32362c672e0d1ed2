// `npm start`: install what is missing, build the page into dist/, serve it on localhost and
// open it on the default example (the BAH plane, real Nastran data, Mach 0.2).
// Port: --port N or PORT=N (default 8080; the next free port when taken).
import { spawn } from 'node:child_process';
import { build } from './build.mjs';
import { serve } from './serve.mjs';
import { ensureNpm } from './lib.mjs';

ensureNpm();
const dist = build();
const arg = process.argv.indexOf('--port');
let port = Number(arg > 0 ? process.argv[arg + 1] : process.env.PORT || 8080);
let s;
for (let tries = 0; ; tries++) {
  try { s = await serve(dist, port); break; } catch (e) {
    if (e.code !== 'EADDRINUSE' || tries > 20) throw e;
    port += 1;
  }
}
console.log(`\nflutterlab is served at ${s.url}  (Ctrl+C stops it)`);
const opener = process.platform === 'darwin' ? 'open' : process.platform === 'win32' ? 'start' : 'xdg-open';
if (process.env.DISPLAY || process.env.WAYLAND_DISPLAY || process.platform !== 'linux') {
  const child = spawn(opener, [s.url], { stdio: 'ignore', detached: true });
  child.on('error', () => console.log(`open ${s.url} in your browser`));
  child.unref();
} else {
  console.log(`no display here: open ${s.url} in a browser`);
}
