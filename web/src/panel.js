// The parameter panel: one row per parameter of every node of the last
// good parse, built from the node metadata (kind, range, default, doc).
// Moving a control asks the server to rewrite that one value in the text
// (format-preserving), which then goes through the editor like typing.

import { fmt } from './preview.js';

function el(tag, cls, text) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined) e.textContent = text;
  return e;
}

const toSrgb = (c) => {
  const v = Math.min(1, Math.max(0, c));
  return v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055;
};
const toLinear = (s) => (s <= 0.04045 ? s / 12.92 : Math.pow((s + 0.055) / 1.055, 2.4));
const hex = (rgb) => '#' + rgb.map((c) => Math.round(toSrgb(c) * 255).toString(16).padStart(2, '0')).join('');
const unhex = (h) => [1, 3, 5].map((i) => Number((toLinear(parseInt(h.slice(i, i + 2), 16) / 255)).toFixed(4)));

// The slider's range: the parameter's own when it is a sensible span,
// else a window around the current value (the number box takes anything
// in the full range).
export function sliderRange(kind, v, def) {
  const lo = kind.min ?? -Infinity;
  const hi = kind.max ?? Infinity;
  const d = typeof def === 'number' ? def : 0;
  const s = Math.max(Math.abs(v), Math.abs(d), 1);
  if (kind.type === 'int') {
    if (hi - lo <= 64) return [lo, hi, 1];
    return [Math.max(lo, 0), Math.min(hi, Math.max(2 * v, v + 16, 16)), 1];
  }
  let a = lo;
  let b = hi;
  if (!(b - a <= 50 * s)) {
    a = lo >= 0 || v >= 0 ? Math.max(lo, 0) : v - 4 * s;
    b = Math.min(hi, v + 4 * s);
  }
  const raw = (b - a) / 500;
  const step = Math.pow(10, Math.floor(Math.log10(raw || 1e-3)));
  // An open end (gain in (0, 1], lacunarity in (1, 16]) is not a value:
  // the slider stops one step inside it.
  if (kind.min_open && a <= lo) a = lo + step;
  if (kind.max_open && b >= hi) b = hi - step;
  return [a, b, step];
}

function decimals(step) {
  return Math.max(0, Math.min(8, -Math.floor(Math.log10(step))));
}

function signature(panel) {
  return panel.nodes
    .map((n) => `${n.name}:${n.type}:${n.params.map((p) => `${p.name}${p.value && p.value.ref ? '>' + p.value.ref : ''}`).join(',')}`)
    .join('|');
}

export class Panel {
  constructor(root, { specs, onSet, onJump }) {
    this.root = root;
    this.specs = new Map(specs.map((s) => [s.name, s]));
    this.onSet = onSet;
    this.onJump = onJump;
    this.sig = null;
    this.rows = new Map();
  }

  update(panel) {
    const sig = signature(panel);
    if (sig !== this.sig) {
      this.build(panel);
      this.sig = sig;
    } else {
      for (const n of panel.nodes) {
        for (const p of n.params) {
          const row = this.rows.get(`${n.name}\u0000${p.name}`);
          if (row) row.set(p);
        }
      }
    }
  }

  build(panel) {
    this.root.textContent = '';
    this.rows.clear();
    if (!panel.nodes.length) {
      this.root.append(el('div', 'empty', 'No nodes.'));
      return;
    }
    for (const n of panel.nodes) {
      const spec = this.specs.get(n.type);
      const box = el('div', 'node' + (n.inline ? ' inline' : ''));
      const head = el('div', 'head');
      head.append(el('span', 'name', n.name), el('span', 'type', n.type));
      head.title = spec ? `${spec.summary}\n(click: show in the editor)` : '';
      head.addEventListener('click', () => this.onJump(n.range16));
      box.append(head);
      n.params.forEach((p, i) => {
        const ps = spec && spec.params[i];
        if (!ps) return;
        const row = this.row(n, p, ps);
        if (row) {
          box.append(row.el);
          this.rows.set(`${n.name}\u0000${p.name}`, row);
        }
      });
      this.root.append(box);
    }
  }

