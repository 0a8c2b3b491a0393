// proctex serve: the page. Wires the editor, the preview pipeline, the
// views, the parameter panel, presets, export and the watched file.
//
// The preview pipeline: every edit (or option change) takes a new request
// generation and starts at once; the server cancels the older computation
// of the same kind between rows, and the page drops any late answer. A
// coarse 128 px picture comes first when the last full preview took longer
// than FAST_MS, then the full one. While the text is invalid the last good
// picture stays, marked as stale, and the problems are shown.

import { getJson, postJson, postFrame, postBlob, isAbort } from './api.js';
import { createEditor, showProblems, replaceText, jumpTo } from './editor.js';
import { Stage, drawHistogram, drawProfile, fmt } from './preview.js';
import { Panel } from './panel.js';

const $ = (id) => document.getElementById(id);
const COARSE = 128;
const FAST_MS = 30;
const POLL_MS = 700;

function newSession() {
  if (window.crypto && crypto.randomUUID) return crypto.randomUUID();
  return 's' + Math.random().toString(36).slice(2) + Date.now().toString(36);
}

const S = {
  session: newSession(),
  rgen: 0,
  mode: 'preset',
  name: '',
  file: '',
  disk: null,
  pendingDisk: null,
  baseText: '',
  view: 'output',
  output: '',
  outputs: [],
  tiled: false,
  lastFullMs: null,
  lastEncoding: 'color',
  lastDepth: 8,
  lastSize: [512, 512],
  abort: null,
  editAt: null,
  editTimes: new Map(),
  firstAt: new Map(),
  problemCount: 0,
  metrics: [],
  frames: 0,
  lastFrame: null,
  frameLog: [],
  good: false,
  scheduled: false,
  setBusy: false,
  setQueue: null,
};

let editor = null;
let stage = null;
let panel = null;

// ---- small UI helpers -----------------------------------------------------

let toastTimer = 0;
function toast(msg) {
  const t = $('toast');
  t.textContent = msg;
  t.hidden = false;
  clearTimeout(toastTimer);
  toastTimer = setTimeout(() => { t.hidden = true; }, 2600);
}

function status(msg, err = false) {
  const s = $('status-text');
  s.textContent = msg;
  s.classList.toggle('err', err);
}

function text() {
  return editor.state.doc.toString();
}

function dirty() {
  return text() !== S.baseText;
}

function updateDirty() {
  const d = S.mode === 'file' && dirty();
  $('dirty').hidden = !d;
  $('save').disabled = !d && !(S.disk && S.disk.hash === 'missing');
  document.title = `${d ? '● ' : ''}${S.name} — proctex serve`;
}

function heightOutput() {
  const o = S.outputs.find((x) => x.name === 'height' && x.type === 'scalar') || S.outputs.find((x) => x.type === 'scalar');
  return o ? o.name : null;
}

function size() {
  const n = Number($('size').value);
  return [n, n];
}

function options() {
  const seed = Math.max(0, Math.min(Number.MAX_SAFE_INTEGER, Math.floor(Number($('seed').value) || 0)));
  const sc = $('scale').value.trim();
  const scale = sc === '' ? null : Number(sc);
  return { seed, scale: Number.isFinite(scale) && scale > 0 ? scale : null, tileable: $('tileable').checked };
}

// What the current 2D view asks for: { output, normal }.
function viewTarget() {
  if (S.view === 'height') return { output: heightOutput(), normal: null };
  if (S.view === 'normal') {
    return {
      output: null,
      normal: { height: heightOutput(), strength: Number($('normal-strength').value), convention: $('normal-convention').value },
    };
  }
  return { output: S.output || null, normal: null };
}

function texReq(w, h, gen, target = viewTarget()) {
  const auto_range = S.view === 'height' && $('auto-range').checked;
  return { session: S.session, gen, text: text(), width: w, height: h, auto_range, ...options(), ...target };
}

// ---- problems -------------------------------------------------------------

