// client/src/core/priority_queue.js: start order by priority, the job bound, and
// dropping waiting items.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { PriorityQueue } from '../../client/src/core/priority_queue.js';

const byValue = (a, b) => b.p - a.p || a.id - b.id;

test('next() hands out the highest priority first and at most maxJobs at once', () => {
  const q = new PriorityQueue({ maxJobs: 2, compare: byValue });
  for (const [id, p] of [[0, 1], [1, 5], [2, 3], [3, 5]]) q.add({ id, p });
  q.sort();
  assert.deepEqual([q.next().id, q.next().id], [1, 3], 'equal priorities start in id order');
  assert.equal(q.next(), undefined, 'two jobs are running');
  assert.equal(q.length, 2);
  q.done();
  assert.equal(q.next().id, 2);
  q.done();
  q.done();
  assert.equal(q.next().id, 0);
  assert.equal(q.next(), undefined, 'nothing waits');
});

test('retain() keeps the chosen items in order and returns the dropped ones', () => {
  const q = new PriorityQueue({ maxJobs: 1, compare: byValue });
  for (let id = 0; id < 5; id++) q.add({ id, p: id });
  const dropped = q.retain((item) => item.id % 2 === 0);
  assert.deepEqual(dropped.map((i) => i.id), [1, 3]);
  assert.deepEqual(q.items.map((i) => i.id), [0, 2, 4]);
  q.sort();
  assert.equal(q.next().id, 4);
  q.clear();
  assert.equal(q.length, 0);
});
