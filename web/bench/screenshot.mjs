// The screenshot in README.md and docs/serve.md (docs/img/serve.png):
// `proctex serve` on a copy of docs/examples/marble.toml, the mouse over the
// picture so the probe shows a readout.
//
//   node bench/screenshot.mjs [--bin PATH] [--out PATH]

import { spawn } from 'node:child_process';
import { mkdtempSync, copyFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, '..', '..');
const arg = (name, def) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : def;
};
const bin = arg('bin', [join(repo, 'target', 'release', 'proctex'), join(repo, 'target', 'debug', 'proctex')].find(existsSync));
const out = arg('out', join(repo, 'docs', 'img', 'serve.png'));

const dir = mkdtempSync(join(tmpdir(), 'proctex-shot-'));
copyFileSync(join(repo, 'docs', 'examples', 'marble.toml'), join(dir, 'marble.toml'));
const child = spawn(bin, ['serve', 'marble.toml', '--port', '0'], { cwd: dir, stdio: ['ignore', 'pipe', 'ignore'] });
process.on('exit', () => child.kill('SIGTERM'));
const url = await new Promise((ok) => {
  let s = '';
  child.stdout.on('data', (d) => {
    s += d;
    const m = /(http:\/\/\S+)/.exec(s);
    if (m) ok(m[1]);
  });
});
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
await page.goto(url);
await page.waitForFunction(() => window.__proctex && window.__proctex.lastFrame && !window.__proctex.lastFrame.coarse, null, { timeout: 60000 });
const box = await page.locator('#canvas').boundingBox();
await page.mouse.move(box.x + box.width * 0.62, box.y + box.height * 0.41);
await page.waitForFunction(() => /pixel \(/.test(document.getElementById('probe').textContent), null, { timeout: 30000 });
await page.screenshot({ path: out });
await browser.close();
console.log(`wrote ${out}`);
process.exit(0);
