// fetch() stand-in for file: URLs in node tests (node's fetch has no file: scheme).
import { readFile } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';

export function makeFileFetch(log = []) {
  return async function fileFetch(url) {
    log.push(url);
    let bytes;
    try {
      bytes = await readFile(fileURLToPath(url));
    } catch {
      return { ok: false, status: 404, text: async () => '', arrayBuffer: async () => new ArrayBuffer(0) };
    }
    const ab = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
    return { ok: true, status: 200, text: async () => bytes.toString('utf8'), arrayBuffer: async () => ab };
  };
}
