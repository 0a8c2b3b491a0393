// Talking to the server: JSON requests and binary image frames
// (u32 little-endian header length, JSON header, RGBA pixels).

export class HttpError extends Error {
  constructor(status, body) {
    super(body && body.error ? body.error : `HTTP ${status}`);
    this.status = status;
    this.body = body || {};
  }
}

async function errorOf(res) {
  let body = {};
  try {
    body = await res.json();
  } catch (_) {
    // not JSON
  }
  return new HttpError(res.status, body);
}

export async function getJson(path) {
  const res = await fetch(path, { cache: 'no-store' });
  if (!res.ok) throw await errorOf(res);
  return res.json();
}

export async function postJson(path, body, signal) {
  const res = await fetch(path, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify(body),
    signal,
  });
  if (!res.ok) throw await errorOf(res);
  return res.json();
}

// A binary frame: { header, pixels (Uint8ClampedArray RGBA) }.
export async function postFrame(path, body, signal) {
  const res = await fetch(path, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify(body),
    signal,
  });
  if (!res.ok) throw await errorOf(res);
  const buf = await res.arrayBuffer();
  const n = new DataView(buf).getUint32(0, true);
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, 4, n)));
  const pixels = new Uint8ClampedArray(buf, 4 + n);
  return { header, pixels };
}

// A download: the response as a Blob with its file name.
export async function postBlob(path, body) {
  const res = await fetch(path, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify(body),
  });
  if (!res.ok) throw await errorOf(res);
  const disposition = res.headers.get('Content-Disposition') || '';
  const m = /filename="([^"]+)"/.exec(disposition);
  return { blob: await res.blob(), name: m ? m[1] : 'texture', command: res.headers.get('X-Proctex-Command') };
}

export function isAbort(e) {
  return e && (e.name === 'AbortError' || (e instanceof HttpError && e.status === 409));
}
