// One tile's content request: fetch, then parse. Returns Result<content> (null when
// the tileset was destroyed meanwhile). The caller has set the tile LOADING; it is
// PARSING while its parser runs. Any failure is a value naming the content URI.
import { fail } from './result.js';
import { TileState } from './tile_state.js';

export async function loadTileContent(tile, { fetch, parseContent, destroyed }) {
  const what = `tile ${tile.contentUri}`;
  try {
    if (/\.json(\?|$)/i.test(tile.contentUri)) return fail(`${what}: external tilesets are not supported`);
    const res = await fetch(tile.contentUrl);
    if (!res.ok) return fail(`${what}: HTTP ${res.status}`);
    const buffer = await res.arrayBuffer();
    if (destroyed()) return null;
    tile.state = TileState.PARSING;
    tile.byteLength = buffer.byteLength;
    const result = await parseContent(buffer, tile);
    if (!result || typeof result.ok !== 'boolean') return fail(`${what}: parser returned no result`);
    if (!result.ok) return fail(`${what}: ${result.error}`, result.warnings);
    return result;
  } catch (err) {
    return fail(`${what}: ${err && err.message ? err.message : err}`);
  }
}
