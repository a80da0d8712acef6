// Requests waiting to start, highest priority first, with at most maxJobs running
// at once (the shape of 3DTilesRendererJS's PriorityQueue). It orders and counts;
// starting a job and reporting its end are the caller's.
export class PriorityQueue {
  // compare(a, b) < 0 when a should start before b; it must be a total order so
  // the start order is deterministic.
  constructor({ maxJobs = 4, compare }) {
    this.maxJobs = maxJobs;
    this.compare = compare;
    this.items = [];
    this.running = 0;
  }

  get length() {
    return this.items.length;
  }

  add(item) {
    this.items.push(item);
  }

  // Keeps the waiting items for which keep(item) is true; returns the dropped ones.
  retain(keep) {
    const dropped = [];
    this.items = this.items.filter((item) => keep(item) || (dropped.push(item), false));
    return dropped;
  }

  // Re-sorts by the current priorities (they change with the view).
  sort() {
    this.items.sort(this.compare);
  }

  // The next item to start, counted as running, or undefined when maxJobs are
  // running or nothing waits.
  next() {
    if (this.running >= this.maxJobs || this.items.length === 0) return undefined;
    this.running += 1;
    return this.items.shift();
  }

  // A job that next() handed out has ended.
  done() {
    this.running -= 1;
  }

  clear() {
    this.items = [];
  }
}
