// Shared pieces of the browser tests: the proctex binary, a served folder,
// headless Chromium (Debian's, driven by playwright-core) and waits.

import { spawn, execFileSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, existsSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
export const repo = resolve(here, '..', '..');
export const screens = join(here, 'screens');
mkdirSync(screens, { recursive: true });

// The binary under test: $PROCTEX_BIN, else the workspace's build.
export function binary() {
  const candidates = [
    process.env.PROCTEX_BIN,
    process.env.CARGO_TARGET_DIR && join(process.env.CARGO_TARGET_DIR, 'debug', 'proctex'),
    join(repo, 'target', 'debug', 'proctex'),
  ].filter(Boolean);
  const bin = candidates.find((p) => existsSync(p));
  if (!bin) throw new Error(`no proctex binary (tried ${candidates.join(', ')}); build it or set PROCTEX_BIN`);
  return bin;
}

export function chromiumPath() {
  const p = process.env.CHROMIUM || '/usr/bin/chromium';
  if (!existsSync(p)) {
    throw new Error(`no Chromium at ${p}: install Debian's chromium (apt-get install chromium) or set CHROMIUM`);
  }
  return p;
}

// Why the browser tests cannot run (no Chromium), or null.
export function missingBrowser() {
  try {
    chromiumPath();
    return null;
  } catch (e) {
    return e.message;
  }
}

export async function launch() {
  return chromium.launch({
    executablePath: chromiumPath(),
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
    ],
    // Playwright starts Chromium with a fresh temporary profile of its own
    // (it refuses a --user-data-dir argument).
  });
}

// A fresh folder holding `files` ({ name: text }).
export function folder(files) {
  const dir = mkdtempSync(join(tmpdir(), 'proctex-e2e-'));
  for (const [name, text] of Object.entries(files)) writeFileSync(join(dir, name), text);
  return dir;
}

export function example(name) {
  return readFileSync(join(repo, 'docs', 'examples', name), 'utf8');
}

// Starts `proctex serve ARGS --port 0` in `cwd`; resolves to { url, stop }.
export function serve(args, cwd) {
  return new Promise((ok, fail) => {
    const child = spawn(binary(), ['serve', ...args, '--port', '0'], { cwd, stdio: ['ignore', 'pipe', 'inherit'] });
    let out = '';
    const timer = setTimeout(() => fail(new Error(`proctex serve printed no URL: ${out}`)), 20000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = /(http:\/\/\S+)/.exec(out);
      if (m) {
        clearTimeout(timer);
        ok({ url: m[1], stop: () => child.kill('SIGTERM') });
      }
    });
    child.on('exit', (code) => fail(new Error(`proctex serve exited with ${code}: ${out}`)));
  });
}

export function bake(cwd, args) {
  execFileSync(binary(), args, { cwd, stdio: ['ignore', 'ignore', 'inherit'] });
}

// Opens the page and waits for its first full preview.
export async function open(browser, url) {
  const context = await browser.newContext({ viewport: { width: 1440, height: 900 }, acceptDownloads: true });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  // Script errors only: a 422 (an invalid description, a render over the
  // time limit) or a 409 (a superseded preview) is the API working.
  page.on('console', (m) => { if (m.type() === 'error' && !m.text().startsWith('Failed to load resource')) errors.push(m.text()); });
  // Works offline: every request the page makes goes to the server itself
  // (downloads and images built in the page are blob: and data: URLs).
  const origin = new URL(url).origin;
  const external = [];
  page.on('request', (r) => {
    const u = r.url();
    if (!u.startsWith(`${origin}/`) && !/^(blob|data):/.test(u)) external.push(u);
  });
  await page.goto(url);
  await waitFrame(page, 0);
  return { page, context, errors, external };
}

// Waits for a full (not coarse) frame of a generation after `gen`.
export async function waitFrame(page, gen, view = null) {
  await page.waitForFunction(
    ([g, v]) => {
      const f = window.__proctex && window.__proctex.lastFrame;
      return f && f.gen > g && !f.coarse && (!v || f.view === v);
    },
    [gen, view],
    { timeout: 60000 },
  );
  return page.evaluate(() => window.__proctex.lastFrame);
}

export async function lastGen(page) {
  return page.evaluate(() => window.__proctex.state.rgen);
}

// A hash of the canvas pixels (and its size).
export async function canvasHash(page) {
  return page.evaluate(() => {
    const c = document.getElementById('canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let h = 2166136261;
    for (let i = 0; i < d.length; i++) {
      h ^= d[i];
      h = Math.imul(h, 16777619);
    }
    return { width: c.width, height: c.height, hash: h >>> 0 };
  });
}

export async function editorText(page) {
  return page.evaluate(() => window.__proctex.text());
}

// Clicks at the end of the first editor line containing `needle`.
export async function clickLine(page, needle) {
  const line = page.locator('.cm-line', { hasText: needle }).first();
  await line.click({ position: { x: 4, y: 6 } });
  await page.keyboard.press('End');
}

export async function shot(page, name) {
  await page.screenshot({ path: join(screens, `${name}.png`) });
}