function setProblems(problems) {
  // Nothing to clear: leave the editor alone (a transaction per frame).
  if (!problems.length && S.problemCount === 0) return;
  S.problemCount = problems.length;
  showProblems(editor, problems);
  const list = $('problems');
  list.textContent = '';
  const count = $('problem-count');
  count.textContent = String(problems.length);
  count.classList.toggle('bad', problems.length > 0);
  if (!problems.length) {
    const li = document.createElement('li');
    li.className = 'ok';
    li.textContent = 'No problems.';
    list.append(li);
    return;
  }
  for (const p of problems) {
    const li = document.createElement('li');
    const loc = document.createElement('span');
    loc.className = 'loc';
    loc.textContent = `${p.line}:${p.column}`;
    li.append(loc, p.message);
    if (p.help) {
      const h = document.createElement('span');
      h.className = 'help';
      h.textContent = `help: ${p.help}`;
      li.append(h);
    }
    li.dataset.line = String(p.line);
    li.title = p.location;
    li.addEventListener('click', () => jumpTo(editor, p.from, p.to));
    list.append(li);
  }
}

function setStale(on, why = '') {
  $('stale').hidden = !on || !S.good;
  $('stale').textContent = why || 'showing the last good picture';
}

// ---- the preview pipeline -------------------------------------------------

function schedule() {
  if (S.scheduled) return;
  S.scheduled = true;
  // Coalesce the changes of one event-loop task (a paste, a multi-cursor
  // edit, a replaced document): one request each, none delayed.
  queueMicrotask(() => {
    S.scheduled = false;
    refresh();
  });
}

function outputsFrom(p) {
  S.outputs = p.outputs;
  const sel = $('output');
  const names = p.outputs.map((o) => o.name);
  const cur = [...sel.options].map((o) => o.value);
  const want = ['', ...names];
  if (cur.join('\u0000') !== want.join('\u0000')) {
    const def = names.includes('color') ? 'color' : names[0];
    sel.textContent = '';
    sel.append(new Option(`${def} (default)`, ''));
    for (const o of p.outputs) if (o.name !== def) sel.append(new Option(`${o.name} · ${o.type}`, o.name));
    if (!names.includes(S.output)) S.output = '';
    sel.value = S.output;
  }
  const h = heightOutput();
  for (const b of document.querySelectorAll('#views .tab')) {
    if (b.dataset.view === 'height' || b.dataset.view === 'normal') {
      b.disabled = !h;
      b.title = h ? b.title.split(' (')[0] : 'the description has no scalar output';
    }
  }
}

function present(f, { coarse, logical, gen, aux = false }) {
  const h = f.header;
  stage.show(f.pixels, h.width, h.height, { logical, tiled: S.tiled, tileable: true });
  const shownAt = performance.now();
  S.good = true;
  setStale(false);
  if (h.panel) {
    panel.update(h.panel);
    outputsFrom(h.panel);
  }
  setProblems([]);
  S.frames += 1;
  S.lastFrame = { gen, width: h.width, height: h.height, coarse, view: aux ? 'aux' : S.view };
  S.frameLog.push(S.lastFrame);
  if (S.frameLog.length > 64) S.frameLog.shift();
  if (coarse) {
    recordCoarse(gen);
    return;
  }
  S.lastEncoding = h.encoding;
  S.lastDepth = h.depth;
  S.lastSize = logical;
  drawHistogram($('histogram'), h.stats);
  histText(h);
  recordFull(gen, h, shownAt);
}

// Edit-to-pixels times, from the editor's change to the animation frame
// after the picture was drawn: the first new pixels (the coarse picture if
// one came) and the full-size picture.
function recordCoarse(gen) {
  const t0 = S.editTimes.get(gen);
  if (t0 === undefined) return;
  requestAnimationFrame(() => {
    if (!S.firstAt.has(gen)) S.firstAt.set(gen, performance.now());
  });
}

function recordFull(gen, h, shownAt) {
  const t0 = S.editTimes.get(gen);
  if (t0 === undefined) return;
  requestAnimationFrame(() => {
    const t = performance.now();
    const first = S.firstAt.has(gen) ? S.firstAt.get(gen) : t;
    S.metrics.push({
      gen, ms: t - t0, first: first - t0, server: h.ms.total, render: h.ms.render, coarse: S.firstAt.has(gen),
      // Where the time went: until the full request left, its round trip,
      // drawing, and the rest until the frame.
      phases: { send: S.sentAt - t0, trip: S.recvAt - S.sentAt, draw: shownAt - S.recvAt, rest: t - shownAt },
    });
    performance.measure(`edit-to-pixels ${gen}`, { start: t0, end: t });
    S.editTimes.delete(gen);
    S.firstAt.delete(gen);
  });
}

