// Opening data: the samples (fetched from data/), a dropped or picked JSON file, or a Nastran
// set (the deck with its INCLUDE files, the .op4, the .f06). The live worker opens it; what
// was open stays when it fails.
import { classify } from './nastran-set.js';

export async function fetchSample(file) {
  const res = await fetch(`data/${file}`);
  if (!res.ok) throw new Error(`data/${file}: HTTP ${res.status}`);
  return res.text();
}

/** The source to open from a list of files (checked against the file limit first), or throws. */
export async function sourceOfFiles(list, maxBytes) {
  const big = Array.from(list).find((f) => f.size > maxBytes);
  if (big) throw new Error(`${big.name}: larger than the limit of ${maxBytes / 2 ** 20} MB for one file`);
  const files = await Promise.all(Array.from(list, async (f) => ({ name: f.name, text: await f.text() })));
  const c = classify(files);
  if (c.kind === 'error') throw new Error(c.message);
  if (c.kind === 'json') return { kind: 'json', text: c.file.text, name: c.file.name };
  return { kind: 'nastran', map: c.map, bdf: c.bdf, op4: c.op4, f06: c.f06 };
}