  row(node, p, ps) {
    const kind = ps.kind;
    const isRef = p.value && typeof p.value === 'object' && !Array.isArray(p.value) && p.value.ref;
    // Domains left at the image coordinates and absent inputs: no row.
    if (!isRef && kind.type === 'input') return null;
    if (!isRef && p.value === null && (ps.default === null || ps.default === 'coordinates')) return null;
    const r = el('div', 'param');
    const label = el('span', 'label', ps.name);
    label.title = `${ps.doc}\n${ps.default && ps.default.required ? 'required' : 'default ' + JSON.stringify(ps.default)}`;
    label.addEventListener('click', () => this.onJump(p.range16 || node.range16));
    const ctl = el('span', 'ctl');
    const reset = el('button', 'reset', '↺');
    reset.title = 'back to the default';
    r.append(label, ctl, reset);
    const send = (v) => this.onSet(node.name, ps.name, v);
    const hasDefault = ps.default !== null && !(typeof ps.default === 'object' && !Array.isArray(ps.default));
    reset.addEventListener('click', () => hasDefault && send(ps.default));
    let set = () => {};
    if (isRef) {
      const a = el('span', 'ref', `← ${p.value.ref}`);
      a.title = 'driven by a node (click: show it)';
      a.addEventListener('click', () => this.onJump(p.range16 || node.range16));
      ctl.append(a);
      set = (q) => { a.textContent = q.value && q.value.ref ? `← ${q.value.ref}` : ''; };
    } else if (kind.type === 'number' || kind.type === 'int') {
      const slider = el('input');
      slider.type = 'range';
      const box = el('input');
      box.type = 'number';
      if (kind.min !== null) box.min = kind.min;
      if (kind.max !== null) box.max = kind.max;
      box.step = kind.type === 'int' ? '1' : 'any';
      let dec = 0;
      const configure = (v) => {
        const [a, b, step] = sliderRange(kind, v, ps.default);
        slider.min = a;
        slider.max = b;
        slider.step = step;
        dec = kind.type === 'int' ? 0 : decimals(step);
      };
      configure(typeof p.value === 'number' ? p.value : 0);
      slider.addEventListener('input', () => {
        const v = Number(Number(slider.value).toFixed(dec));
        box.value = fmt(v);
        send(v);
      });
      slider.addEventListener('change', () => configure(Number(slider.value)));
      box.addEventListener('change', () => {
        const v = Number(box.value);
        if (Number.isFinite(v)) {
          configure(v);
          slider.value = v;
          send(kind.type === 'int' ? Math.round(v) : v);
        }
      });
      ctl.append(slider, box);
      set = (q) => {
        if (typeof q.value !== 'number') return;
        const busy = document.activeElement === slider || document.activeElement === box;
        if (!busy) {
          configure(q.value);
          slider.value = q.value;
          box.value = fmt(q.value);
        }
      };
    } else if (kind.type === 'bool') {
      const c = el('input');
      c.type = 'checkbox';
      c.addEventListener('change', () => send(c.checked));
      ctl.append(c);
      set = (q) => { c.checked = !!q.value; };
    } else if (kind.type === 'choice') {
      const s = el('select');
      for (const o of kind.options) s.append(new Option(o, o));
      s.addEventListener('change', () => send(s.value));
      ctl.append(s);
      set = (q) => { s.value = q.value; };
    } else if (kind.type === 'color' && Array.isArray(p.value)) {
      const c = el('input');
      c.type = 'color';
      c.addEventListener('input', () => send(unhex(c.value)));
      const t = el('span', 'ro');
      ctl.append(c, t);
      set = (q) => {
        if (Array.isArray(q.value)) {
          c.value = hex(q.value);
          t.textContent = q.value.map((x) => fmt(x)).join(' ');
        }
      };
    } else if (kind.type === 'vec3' && Array.isArray(p.value)) {
      ctl.classList.add('vec');
      const boxes = [0, 1, 2].map(() => {
        const b = el('input');
        b.type = 'number';
        b.step = 'any';
        return b;
      });
      boxes.forEach((b) => b.addEventListener('change', () => {
        const v = boxes.map((x) => Number(x.value));
        if (v.every(Number.isFinite)) send(v);
      }));
      ctl.append(...boxes);
      set = (q) => {
        if (Array.isArray(q.value)) boxes.forEach((b, i) => { if (document.activeElement !== b) b.value = q.value[i]; });
      };
    } else if (node.type === 'image' && ps.name === 'path') {
      // The image file, as the server serves it from the description's
      // folder (nothing for a path outside it, or with a preset).
      const img = el('img', 'file-thumb');
      img.alt = '';
      img.addEventListener('error', () => { img.hidden = true; });
      img.addEventListener('load', () => { img.hidden = false; });
      const t = el('span', 'ro');
      ctl.append(img, t);
      set = (q) => {
        if (typeof q.value !== 'string' || t.textContent === q.value) return;
        t.textContent = q.value;
        t.title = q.value;
        img.src = `/files/${q.value.split('/').map(encodeURIComponent).join('/')}`;
      };
      reset.style.display = 'none';
    } else {
      const t = el('span', 'ro');
      ctl.append(t);
      set = (q) => {
        const v = q.value;
        t.textContent = Array.isArray(v)
          ? (kind.type === 'stops' ? `${v.length} stops` : v.map((x) => fmt(x)).join(' '))
          : v === null ? '' : String(v);
        t.title = t.textContent;
      };
      reset.style.display = 'none';
    }
    const setAll = (q) => {
      set(q);
      r.classList.toggle('given', !!q.given && hasDefault);
      label.classList.toggle('default', !q.given);
    };
    setAll(p);
    return { el: r, set: setAll };
  }
}
