// Welding by exact integer keys (float bit patterns, or grid cells), for the readers'
// derivations (shadow_volume.js, npr_edges.js): an open-addressing hash table over
// fixed-width uint32 keys, ids in order of first appearance. Typed arrays only —
// string keys made the derivations cost several times the Draco decoding.
export class KeyTable {
  // width: uint32 words per key; capacity: the most keys it will hold (reset() reuses
  // the table for the next building without reallocating)
  constructor(width, capacity = 16) {
    this.width = width;
    this.slots = new Int32Array(0);
    this.keys = new Uint32Array(0);
    this.used = new Int32Array(0);
    this.count = 0;
    this.reset(capacity);
  }

  reset(capacity) {
    let size = 16;
    while (size < 2 * capacity) size *= 2;
    if (size > this.slots.length) {
      this.slots = new Int32Array(size).fill(-1);
      this.used = new Int32Array(size);
    } else {
      for (let i = 0; i < this.count; i++) this.slots[this.used[i]] = -1;
    }
    this.mask = size - 1;
    if (this.keys.length < this.width * capacity) this.keys = new Uint32Array(this.width * capacity);
    this.count = 0;
    return this;
  }

  // The id of the key in k[0..width) (a reused scratch array), new ids in order.
  id(k) {
    const w = this.width;
    let h = 2166136261;
    for (let i = 0; i < w; i++) h = Math.imul(h ^ k[i], 16777619);
    h ^= h >>> 15;
    let s = h & this.mask;
    for (;;) {
      const id = this.slots[s];
      if (id < 0) break;
      let same = true;
      for (let i = 0; i < w; i++) if (this.keys[w * id + i] !== k[i]) { same = false; break; }
      if (same) return id;
      s = (s + 1) & this.mask;
    }
    const id = this.count++;
    this.slots[s] = id;
    this.used[id] = s;
    for (let i = 0; i < w; i++) this.keys[w * id + i] = k[i];
    return id;
  }
}
