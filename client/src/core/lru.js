// Least-recently-used order over loaded tiles (insertion order of a Map is the
// recency order: touching a key moves it to the end).
export class LruCache {
  constructor() {
    this.items = new Map();
  }

  touch(key) {
    this.items.delete(key);
    this.items.set(key, true);
  }

  delete(key) {
    this.items.delete(key);
  }

  get size() {
    return this.items.size;
  }

  // Keys from least to most recently used.
  *oldest() {
    yield* this.items.keys();
  }
}