function line(parent, parts) {
  const d = document.createElement('div');
  for (const p of parts) {
    if (typeof p === 'string') d.append(p);
    else {
      const e = document.createElement(p.b !== undefined ? 'b' : 'span');
      if (p.warn !== undefined) e.className = 'warn';
      e.textContent = p.b !== undefined ? p.b : p.warn;
      d.append(e);
    }
  }
  parent.append(d);
}

function histText(h) {
  const s = h.stats;
  const kind = h.encoding === 'color' ? `${h.depth}-bit sRGB` : `${h.depth}-bit linear${h.encoding === 'data' ? ' data' : ''}`;
  const el = $('hist-text');
  el.textContent = '';
  line(el, [{ b: h.output }, ` · ${h.encoding} · PNG default ${kind} · ${h.width}×${h.height}`]);
  line(el, [`min ${s.min.map(fmt).join(' ')}   max ${s.max.map(fmt).join(' ')}${h.auto_range ? '   (shown stretched: min black, max white)' : ''}`]);
  if (s.clipped > 0) {
    const pct = (100 * s.clipped_share).toFixed(s.clipped_share < 0.001 ? 3 : 1);
    line(el, [{ warn: `⚠ ${pct}% of pixels lie outside [0, 1]: an 8- or 16-bit PNG clips them (EXR and NPY keep them)` }]);
  } else {
    line(el, ['no clipping: every value is in [0, 1]']);
  }
  if (s.nonfinite > 0) line(el, [{ warn: `⚠ ${s.nonfinite} pixels are NaN or infinite (stored as 0)` }]);
}

function failed(e, gen) {
  if (gen !== S.rgen || isAbort(e)) return;
  const b = e.body || {};
  if (b.problems && b.problems.length) {
    setProblems(b.problems);
    setStale(true, `showing the last good picture · ${b.problems.length} problem${b.problems.length > 1 ? 's' : ''}`);
    status(`${b.problems.length} problem${b.problems.length > 1 ? 's' : ''} in the description`, true);
  } else {
    setStale(true, b.timeout ? 'cut off: too slow for a live preview' : 'showing the last good picture');
    if (b.problems) setProblems([]);
    status(e.message, true);
  }
}

async function refresh() {
  const gen = ++S.rgen;
  if (S.editAt !== null) {
    S.editTimes.set(gen, S.editAt);
    S.editAt = null;
  }
  if (S.abort) S.abort.abort();
  const ac = new AbortController();
  S.abort = ac;
  const signal = ac.signal;
  $('busy').hidden = false;
  $('busy').textContent = 'rendering…';
  const t0 = performance.now();
  try {
    if (S.view === 'spectrum' || S.view === '3d') {
      // A small preview for the problems, the panel and the histogram.
      const f = await postFrame('/api/preview', texReq(COARSE, COARSE, gen), signal);
      if (gen !== S.rgen) return;
      present(f, { coarse: false, logical: [COARSE, COARSE], gen, aux: true });
      if (S.view === 'spectrum') await spectrum(gen, signal);
      else await view3d(gen, signal);
    } else {
      const [w, h] = size();
      const coarseFirst = Math.max(w, h) > COARSE && (S.lastFullMs === null || S.lastFullMs > FAST_MS);
      S.coarseAt = null;
      let tc = 0;
      if (coarseFirst) {
        const k = COARSE / Math.max(w, h);
        const f = await postFrame('/api/preview', texReq(Math.max(1, Math.round(w * k)), Math.max(1, Math.round(h * k)), gen), signal);
        if (gen !== S.rgen) return;
        present(f, { coarse: true, logical: [w, h], gen });
        S.coarseAt = performance.now();
        tc = S.coarseAt - t0;
        $('busy').textContent = `${w} px…`;
      }
      S.sentAt = performance.now();
      const f = await postFrame('/api/preview', texReq(w, h, gen), signal);
      S.recvAt = performance.now();
      if (gen !== S.rgen) return;
      present(f, { coarse: false, logical: [w, h], gen });
      S.lastFullMs = f.header.ms.total;
      const total = performance.now() - t0;
      $('timing').textContent = `${coarseFirst ? `${COARSE} px ${tc.toFixed(0)} ms → ` : ''}${w} px ${total.toFixed(0)} ms (server ${f.header.ms.total.toFixed(1)} ms)`;
      status(`ready · ${S.mode} ${S.name}`);
    }
  } catch (e) {
    failed(e, gen);
  } finally {
    if (S.abort === ac) {
      $('busy').hidden = true;
      S.abort = null;
    }
  }
}

