// Builds the page into a folder (normally dist/, which is committed and
// embedded in the proctex binary):
//
//   node build.mjs dist           build into dist/
//   node build.mjs --check dist   build into a temporary folder and fail
//                                 unless every file equals dist/ byte for byte
//
// Output: index.html and favicon.svg (copied), app.js (src/main.js and the
// CodeMirror packages, bundled and minified by esbuild), app.css, and
// licenses.txt (the licence of every npm package in the bundle, taken from
// the installed packages, which package-lock.json pins).

import * as esbuild from 'esbuild';
import { mkdtempSync, mkdirSync, readFileSync, writeFileSync, readdirSync, existsSync, rmSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { tmpdir } from 'node:os';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const check = args.includes('--check');
const target = args.find((a) => !a.startsWith('--')) || 'dist';
const outDir = check ? mkdtempSync(join(tmpdir(), 'proctex-web-')) : join(here, target);
mkdirSync(outDir, { recursive: true });

const common = { bundle: true, minify: true, charset: 'utf8', legalComments: 'none', logLevel: 'warning', absWorkingDir: here };
const js = await esbuild.build({
  ...common,
  entryPoints: ['src/main.js'],
  outfile: join(outDir, 'app.js'),
  format: 'iife',
  target: ['es2020'],
  metafile: true,
});
await esbuild.build({ ...common, entryPoints: ['src/style.css'], outfile: join(outDir, 'app.css') });
for (const f of ['index.html', 'favicon.svg']) writeFileSync(join(outDir, f), readFileSync(join(here, 'src', f)));

// The npm packages whose code is in app.js, with their licence texts.
const pkgs = new Set();
for (const input of Object.keys(js.metafile.inputs)) {
  const m = /node_modules\/((?:@[^/]+\/)?[^/]+)\//.exec(input);
  if (m) pkgs.add(m[1]);
}
let lic = 'proctex serve: third-party code in app.js\n\n'
  + 'app.js bundles these npm packages (versions pinned by web/package-lock.json;\n'
  + 'built by web/build.mjs with esbuild). Their licences follow.\n';
for (const name of [...pkgs].sort()) {
  const dir = join(here, 'node_modules', name);
  const meta = JSON.parse(readFileSync(join(dir, 'package.json'), 'utf8'));
  const file = readdirSync(dir).find((f) => /^licen[cs]e(\.|$)/i.test(f));
  const text = file ? readFileSync(join(dir, file), 'utf8').trim() : `(no licence file; package.json says ${meta.license})`;
  lic += `\n${'='.repeat(72)}\n${meta.name} ${meta.version} (${meta.license})\n${'='.repeat(72)}\n\n${text}\n`;
}
writeFileSync(join(outDir, 'licenses.txt'), lic);

if (check) {
  const want = join(here, target);
  const names = readdirSync(outDir).sort();
  const have = existsSync(want) ? readdirSync(want).sort() : [];
  const bad = [];
  for (const n of new Set([...names, ...have])) {
    const a = existsSync(join(outDir, n)) ? readFileSync(join(outDir, n)) : null;
    const b = existsSync(join(want, n)) ? readFileSync(join(want, n)) : null;
    if (!a || !b || !a.equals(b)) bad.push(n);
  }
  rmSync(outDir, { recursive: true, force: true });
  if (bad.length) {
    console.error(`web/${target} differs from a fresh build: ${bad.join(', ')}\nrun \`npm run build\` in web/ and commit the result`);
    process.exit(1);
  }
  console.log(`web/${target} matches a fresh build (${names.length} files)`);
}
