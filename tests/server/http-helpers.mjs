// Small HTTP helpers for the server tests: node:http for exact headers (no
// automatic decompression), node:net for request targets that fetch() would
// normalise ('..', backslashes, raw percent-encodings).
import http from 'node:http';
import net from 'node:net';

export function get(url, headers = {}, method = 'GET') {
  return new Promise((resolve, reject) => {
    const req = http.request(url, { method, headers, agent: false }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('end', () => resolve({ status: res.statusCode, headers: res.headers, body: Buffer.concat(chunks) }));
      res.on('error', reject);
    });
    req.on('error', reject);
    req.end();
  });
}

export async function getJson(url, headers = {}) {
  const r = await get(url, headers);
  return { ...r, json: JSON.parse(r.body.toString('utf8')) };
}

// Sends `target` verbatim in the request line; resolves with status, headers, body text.
export function rawRequest(port, target, { method = 'GET', extra = '' } = {}) {
  return new Promise((resolve, reject) => {
    const sock = net.connect(port, '127.0.0.1');
    const chunks = [];
    sock.on('connect', () => {
      sock.write(Buffer.from(`${method} ${target} HTTP/1.1\r\nHost: 127.0.0.1\r\n${extra}Connection: close\r\n\r\n`, 'latin1'));
    });
    sock.on('data', (c) => chunks.push(c));
    sock.on('error', reject);
    sock.on('end', () => {
      const text = Buffer.concat(chunks).toString('latin1');
      const [head, ...rest] = text.split('\r\n\r\n');
      const lines = head.split('\r\n');
      const status = Number(lines[0].split(' ')[1]);
      const headers = {};
      for (const l of lines.slice(1)) {
        const i = l.indexOf(':');
        if (i > 0) headers[l.slice(0, i).trim().toLowerCase()] = l.slice(i + 1).trim();
      }
      resolve({ status, headers, body: rest.join('\r\n\r\n') });
    });
    sock.setTimeout(10000, () => { sock.destroy(new Error(`raw request ${target} timed out`)); });
  });
}

// Parses every complete HTTP/1.1 response in `buf` (bodies framed by
// Content-Length; none for 204/304 or when `headOnly` says the request was HEAD).
// Returns { responses: [{status, headers, body: Buffer}], rest: Buffer }.
export function parseResponses(buf, headOnly = []) {
  const responses = [];
  let at = 0;
  while (true) {
    const end = buf.indexOf('\r\n\r\n', at, 'latin1');
    if (end < 0) break;
    const lines = buf.subarray(at, end).toString('latin1').split('\r\n');
    const m = /^HTTP\/1\.[01] (\d{3})/.exec(lines[0]);
    if (!m) throw new Error(`not a status line: ${JSON.stringify(lines[0].slice(0, 80))}`);
    const headers = {};
    for (const l of lines.slice(1)) {
      const i = l.indexOf(':');
      if (i > 0) headers[l.slice(0, i).trim().toLowerCase()] = l.slice(i + 1).trim();
    }
    const status = Number(m[1]);
    const bodyless = status === 204 || status === 304 || headOnly[responses.length];
    const length = bodyless ? 0 : Number(headers['content-length'] ?? 0);
    if (buf.length < end + 4 + length) break;
    responses.push({ status, headers, body: buf.subarray(end + 4, end + 4 + length) });
    at = end + 4 + length;
  }
  return { responses, rest: buf.subarray(at) };
}

// Writes `bytes` on a fresh connection and collects what comes back until the
// server closes it, `expect` responses have arrived, or `timeoutMs` passes;
// `end` half-closes after writing (the server then answers what is complete).
// Resolves { responses, closed, timedOut, raw }.
export function exchange(port, bytes, { expect = Infinity, timeoutMs = 5000, headOnly = [], end = false } = {}) {
  return new Promise((resolve) => {
    const sock = net.connect(port, '127.0.0.1');
    let buf = Buffer.alloc(0);
    let done = false;
    const finish = (closed, timedOut) => {
      if (done) return;
      done = true;
      clearTimeout(timer);
      sock.destroy();
      let parsed = { responses: [] };
      try { parsed = parseResponses(buf, headOnly); } catch (e) { parsed = { responses: [], error: e.message }; }
      resolve({ ...parsed, closed, timedOut, raw: buf });
    };
    const timer = setTimeout(() => finish(false, true), timeoutMs);
    sock.on('connect', () => (end ? sock.end(bytes) : sock.write(bytes)));
    sock.on('data', (c) => {
      buf = Buffer.concat([buf, c]);
      if (expect !== Infinity) {
        try {
          if (parseResponses(buf, headOnly).responses.length >= expect) finish(false, false);
        } catch { /* incomplete */ }
      }
    });
    sock.on('error', () => finish(true, false));
    sock.on('close', () => finish(true, false));
  });
}