async function spectrum(gen, signal) {
  const f = await postFrame('/api/spectrum', texReq(COARSE, COARSE, gen, { output: S.output || null, normal: null }), signal);
  if (gen !== S.rgen) return;
  const h = f.header;
  stage.show(f.pixels, h.width, h.height, { logical: [h.width, h.height], tiled: false, tileable: false });
  S.frames += 1;
  S.lastFrame = { gen, width: h.width, height: h.height, coarse: false, view: 'spectrum' };
  const sum = h.summary;
  $('profile').hidden = false;
  drawProfile($('profile'), sum);
  $('probe').textContent = '';
  const d = document.createElement('div');
  d.textContent = `power spectrum of ${h.output} (log, DC at the centre, ${sum.n}² samples, Hann window) · peak at ${fmt(sum.peak)} cycles/unit · Nyquist ${fmt(sum.nyquist)} · bin ${fmt(sum.bin_frequency)}`;
  $('probe').append(d);
  status(`ready · ${S.mode} ${S.name}`);
}

async function view3d(gen, signal) {
  const opts = {
    shape: $('shape').value,
    mapping: $('mapping').value,
    repeat: Number($('repeat').value),
    bump: Number($('bump').value),
  };
  for (let pass = 0; pass < 4; pass++) {
    const t = performance.now();
    let f;
    try {
      f = await postFrame('/api/render3d', { ...texReq(COARSE, COARSE, gen, { output: S.output || null, normal: null }), ...opts, pass }, signal);
    } catch (e) {
      // A refinement past the time limit: keep the last pass on screen.
      if (pass > 0 && e.body && e.body.timeout && gen === S.rgen) {
        S.lastFrame = { ...S.lastFrame, coarse: false, skipped: pass };
        $('busy').hidden = true;
        $('probe').textContent = `${opts.shape}, ${opts.mapping} mapping · pass ${pass + 1} of 4 would take longer than the ${S.limits.time} s limit: showing pass ${pass}`;
        return;
      }
      throw e;
    }
    if (gen !== S.rgen) return;
    const h = f.header;
    stage.show(f.pixels, h.width, h.height, { logical: [480, 360], tiled: false, tileable: false });
    S.frames += 1;
    S.lastFrame = { gen, width: h.width, height: h.height, coarse: !h.last, view: '3d', pass };
    $('busy').textContent = h.last ? '' : `pass ${pass + 2}/4…`;
    $('timing').textContent = `3D pass ${pass + 1}/4 ${h.width}×${h.height} ${(performance.now() - t).toFixed(0)} ms`;
    $('probe').textContent = `${opts.shape}, ${opts.mapping} mapping, repeat ${opts.repeat}, bump ${opts.bump} · pass ${pass + 1} of 4${h.last ? ' (4 samples per pixel)' : ''}`;
    // The last pass costs four times the one before: skip it when that
    // would not fit in the time limit.
    if (pass === 2 && 4 * h.ms > 800 * S.limits.time) {
      S.lastFrame = { ...S.lastFrame, coarse: false, skipped: 3 };
      $('busy').hidden = true;
      $('probe').textContent += ` · the 4-sample pass would take about ${((4 * h.ms) / 1000).toFixed(0)} s, over the ${S.limits.time} s limit: skipped`;
      break;
    }
  }
  status(`ready · ${S.mode} ${S.name}`);
}

// ---- views ----------------------------------------------------------------

