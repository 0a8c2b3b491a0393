// Drawing: the preview stage (1x1 or tiled 2x2), the histogram and the
// spectrum's radial profile.

export class Stage {
  constructor(canvas, container) {
    this.canvas = canvas;
    this.container = container;
    this.img = null;
    this.w = 0;
    this.h = 0;
    this.logical = [512, 512];
    this.tiled = false;
    this.tileable = true;
    new ResizeObserver(() => this.layout()).observe(container);
  }

  // Draws RGBA `pixels` (w x h). `logical` is the size the picture stands
  // for (a coarse preview is shown at the full preview's size).
  show(pixels, w, h, { logical = [w, h], tiled = false, tileable = true } = {}) {
    this.img = new ImageData(pixels, w, h);
    this.w = w;
    this.h = h;
    this.logical = logical;
    this.tileable = tileable;
    this.redraw(tiled);
  }

  redraw(tiled = this.tiled) {
    if (!this.img) return;
    this.tiled = tiled && this.tileable;
    const k = this.tiled ? 2 : 1;
    const c = this.canvas;
    // Resizing a canvas reallocates it: only when the size changes.
    if (c.width !== this.w * k || c.height !== this.h * k) {
      c.width = this.w * k;
      c.height = this.h * k;
    }
    const g = c.getContext('2d');
    for (let j = 0; j < k; j++) {
      for (let i = 0; i < k; i++) g.putImageData(this.img, i * this.w, j * this.h);
    }
    this.layout();
  }

  layout() {
    const k = this.tiled ? 2 : 1;
    const [lw, lh] = this.logical;
    const box = this.container.getBoundingClientRect();
    const aw = Math.max(64, box.width - 28);
    const ah = Math.max(64, box.height - 28);
    const fit = Math.min(aw / (lw * k), ah / (lh * k));
    this.canvas.style.width = `${Math.floor(lw * k * fit)}px`;
    this.canvas.style.height = `${Math.floor(lh * k * fit)}px`;
    // Magnified beyond 2x (a small preview): show the pixels.
    this.canvas.classList.toggle('pixelated', (lw * fit) / this.w > 2.5 && this.w === lw);
  }

  // The image pixel under a mouse event (tiles map onto the one image), in
  // the coordinates of the logical (full-size) image.
  pixelAt(ev) {
    const r = this.canvas.getBoundingClientRect();
    const k = this.tiled ? 2 : 1;
    const [lw, lh] = this.logical;
    const u = ((ev.clientX - r.left) / r.width) * k;
    const v = ((ev.clientY - r.top) / r.height) * k;
    if (u < 0 || v < 0 || u >= k || v >= k) return null;
    return { x: Math.floor((u % 1) * lw), y: Math.floor((v % 1) * lh) };
  }
}

const CH = [
  ['rgba(240, 96, 96, 0.85)', 'rgba(240, 96, 96, 0.22)'],
  ['rgba(110, 210, 120, 0.85)', 'rgba(110, 210, 120, 0.22)'],
  ['rgba(100, 150, 255, 0.9)', 'rgba(100, 150, 255, 0.25)'],
];
const GREY = ['rgba(220, 224, 230, 0.9)', 'rgba(220, 224, 230, 0.25)'];

// The histogram of the stored 8-bit codes, per channel (square-root scale).
export function drawHistogram(canvas, stats) {
  const g = canvas.getContext('2d');
  const { width: W, height: H } = canvas;
  g.clearRect(0, 0, W, H);
  if (!stats) return;
  let max = 1;
  for (const b of stats.bins) for (const v of b) max = Math.max(max, Math.sqrt(v));
  g.globalCompositeOperation = 'lighter';
  stats.bins.forEach((bins, c) => {
    const [line, fill] = stats.channels === 1 ? GREY : CH[c];
    g.beginPath();
    g.moveTo(0, H);
    bins.forEach((v, i) => g.lineTo((i + 0.5) * (W / 256), H - (Math.sqrt(v) / max) * (H - 3)));
    g.lineTo(W, H);
    g.closePath();
    g.fillStyle = fill;
    g.fill();
    g.strokeStyle = line;
    g.lineWidth = 1;
    g.stroke();
  });
  g.globalCompositeOperation = 'source-over';
}

function fmt(v) {
  if (!Number.isFinite(v)) return String(v);
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(2);
  return v.toFixed(a < 1 ? 4 : 3).replace(/\.?0+$/, '') || '0';
}
export { fmt };

// The radial power profile on log-log axes, with the Nyquist frequency and
// the peak marked.
export function drawProfile(canvas, summary) {
  const dpr = window.devicePixelRatio || 1;
  const r = canvas.getBoundingClientRect();
  canvas.width = Math.max(200, Math.round(r.width * dpr));
  canvas.height = Math.round(150 * dpr);
  const g = canvas.getContext('2d');
  g.scale(dpr, dpr);
  const W = canvas.width / dpr;
  const H = canvas.height / dpr;
  g.clearRect(0, 0, W, H);
  const pts = summary.profile.filter(([f, p]) => f > 0 && p > 0);
  if (pts.length < 2) return;
  const lx = pts.map(([f]) => Math.log10(f));
  const ly = pts.map(([, p]) => Math.log10(p));
  const x0 = Math.min(...lx);
  const x1 = Math.max(Math.log10(summary.nyquist), ...lx);
  const y1 = Math.max(...ly);
  const y0 = Math.max(Math.min(...ly), y1 - 10);
  const L = 42;
  const B = 20;
  const X = (v) => L + ((v - x0) / (x1 - x0 || 1)) * (W - L - 8);
  const Y = (v) => 6 + (1 - (v - y0) / (y1 - y0 || 1)) * (H - B - 6);
  g.strokeStyle = '#2e333d';
  g.fillStyle = '#8b93a1';
  g.font = '10px system-ui, sans-serif';
  g.lineWidth = 1;
  for (let d = Math.ceil(x0); d <= x1; d++) {
    g.beginPath(); g.moveTo(X(d), 6); g.lineTo(X(d), H - B); g.stroke();
    g.fillText(`1e${d}`, X(d) - 10, H - 6);
  }
  for (let d = Math.ceil(y0); d <= y1; d += Math.max(1, Math.round((y1 - y0) / 4))) {
    g.beginPath(); g.moveTo(L, Y(d)); g.lineTo(W - 8, Y(d)); g.stroke();
    g.fillText(`1e${d}`, 4, Y(d) + 3);
  }
  const nx = X(Math.log10(summary.nyquist));
  g.strokeStyle = '#6b5330';
  g.setLineDash([4, 3]);
  g.beginPath(); g.moveTo(nx, 6); g.lineTo(nx, H - B); g.stroke();
  g.setLineDash([]);
  g.fillStyle = '#e0a24b';
  g.fillText('Nyquist', nx - 40, 16);
  g.strokeStyle = '#7fb8e6';
  g.lineWidth = 1.5;
  g.beginPath();
  lx.forEach((x, i) => (i ? g.lineTo(X(x), Y(Math.max(ly[i], y0))) : g.moveTo(X(x), Y(Math.max(ly[i], y0)))));
  g.stroke();
  if (summary.peak > 0) {
    const px = X(Math.log10(summary.peak));
    g.fillStyle = '#f2b45a';
    g.beginPath(); g.arc(px, Y(y1), 3, 0, 7); g.fill();
  }
  g.fillStyle = '#8b93a1';
  g.fillText('cycles per unit →', W - 100, H - B - 4);
}
