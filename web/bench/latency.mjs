// Edit-to-new-pixels latency of `proctex serve` in headless Chromium.
//
//   node bench/latency.mjs [--bin PATH] [--edits 50] [--size 512] [--threads 2]
//
// For each case: serve the preset, open the page, then make `--edits`
// edits one at a time (select a number in the editor and type a new one, as
// a single input; wait for its picture, pause 150 ms). The page measures
// each edit with the Performance API, from the editor's change to the
// animation frame after the full-size picture of that edit was drawn
// (`performance.measure('edit-to-pixels N')`). Prints p50 / p95 / max per
// case (the full picture, and the first new pixels: the coarse picture when
// one came first) and the server's own time, as JSON and as a Markdown table.
// Not a test: it asserts nothing about time.

import { spawn } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { cpus, loadavg } from 'node:os';
import { chromium } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, '..', '..');
const arg = (name, def) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : def;
};
const bin = arg('bin', [join(repo, 'target', 'release', 'proctex')].find(existsSync));
const edits = Number(arg('edits', 50));
const size = Number(arg('size', 512));
const threads = arg('threads', '2');

// name, preset, the number to edit (a regex with one group), the value of edit i.
const CASES = [
  ['marble', 'marble', /^veins = ([0-9.]+)/m, (i) => (1.1 + 0.001 * (i + 1)).toFixed(3)],
  ['fbm', 'fbm', /^gain = ([0-9.]+)/m, (i) => (0.5 + 0.002 * (i + 1)).toFixed(3)],
  ['wood', 'wood', /^rings = ([0-9.]+)/m, (i) => (12 + 0.01 * (i + 1)).toFixed(2)],
  ['clouds', 'clouds', /^threshold = (-?[0-9.]+)/m, (i) => (-0.05 + 0.001 * (i + 1)).toFixed(3)],
  ['reaction-spots (ramp edit)', 'reaction-spots', /\[0\.6, 80, ([0-9]+), 200\]/, (i) => String(149 - (i % 100))],
  ['reaction-spots (feed edit: new simulation)', 'reaction-spots', /^feed = ([0-9.]+)/m, (i) => (0.03 + 0.0001 * (i + 1)).toFixed(4)],
];

function serve(preset) {
  return new Promise((ok, fail) => {
    const child = spawn(bin, ['serve', preset, '--port', '0', '--threads', threads], { stdio: ['ignore', 'pipe', 'ignore'] });
    process.on('exit', () => child.kill('SIGTERM'));
    let out = '';
    child.stdout.on('data', (d) => {
      out += d;
      const m = /(http:\/\/\S+)/.exec(out);
      if (m) ok({ url: m[1], stop: () => child.kill('SIGTERM') });
    });
    child.on('exit', (c) => fail(new Error(`serve exited ${c}`)));
  });
}

const pct = (xs, p) => {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.ceil((p / 100) * s.length) - 1)];
};

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const results = [];
for (const [name, preset, re, value] of CASES) {
  const srv = await serve(preset);
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  page.on('pageerror', (e) => console.error('pageerror', e.message));
  await page.goto(srv.url);
  await page.selectOption('#size', String(size));
  await page.waitForFunction(() => window.__proctex && window.__proctex.lastFrame && !window.__proctex.lastFrame.coarse, null, { timeout: 60000 });
  // Warm up: the first edit compiles what the page never showed yet.
  for (let i = -3; i < edits; i++) {
    const before = await page.evaluate(() => window.__proctex.metrics.length);
    await page.evaluate(([src, v]) => {
      const view = window.__proctex.editor;
      const doc = view.state.doc.toString();
      const m = new RegExp(src, 'm').exec(doc);
      const from = m.index + m[0].indexOf(m[1]);
      view.focus();
      view.dispatch({ selection: { anchor: from, head: from + m[1].length } });
    }, [re.source, null]);
    await page.keyboard.insertText(value(i < 0 ? edits + 4 + i : i));
    await page.waitForFunction((n) => window.__proctex.metrics.length > n, before, { timeout: 20000 }).catch(async (e) => { console.error(name, i, await page.evaluate(() => JSON.stringify({ m: window.__proctex.metrics.length, f: window.__proctex.lastFrame, g: window.__proctex.state.rgen, t: window.__proctex.text().slice(0, 400) }))); throw e; });
    await page.waitForTimeout(150);
  }
  const m = await page.evaluate(() => window.__proctex.metrics);
  const runs = m.slice(-edits);
  const ms = runs.map((r) => r.ms);
  const first = runs.map((r) => r.first);
  const server = runs.map((r) => r.server);
  results.push({
    case: name,
    edits: runs.length,
    p50: +pct(ms, 50).toFixed(1),
    p95: +pct(ms, 95).toFixed(1),
    max: +Math.max(...ms).toFixed(1),
    first_p50: +pct(first, 50).toFixed(1),
    first_p95: +pct(first, 95).toFixed(1),
    server_p50: +pct(server, 50).toFixed(1),
    coarse_first: runs.filter((r) => r.coarse).length,
    // Medians of where the time went (see recordFull in src/main.js).
    phases_p50: Object.fromEntries(['send', 'trip', 'draw', 'rest'].map((k) => [k, +pct(runs.map((r) => r.phases[k]), 50).toFixed(1)])),
  });
  await page.close();
  srv.stop();
}
await browser.close();
console.log(JSON.stringify({ size, threads, edits, cpus: cpus().length, cpu: cpus()[0].model, loadavg: loadavg(), results }, null, 2));
console.log(`\n| case (${size} px, ${threads} threads, ${edits} edits) | full picture p50 / p95 ms | first new pixels p50 / p95 ms | coarse first | server render p50 ms |\n|---|---|---|---|---|`);
for (const r of results) console.log(`| ${r.case} | ${r.p50} / ${r.p95} | ${r.first_p50} / ${r.first_p95} | ${r.coarse_first}/${r.edits} | ${r.server_p50} |`);