function setView(v) {
  S.view = v;
  for (const b of document.querySelectorAll('#views .tab')) b.classList.toggle('active', b.dataset.view === v);
  for (const o of document.querySelectorAll('#view-options .opts')) o.hidden = o.dataset.for !== v;
  $('profile').hidden = v !== 'spectrum';
  $('tiled').disabled = v === 'spectrum' || v === '3d';
  if (v !== 'spectrum' && v !== '3d') $('probe').textContent = 'Move over the image to probe a pixel.';
  refresh();
}

// ---- probe ----------------------------------------------------------------

let probeBusy = false;
let probeNext = null;
async function probe(px) {
  if (S.view === 'spectrum' || S.view === '3d' || !S.good) return;
  if (probeBusy) {
    probeNext = px;
    return;
  }
  probeBusy = true;
  try {
    const [w, h] = S.lastSize;
    const r = await postJson('/api/probe', { ...texReq(w, h, undefined), gen: undefined, x: px.x, y: px.y });
    const el = $('probe');
    el.textContent = '';
    line(el, ['pixel ', { b: `(${r.x}, ${r.y})` }, `   domain (${fmt(r.point[0])}, ${fmt(r.point[1])})`]);
    line(el, [`${r.output}: ${r.encoding === 'scalar' ? 'value' : 'linear'} `, { b: r.value.map(fmt).join('  ') }, `   stored ${r.stored.join(' ')}`]);
    if (r.gradient) line(el, [`∇${r.gradient.output} = (`, { b: fmt(r.gradient.d[0]) }, ', ', { b: fmt(r.gradient.d[1]) }, ') per domain unit']);
  } catch (_) {
    // The text may be invalid right now: keep the last readout.
  } finally {
    probeBusy = false;
    if (probeNext) {
      const n = probeNext;
      probeNext = null;
      probe(n);
    }
  }
}

// ---- the parameter panel --------------------------------------------------

async function setParam(node, param, value) {
  // One request at a time; the newest value wins.
  if (S.setBusy) {
    S.setQueue = { node, param, value };
    return;
  }
  S.setBusy = true;
  try {
    const r = await postJson('/api/set', { text: text(), node, param, value });
    replaceText(editor, r.text);
  } catch (e) {
    status(e.message, true);
  } finally {
    S.setBusy = false;
    if (S.setQueue) {
      const q = S.setQueue;
      S.setQueue = null;
      setParam(q.node, q.param, q.value);
    }
  }
}

// ---- file mode ------------------------------------------------------------

function banner(msg, { load, keep }) {
  $('banner-text').textContent = msg;
  $('banner-load').hidden = !load;
  $('banner-keep').hidden = !keep;
  $('banner').hidden = false;
}

function loadDisk(snap) {
  replaceText(editor, snap.text, 'input.reload');
  S.disk = snap;
  S.baseText = snap.text;
  S.pendingDisk = null;
  $('banner').hidden = true;
  updateDirty();
}

async function poll() {
  try {
    const snap = await getJson('/api/file');
    if (!S.disk || snap.hash === S.disk.hash) return;
    if (S.pendingDisk && S.pendingDisk.hash === snap.hash) return;
    if (snap.text === null || snap.text === undefined) {
      S.pendingDisk = snap;
      banner(`'${S.file}' cannot be read (${snap.error}); Save writes the editor text again.`, { keep: true });
      return;
    }
    if (!dirty()) {
      loadDisk(snap);
      toast(`Reloaded: '${S.file}' changed on disk`);
    } else {
      S.pendingDisk = snap;
      banner(`'${S.file}' changed on disk, and the editor has unsaved edits.`, { load: true, keep: true });
    }
  } catch (_) {
    // The server may be restarting; try again later.
  }
}

async function save() {
  if (S.mode !== 'file') return;
  const t = text();
  try {
    const r = await postJson('/api/save', { text: t, base: S.disk.hash });
    S.disk = { ...S.disk, version: r.version, hash: r.hash, text: t, error: null };
    S.baseText = t;
    S.pendingDisk = null;
    $('banner').hidden = true;
    updateDirty();
    toast(`Saved '${S.file}'`);
  } catch (e) {
    if (e.status === 409 && e.body.disk) {
      S.pendingDisk = e.body.disk;
      banner(`Not saved: '${S.file}' changed on disk since it was loaded.`, { load: !!e.body.disk.text, keep: true });
    } else {
      status(`save failed: ${e.message}`, true);
    }
  }
}

