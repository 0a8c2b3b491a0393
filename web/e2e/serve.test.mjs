// The page in headless Chromium against the real `proctex serve`: typing,
// errors, the panel, the views, export, presets and the watched file.
// Screenshots of every step go to web/e2e/screens/.

import { test as nodeTest, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import {
  launch, folder, example, serve, bake, open, waitFrame, lastGen, canvasHash,
  editorText, clickLine, shot, missingBrowser,
} from './helpers.mjs';

// Without Chromium every test is skipped, loudly, on a developer's
// machine; CI (.ci/run) installs Chromium and sets PROCTEX_REQUIRE_BROWSER,
// so there a missing browser fails the run instead.
const noBrowser = missingBrowser();
if (noBrowser && process.env.PROCTEX_REQUIRE_BROWSER) {
  throw new Error(`the browser tests must run here (PROCTEX_REQUIRE_BROWSER is set): ${noBrowser}`);
}
const test = noBrowser ? (name, fn) => nodeTest(name, { skip: noBrowser }, fn) : nodeTest;
if (noBrowser) {
  const bar = '='.repeat(78);
  console.error(`${bar}\nSKIPPED: the browser tests of proctex serve did not run.\n${noBrowser}\n${bar}`);
}

let browser;
let dir;
let server;
const marble = example('marble.toml');

before(async () => {
  if (!noBrowser) browser = await launch();
});

after(async () => {
  if (server) server.stop();
  if (browser) await browser.close();
});

async function fresh(files = { 'marble.toml': marble }, args = ['marble.toml']) {
  if (server) server.stop();
  dir = folder(files);
  server = await serve(args, dir);
  return open(browser, server.url);
}

test('typing an edit changes the preview pixels', async () => {
  const { page, errors, external } = await fresh();
  await shot(page, '01-start');
  const before = await canvasHash(page);
  assert.equal(before.width, 512);
  const gen = await lastGen(page);
  await clickLine(page, 'octaves = 6');
  await page.keyboard.press('Backspace');
  await page.keyboard.type('2');
  await waitFrame(page, gen);
  const afterEdit = await canvasHash(page);
  assert.notEqual(afterEdit.hash, before.hash, 'the picture changed');
  assert.match(await editorText(page), /octaves = 2/);
  assert.equal(await page.isVisible('#dirty'), true, 'unsaved edits are marked');
  await shot(page, '02-edit');
  assert.deepEqual(errors, []);
  assert.deepEqual(external, [], 'nothing is fetched from anywhere but the server');
});

test('a typo shows the error at its line and keeps the last good picture', async () => {
  const { page } = await fresh();
  const good = await canvasHash(page);
  const lines = (await editorText(page)).split('\n');
  const lineNo = lines.findIndex((l) => l.startsWith('frequency')) + 1;
  await clickLine(page, 'frequency = 0.7');
  await page.keyboard.press('Home');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('Delete'); // frequency -> frequncy
  const item = page.locator('#problems li[data-line]');
  await item.first().waitFor({ timeout: 30000 });
  assert.equal(await item.count(), 1);
  assert.equal(await item.first().getAttribute('data-line'), String(lineNo));
  assert.match(await item.first().textContent(), new RegExp(`^${lineNo}:1`));
  assert.match(await item.first().textContent(), /unknown key `frequncy`/);
  assert.match(await item.first().textContent(), /did you mean `frequency`\?/);
  // The underline covers the misspelt key.
  const underline = page.locator('.cm-lintRange-error');
  await underline.first().waitFor();
  assert.equal(await underline.first().textContent(), 'frequncy');
  assert.equal(await page.isVisible('#stale'), true);
  assert.equal((await canvasHash(page)).hash, good.hash, 'the last good picture stays');
  await shot(page, '03-typo');
  // Clicking the problem selects the span.
  await item.first().click();
  const sel = await page.evaluate(() => {
    const v = window.__proctex.editor;
    const r = v.state.selection.main;
    return v.state.sliceDoc(r.from, r.to);
  });
  assert.equal(sel, 'frequncy');
  // Undo: the problems go away and a new picture comes.
  const gen = await lastGen(page);
  await page.keyboard.press('Control+z');
  await waitFrame(page, gen);
  await page.locator('#problems li.ok').waitFor();
  assert.equal(await page.isVisible('#stale'), false);
});

test('moving a slider rewrites that value in the text and nothing else', async () => {
  const { page } = await fresh();
  const before = await editorText(page);
  const row = page.locator('.node', { has: page.locator('.head .name', { hasText: /^turb$/ }) })
    .locator('.param', { has: page.locator('.label', { hasText: /^octaves$/ }) });
  const slider = row.locator('input[type=range]');
  const gen = await lastGen(page);
  await slider.focus();
  await page.keyboard.press('ArrowRight');
  await waitFrame(page, gen);
  const after = await editorText(page);
  const changed = before.split('\n').map((l, i) => [l, after.split('\n')[i]]).filter(([a, b]) => a !== b);
  assert.deepEqual(changed, [['octaves = 6', 'octaves = 7']]);
  assert.equal(await row.locator('input[type=number]').inputValue(), '7');
  await shot(page, '04-slider');
  // A parameter left at its default is added to its node.
  const gainRow = page.locator('.node', { has: page.locator('.head .name', { hasText: /^turb$/ }) })
    .locator('.param', { has: page.locator('.label', { hasText: /^gain$/ }) });
  const box = gainRow.locator('input[type=number]');
  await box.fill('0.4');
  await box.press('Tab');
  await page.waitForFunction(() => /octaves = 7\ngain = 0.4\n/.test(window.__proctex.text()));
  assert.match(await editorText(page), /\n# Turb: 6 octaves of \|Perlin noise\| in 3D\.\n/, 'comments survive');
});

test('an open end of a range is never a slider value; a choice is a drop-down', async () => {
  const { page, errors } = await fresh();
  const param = (node, name) => page.locator('.node', { has: page.locator('.head .name', { hasText: new RegExp(`^${node}$`) }) })
    .locator('.param', { has: page.locator('.label', { hasText: new RegExp(`^${name}$`) }) });
  // gain is in (0, 1]: the slider's left end is one step inside.
  const gain = param('turb', 'gain').locator('input[type=range]');
  assert.equal(Number(await gain.getAttribute('min')) > 0, true);
  let gen = await lastGen(page);
  await gain.focus();
  await page.keyboard.press('Home');
  await waitFrame(page, gen);
  const g = Number(/\ngain = ([0-9.e-]+)\n/.exec(await editorText(page))[1]);
  assert.ok(g > 0 && g < 0.01, `gain = ${g}`);
  assert.equal(await page.locator('#problems li[data-line]').count(), 0, 'a valid value');
  // lacunarity is in (1, 16]: likewise above 1.
  const lac = param('turb', 'lacunarity').locator('input[type=range]');
  assert.ok(Number(await lac.getAttribute('min')) > 1);
  // The hover doc and the label give the range as `proctex nodes` does.
  const specs = await page.evaluate(async () => (await (await fetch('/api/nodes')).json()));
  const kind = specs.find((s) => s.name === 'turbulence').params.find((p) => p.name === 'gain').kind;
  assert.deepEqual([kind.range, kind.min_open, kind.max_open], ['(0, 1]', true, false]);
  // A choice: the drop-down lists the options and rewrites the value.
  const before = await editorText(page);
  const sel = param('marble', 'space').locator('select');
  const options = specs.find((s) => s.name === 'ramp').params.find((p) => p.name === 'space').kind.options;
  assert.deepEqual(await sel.evaluate((s) => [...s.options].map((o) => o.value)), options);
  assert.equal(await sel.inputValue(), 'srgb8');
  gen = await lastGen(page);
  await sel.selectOption('linear');
  await waitFrame(page, gen);
  const after = await editorText(page);
  const changed = before.split('\n').map((l, i) => [l, after.split('\n')[i]]).filter(([a, b]) => a !== b);
  assert.deepEqual(changed, [['space = "srgb8"', 'space = "linear"']]);
  // The sRGB-8 stops (up to 250) read as linear values: the histogram
  // warns that a PNG would clip them.
  assert.match(await page.textContent('#hist-text'), /⚠ 100\.0% of pixels lie outside \[0, 1\]: an 8- or 16-bit PNG clips them/);
  await shot(page, '04b-choice');
  assert.deepEqual(errors, []);
});

test('a slow preview shows a 128 px picture first, then the full one', async () => {
  const { page } = await fresh();
  const edit = async (from, to) => {
    await clickLine(page, from);
    await page.keyboard.press('Backspace');
    await page.keyboard.type(to.slice(-1));
  };
  // As if the last full picture had taken 1 s: the next edit asks for
  // 128 px first.
  await page.evaluate(() => { window.__proctex.state.lastFullMs = 1000; });
  let gen = await lastGen(page);
  await edit('octaves = 6', 'octaves = 5');
  await waitFrame(page, gen);
  let log = await page.evaluate((g) => window.__proctex.state.frameLog.filter((f) => f.gen > g), gen);
  assert.deepEqual(log.map((f) => [f.width, f.coarse]), [[128, true], [512, false]]);
  assert.equal(new Set(log.map((f) => f.gen)).size, 1, 'both pictures belong to one edit');
  // As if it had been fast: the full picture only.
  await page.evaluate(() => { window.__proctex.state.lastFullMs = 1; });
  gen = await lastGen(page);
  await edit('octaves = 5', 'octaves = 4');
  await waitFrame(page, gen);
  log = await page.evaluate((g) => window.__proctex.state.frameLog.filter((f) => f.gen > g), gen);
  assert.deepEqual(log.map((f) => [f.width, f.coarse]), [[512, false]]);
});

test('seed, size, scale and tileable change the picture and the command line', async () => {
  const { page, errors } = await fresh();
  const start = await canvasHash(page);
  let gen = await lastGen(page);
  await page.selectOption('#size', '256');
  let f = await waitFrame(page, gen);
  assert.deepEqual([f.width, f.height], [256, 256]);
  const small = await canvasHash(page);
  assert.equal(small.width, 256);
  for (const [id, value] of [['#seed', '9'], ['#scale', '8']]) {
    const was = await canvasHash(page);
    gen = await lastGen(page);
    await page.fill(id, value);
    await page.locator(id).dispatchEvent('change');
    await waitFrame(page, gen);
    // The frame waited for may be the previous edit's full picture (it
    // follows its coarse one), so give the new picture up to 10 s to land.
    let now = await canvasHash(page);
    for (let i = 0; i < 100 && now.hash === was.hash; i++) {
      await page.waitForTimeout(100);
      now = await canvasHash(page);
    }
    assert.notEqual(now.hash, was.hash, `${id} ${value} changes the picture`);
  }
  // marble cannot tile (a plane distance grows without bound): checking
  // Tileable gives bake's --tileable problems, at their lines.
  await page.check('#tileable');
  await page.waitForFunction(() => /--tileable: this node cannot be periodic/.test(document.getElementById('problems').textContent));
  assert.equal(await page.isVisible('#stale'), true);
  await page.click('#open-export');
  const want = 'proctex bake marble.toml -o marble.png --size 256x256 --seed 9 --scale 8 --tileable';
  await page.waitForFunction((w) => document.getElementById('export-cmd').textContent === w, want);
  assert.notEqual(small.hash, start.hash);
  assert.deepEqual(errors, []);
});

test('the tiled view repeats the picture 2x2', async () => {
  const { page } = await fresh();
  await page.check('#tiled');
  const q = await page.evaluate(() => {
    const c = document.getElementById('canvas');
    const g = c.getContext('2d');
    const w = c.width / 2;
    const h = c.height / 2;
    const at = (x, y) => Array.from(g.getImageData(x, y, w, h).data);
    const a = at(0, 0);
    return { width: c.width, height: c.height, same: [at(w, 0), at(0, h), at(w, h)].every((b) => b.every((v, i) => v === a[i])) };
  });
  assert.equal(q.width, 1024);
  assert.equal(q.height, 1024);
  assert.equal(q.same, true);
  await shot(page, '05-tiled');
  await page.uncheck('#tiled');
  assert.equal((await canvasHash(page)).width, 512);
});

test('an exported PNG equals the file proctex bake writes', async () => {
  const { page } = await fresh();
  await page.click('#open-export');
  await page.waitForFunction(() => document.getElementById('export-cmd').textContent.length > 0);
  const cmd = await page.textContent('#export-cmd');
  assert.equal(cmd, 'proctex bake marble.toml -o marble.png --size 512x512');
  await shot(page, '06-export');
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-go')]);
  assert.equal(download.suggestedFilename(), 'marble.png');
  const got = join(dir, 'downloaded.png');
  await download.saveAs(got);
  bake(dir, ['bake', 'marble.toml', '-o', 'baked.png', '--size', '512x512', '-q']);
  assert.ok(readFileSync(got).equals(readFileSync(join(dir, 'baked.png'))), 'the download is byte for byte the bake');
  // 16-bit, a seed and the height output: still the bake's bytes.
  await page.keyboard.press('Escape');
  await page.fill('#seed', '5');
  const gen = await lastGen(page);
  await page.locator('#seed').dispatchEvent('change');
  await waitFrame(page, gen);
  await page.selectOption('#output', 'height');
  await waitFrame(page, gen + 1);
  await page.click('#open-export');
  await page.check('input[name=kind][value=png16]');
  const want = 'proctex bake marble.toml -o marble-height.png --size 512x512 --seed 5 --output-name height';
  await page.waitForFunction((w) => document.getElementById('export-cmd').textContent === w, want);
  const [d2] = await Promise.all([page.waitForEvent('download'), page.click('#export-go')]);
  await d2.saveAs(join(dir, 'downloaded16.png'));
  bake(dir, ['bake', 'marble.toml', '-o', 'baked16.png', '--size', '512x512', '--seed', '5', '--output-name', 'height', '-q']);
  assert.ok(readFileSync(join(dir, 'downloaded16.png')).equals(readFileSync(join(dir, 'baked16.png'))));
});

test('EXR, NPY and normal-map downloads equal what the shown command writes', async () => {
  const { page } = await fresh();
  const gen = await lastGen(page);
  await page.selectOption('#size', '128');
  await waitFrame(page, gen);
  await page.click('#open-export');
  for (const kind of ['exr', 'npy', 'normal']) {
    await page.check(`input[name=kind][value=${kind}]`);
    const prefix = kind === 'normal' ? 'proctex normalmap marble.toml -o' : 'proctex bake marble.toml -o';
    await page.waitForFunction(([p, k]) => {
      const c = document.getElementById('export-cmd').textContent;
      return c.startsWith(p) && (k === 'normal' || c.includes(`.${k} `));
    }, [prefix, kind]);
    const cmd = (await page.textContent('#export-cmd')).split(' ');
    const [d] = await Promise.all([page.waitForEvent('download'), page.click('#export-go')]);
    const got = join(dir, `downloaded-${kind}`);
    await d.saveAs(got);
    // Run the command line as shown (plain words here: no quoting needed),
    // writing to another name.
    const args = cmd.slice(1);
    const out = args.indexOf('-o') + 1;
    const name = args[out];
    args[out] = `cmd-${name}`;
    assert.equal(d.suggestedFilename(), name);
    bake(dir, [...args, '-q']);
    assert.ok(readFileSync(got).equals(readFileSync(join(dir, `cmd-${name}`))), `${kind}: ${cmd.join(' ')}`);
  }
});

test('an edit saved by another editor reloads the page; with unsaved edits it asks', async () => {
  const { page } = await fresh();
  const file = join(dir, 'marble.toml');
  let gen = await lastGen(page);
  const before = await canvasHash(page);
  writeFileSync(file, marble.replace('octaves = 6', 'octaves = 3'));
  await page.waitForFunction(() => /octaves = 3/.test(window.__proctex.text()), null, { timeout: 30000 });
  await waitFrame(page, gen);
  assert.notEqual((await canvasHash(page)).hash, before.hash, 'the preview follows the file');
  assert.equal(await page.isVisible('#dirty'), false, 'a reload leaves no unsaved edits');
  assert.equal(await page.isVisible('#banner'), false);
  await shot(page, '07-reloaded');
  // Now with an unsaved edit in the browser.
  await clickLine(page, 'octaves = 3');
  await page.keyboard.type('  # mine');
  writeFileSync(file, marble.replace('octaves = 6', 'octaves = 4'));
  await page.locator('#banner').waitFor({ timeout: 30000 });
  assert.match(await page.textContent('#banner-text'), /changed on disk, and the editor has unsaved edits/);
  assert.equal(await page.isVisible('#banner-load'), true);
  assert.equal(await page.isVisible('#banner-keep'), true);
  assert.match(await editorText(page), /octaves = 3  # mine/, 'the browser copy is kept until the user chooses');
  await shot(page, '08-conflict');
  // Keep mine, then Save overwrites the file deliberately.
  await page.click('#banner-keep');
  await page.keyboard.press('Control+s');
  await page.waitForFunction(() => document.getElementById('dirty').hidden);
  assert.equal(readFileSync(file, 'utf8'), await editorText(page));
  // Load the disk version after another external edit.
  await clickLine(page, 'octaves = 3');
  await page.keyboard.type('!');
  writeFileSync(file, marble.replace('octaves = 6', 'octaves = 5'));
  await page.locator('#banner').waitFor({ timeout: 30000 });
  gen = await lastGen(page);
  await page.click('#banner-load');
  assert.equal(await editorText(page), marble.replace('octaves = 6', 'octaves = 5'));
  await waitFrame(page, gen);
});

test('a save is refused when the file changed underneath, and the file is kept', async () => {
  const { page } = await fresh();
  const file = join(dir, 'marble.toml');
  await clickLine(page, 'octaves = 6');
  await page.keyboard.type(' # edited');
  // Change the file and save at once, before the page's next poll sees it.
  writeFileSync(file, '# replaced\n' + marble);
  await page.keyboard.press('Control+s');
  await page.locator('#banner').waitFor({ timeout: 30000 });
  assert.match(await page.textContent('#banner-text'), /changed on disk/);
  assert.equal(readFileSync(file, 'utf8'), '# replaced\n' + marble);
});

test('presets open in the editor from the browser with thumbnails', async () => {
  const { page } = await fresh({}, ['wood']);
  await page.click('#open-presets');
  const card = page.locator('.preset[data-name=fbm]');
  await card.waitFor();
  await page.waitForFunction(() => {
    const imgs = [...document.querySelectorAll('#preset-grid img')].slice(0, 6);
    return imgs.length === 6 && imgs.every((i) => i.complete && i.naturalWidth === 96);
  }, null, { timeout: 60000 });
  await shot(page, '09-presets');
  const gen = await lastGen(page);
  await card.click();
  const fbm = await page.evaluate(async () => (await (await fetch('/api/presets/fbm')).json()).text);
  assert.equal(await editorText(page), fbm);
  await waitFrame(page, gen);
  await page.click('#open-export');
  await page.waitForFunction(() => /proctex bake fbm/.test(document.getElementById('export-cmd').textContent));
});

test('views: height, normal map, probe, spectrum and 3D', async () => {
  const { page, errors, external } = await fresh();
  let gen = await lastGen(page);
  await page.click('[data-view=height]');
  await waitFrame(page, gen);
  // The probe: value and gradient under the cursor.
  const box = await page.locator('#canvas').boundingBox();
  await page.mouse.move(box.x + box.width * 0.3, box.y + box.height * 0.6);
  await page.waitForFunction(() => /∇/.test(document.getElementById('probe').textContent), null, { timeout: 30000 });
  assert.match(await page.textContent('#probe'), /pixel \(\d+, \d+\)/);
  assert.match(await page.textContent('#hist-text'), /height/);
  await shot(page, '10-height-probe');
  gen = await lastGen(page);
  await page.click('[data-view=normal]');
  await waitFrame(page, gen);
  await shot(page, '11-normal');
  gen = await lastGen(page);
  await page.click('[data-view=spectrum]');
  await waitFrame(page, gen, 'spectrum');
  assert.equal(await page.isVisible('#profile'), true);
  assert.match(await page.textContent('#probe'), /peak at/);
  await shot(page, '12-spectrum');
  gen = await lastGen(page);
  await page.click('[data-view="3d"]');
  const f = await waitFrame(page, gen, '3d');
  // 480 px, unless the machine is so slow that the last passes would not
  // fit in the time limit (then they are skipped, and say so).
  assert.ok(f.width === 480 || (f.skipped && f.width >= 120), JSON.stringify(f));
  await shot(page, '13-3d-sphere');
  gen = await lastGen(page);
  await page.selectOption('#shape', 'cube');
  await page.selectOption('#mapping', 'solid');
  await waitFrame(page, gen + 1, '3d');
  await shot(page, '14-3d-cube');
  assert.deepEqual(errors, []);
  assert.deepEqual(external, []);
});

test('an image node reads, and shows, files from the folder only', async () => {
  const text = 'version = 1\noutput = "i"\n\n[nodes.i]\ntype = "image"\npath = "stone.png"\nfilter = "nearest"\n';
  if (server) server.stop();
  dir = folder({ 'tex.toml': text });
  bake(dir, ['bake', 'checker', '-o', 'stone.png', '--size', '16', '-q']);
  server = await serve(['tex.toml'], dir);
  const { page } = await open(browser, server.url);
  const thumb = page.locator('.param .file-thumb');
  await page.waitForFunction(() => {
    const i = document.querySelector('.param .file-thumb');
    return i && i.complete && i.naturalWidth === 16;
  }, null, { timeout: 30000 });
  assert.equal(await thumb.count(), 1);
  await shot(page, '15-image-node');
  // A path out of the folder is a problem at its line, and nothing is read.
  await clickLine(page, 'path = "stone.png"');
  for (let k = 0; k < '"stone.png"'.length; k++) await page.keyboard.press('Backspace');
  await page.keyboard.type('"../stone.png"');
  const item = page.locator('#problems li[data-line]');
  await item.first().waitFor({ timeout: 30000 });
  assert.equal(await item.first().getAttribute('data-line'), '6');
  assert.match(await item.first().textContent(), /leaves the description's folder/);
});

test('the editor completes node types and keys and shows parameter docs', async () => {
  const { page } = await fresh();
  await clickLine(page, 'octaves = 6');
  await page.keyboard.press('Enter');
  await page.keyboard.type('lacu');
  const option = page.locator('.cm-tooltip-autocomplete li');
  await option.first().waitFor({ timeout: 10000 });
  assert.match(await option.first().textContent(), /^lacunarity/);
  // CodeMirror ignores Enter for 75 ms after typing (no accidental accept).
  await page.waitForTimeout(300);
  await page.keyboard.press('Enter');
  assert.match(await editorText(page), /\nlacunarity = \n/);
  await page.keyboard.press('Control+z');
  await page.keyboard.press('Control+z');
  // Node types after `type = "`.
  await clickLine(page, 'type = "turbulence"');
  for (let k = 0; k < 'turbulence"'.length; k++) await page.keyboard.press('Backspace');
  await page.keyboard.type('ridg');
  await option.first().waitFor({ timeout: 10000 });
  assert.match(await option.first().textContent(), /^ridged/);
  await page.keyboard.press('Escape');
  // The doc of a key under the mouse (the text put back first).
  while (!/type = "turbulence"/.test(await editorText(page))) await page.keyboard.press('Control+z');
  const at = await page.evaluate(() => {
    const v = window.__proctex.editor;
    const i = v.state.doc.toString().indexOf('space = "srgb8"') + 2;
    v.dispatch({ selection: { anchor: i }, scrollIntoView: true });
    const c = v.coordsAtPos(i);
    return { x: c.left + 1, y: (c.top + c.bottom) / 2 };
  });
  await page.mouse.move(at.x - 20, at.y);
  await page.mouse.move(at.x, at.y, { steps: 4 });
  const doc = page.locator('.cm-param-doc');
  await doc.waitFor({ timeout: 10000 });
  assert.match(await doc.textContent(), /^space one of /);
  await shot(page, '16-editor-help');
  // A number's range as `proctex nodes` prints it.
  const at2 = await page.evaluate(() => {
    const v = window.__proctex.editor;
    const i = v.state.doc.toString().indexOf('frequency = 0.7') + 2;
    const c = v.coordsAtPos(i);
    return { x: c.left + 1, y: (c.top + c.bottom) / 2 };
  });
  await page.mouse.move(at2.x - 20, at2.y + 40);
  await page.waitForFunction(() => !document.querySelector('.cm-param-doc'), null, { timeout: 10000 });
  await page.mouse.move(at2.x, at2.y, { steps: 4 });
  await page.waitForFunction(() => /^frequency /.test((document.querySelector('.cm-param-doc') || {}).textContent || ''), null, { timeout: 10000 });
  assert.match(await doc.textContent(), /^frequency number in \[1e-6, 1000000\], or a scalar node; default 1/);
});
