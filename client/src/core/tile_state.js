// Load states of a tile's content, explicit as in 3DTilesRendererJS: a tile is in
// exactly one of them, and only the tileset moves it from one to the next.
//   UNLOADED → QUEUED → LOADING → PARSING → LOADED | FAILED;  QUEUED → UNLOADED when
//   it leaves the selection before its request starts; LOADED → UNLOADED on eviction.
export const TileState = Object.freeze({
  UNLOADED: 'UNLOADED',
  QUEUED: 'QUEUED',
  LOADING: 'LOADING',
  PARSING: 'PARSING',
  LOADED: 'LOADED',
  FAILED: 'FAILED',
});