// ---- presets --------------------------------------------------------------

async function openPresets() {
  const dlg = $('presets-dialog');
  const grid = $('preset-grid');
  if (!grid.childElementCount) {
    const list = await getJson('/api/presets');
    for (const p of list) {
      const b = document.createElement('button');
      b.className = 'preset';
      b.dataset.name = p.name;
      const img = document.createElement('img');
      img.alt = p.name;
      img.src = `/api/thumb/${encodeURIComponent(p.name)}.png`;
      const n = document.createElement('span');
      n.className = 'pname';
      n.textContent = p.name;
      const s = document.createElement('span');
      s.className = 'psum';
      s.textContent = p.summary;
      const o = document.createElement('span');
      o.className = 'open';
      o.textContent = 'open in the editor';
      b.append(img, n, s, o);
      b.addEventListener('click', async () => {
        const r = await getJson(`/api/presets/${encodeURIComponent(p.name)}`);
        replaceText(editor, r.text, 'input.preset');
        if (S.mode === 'preset') {
          S.name = p.name;
          S.baseText = r.text;
          $('docname').textContent = p.name;
        }
        dlg.close();
        toast(`Opened preset ${p.name}${S.mode === 'file' ? ` (Save writes it to '${S.file}'; Ctrl+Z undoes)` : ''}`);
      });
      grid.append(b);
    }
  }
  dlg.showModal();
  $('preset-filter').focus();
}

// ---- export ---------------------------------------------------------------

function exportBody() {
  const kind = document.querySelector('input[name=kind]:checked').value;
  const w = Math.floor(Number($('export-w').value));
  const h = Math.floor(Number($('export-h').value));
  const o = options();
  let target = viewTarget();
  if (kind === 'normal') target = { output: null, normal: { height: heightOutput(), strength: Number($('normal-strength').value), convention: $('normal-convention').value } };
  const format = kind.startsWith('png') || kind === 'normal' ? 'png' : kind;
  let depth = kind === 'png8' ? 8 : kind === 'png16' ? 16 : null;
  const enc = target.normal ? 'data' : S.lastEncoding;
  const def = enc === 'color' ? 8 : 16;
  if (depth === def) depth = null;
  return { text: text(), width: w, height: h, ...o, ...target, format, depth };
}

let cmdTimer = 0;
function updateCommand() {
  clearTimeout(cmdTimer);
  cmdTimer = setTimeout(async () => {
    try {
      const r = await postJson('/api/command', exportBody());
      $('export-cmd').textContent = r.command;
      $('export-note').hidden = !r.note;
      $('export-note').textContent = r.note || '';
      $('export-go').disabled = false;
      $('export-status').textContent = r.file_name;
    } catch (e) {
      $('export-cmd').textContent = '';
      $('export-status').textContent = e.message;
      $('export-go').disabled = true;
    }
  }, 60);
}

function openExport() {
  const [w, h] = size();
  $('export-w').value = w;
  $('export-h').value = h;
  $('export-w').max = S.limits.export_side;
  $('export-h').max = S.limits.export_side;
  $('export-status').textContent = '';
  updateCommand();
  $('export-dialog').showModal();
}

