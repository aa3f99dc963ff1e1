// Bundles the console page with esbuild's JS API, offline and deterministically:
//   node build.mjs --out DIR   -> DIR/index.html, DIR/console.js, DIR/console.css and the
//                                 files of public/ (favicon.svg)
// Needs the packages of package-lock.json in ./node_modules (`npm ci`); fetches nothing.
import { build } from 'esbuild';
import { copyFile, mkdir, readdir } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));

function fail(message) {
  console.error(`build.mjs: ${message}`);
  process.exit(2);
}

const argv = process.argv.slice(2);
const outFlag = argv.indexOf('--out');
if (outFlag < 0 || !argv[outFlag + 1]) {
  fail('usage: node build.mjs --out DIR');
}
const out = path.resolve(argv[outFlag + 1]);
if (out === here) {
  fail('--out must not be the source folder (its console.css would be overwritten)');
}
await mkdir(out, { recursive: true });
await build({
  absWorkingDir: here,
  entryPoints: { console: 'src/main.js' },
  outdir: out,
  bundle: true,
  minify: true,
  format: 'iife',
  target: ['es2020', 'chrome100', 'firefox100', 'safari15'],
  legalComments: 'eof',
  sourcemap: false,
  charset: 'utf8',
  logLevel: 'warning',
  loader: { '.svg': 'dataurl', '.png': 'dataurl', '.woff2': 'dataurl' },
});
await copyFile(path.join(here, 'index.html'), path.join(out, 'index.html'));
for (const name of (await readdir(path.join(here, 'public'))).sort()) {
  await copyFile(path.join(here, 'public', name), path.join(out, name));
}