function download(blob, name) {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

async function doExport() {
  $('export-go').disabled = true;
  $('export-status').textContent = 'exporting…';
  try {
    const r = await postBlob('/api/export', exportBody());
    download(r.blob, r.name);
    $('export-status').textContent = `${r.name}: ${(r.blob.size / 1024).toFixed(1)} KiB`;
  } catch (e) {
    $('export-status').textContent = `export failed: ${e.message}`;
  } finally {
    $('export-go').disabled = false;
  }
}

function tomlName() {
  if (S.mode === 'file') return S.file.split(/[\\/]/).pop();
  return dirty() ? `${S.name}-edited.toml` : `${S.name}.toml`;
}

// ---- start ----------------------------------------------------------------

async function main() {
  const [state, specs] = await Promise.all([getJson('/api/state'), getJson('/api/nodes')]);
  S.mode = state.mode;
  S.name = state.name;
  S.file = state.file;
  S.disk = state.disk;
  S.limits = state.limits;
  S.baseText = state.text;
  $('mode').textContent = state.mode;
  $('mode').classList.toggle('file', state.mode === 'file');
  $('docname').textContent = state.name;
  $('save').hidden = state.mode !== 'file';

  editor = createEditor($('editor'), {
    text: state.text,
    specs,
    onChange: () => {
      if (S.editAt === null) S.editAt = performance.now();
      updateDirty();
      schedule();
    },
  });
  stage = new Stage($('canvas'), $('stage'));
  panel = new Panel($('panel'), {
    specs,
    onSet: setParam,
    onJump: (r) => r && jumpTo(editor, r[0], r[1]),
  });

  for (const b of document.querySelectorAll('#views .tab')) b.addEventListener('click', () => setView(b.dataset.view));
  $('output').addEventListener('change', () => { S.output = $('output').value; refresh(); });
  $('tiled').addEventListener('change', () => { S.tiled = $('tiled').checked; stage.redraw(S.tiled); });
  for (const id of ['seed', 'size', 'scale', 'tileable', 'normal-convention', 'shape', 'mapping', 'auto-range']) $(id).addEventListener('change', () => refresh());
  for (const id of ['normal-strength', 'repeat', 'bump']) {
    $(id).addEventListener('input', () => { $(`${id}-v`).textContent = $(id).value; refresh(); });
  }
  $('seed-random').addEventListener('click', () => { $('seed').value = Math.floor(Math.random() * 1e6); refresh(); });
  $('canvas').addEventListener('mousemove', (ev) => { const p = stage.pixelAt(ev); if (p) probe(p); });
  $('save').addEventListener('click', save);
  $('download-toml').addEventListener('click', () => download(new Blob([text()], { type: 'application/toml' }), tomlName()));
  $('open-presets').addEventListener('click', openPresets);
  $('preset-filter').addEventListener('input', () => {
    const q = $('preset-filter').value.toLowerCase();
    for (const b of $('preset-grid').children) b.hidden = q && !b.textContent.toLowerCase().includes(q);
  });
  $('open-export').addEventListener('click', openExport);
  for (const r of document.querySelectorAll('input[name=kind]')) r.addEventListener('change', updateCommand);
  $('export-w').addEventListener('input', updateCommand);
  $('export-h').addEventListener('input', updateCommand);
  $('export-go').addEventListener('click', doExport);
  $('copy-cmd').addEventListener('click', async () => {
    try {
      await navigator.clipboard.writeText($('export-cmd').textContent);
      toast('Command copied');
    } catch (_) {
      toast('Select the command and copy it');
    }
  });
  for (const c of document.querySelectorAll('[data-close]')) c.addEventListener('click', () => c.closest('dialog').close());
  $('banner-load').addEventListener('click', () => S.pendingDisk && loadDisk(S.pendingDisk));
  $('banner-keep').addEventListener('click', () => {
    if (S.pendingDisk) S.disk = S.pendingDisk;
    S.pendingDisk = null;
    $('banner').hidden = true;
    updateDirty();
    toast('Keeping your edits: Save overwrites the file on disk');
  });
  // Ctrl+S saves wherever the focus is (the editor has its own binding).
  window.addEventListener('keydown', (e) => {
    if ((e.ctrlKey || e.metaKey) && !e.altKey && !e.shiftKey && e.key.toLowerCase() === 's') {
      e.preventDefault();
      save();
    }
  });
  window.addEventListener('beforeunload', (e) => {
    if (S.mode === 'file' && dirty()) e.preventDefault();
  });
  if (S.mode === 'file') setInterval(poll, POLL_MS);
  updateDirty();
  status(`ready · ${state.mode} ${state.name} · ${state.threads} render threads · ${state.address}`);

  // Hooks for the browser tests and the latency measurement.
  window.__proctex = {
    text,
    editor,
    state: S,
    get metrics() { return S.metrics; },
    get frames() { return S.frames; },
    get lastFrame() { return S.lastFrame; },
  };
  await refresh();
}

main().catch((e) => status(`cannot start: ${e.message}`, true));
