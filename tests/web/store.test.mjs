#!/usr/bin/env node
// web/js/store.js without a browser: the rows a view over [t0, t1] hands the plots, as they are
// when few, else decimated per bucket of time to each channel's minimum and maximum in the order
// they occur (the edge rows exact, NaN a gap), also across the ring's wrap.
//
//   node tests/web/store.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const { ColumnStore } = await import(pathToFileURL(path.join(webDir, 'js/store.js')).href);

/** A store of t = 0, 1, ..., n-1 with e = f(t). */
function storeOf(n, f, capacity = 1024) {
  const s = new ColumnStore(capacity, ['t', 'e']);
  s.appendColumns({ t: Array.from({ length: n }, (_, i) => i), e: Array.from({ length: n }, (_, i) => f(i)) });
  return s;
}

test('few rows: those in the range and one on each side, NaN as a gap', () => {
  const s = storeOf(20, (t) => (t === 6 ? NaN : 10 * t));
  const v = s.view(5, 8, 100, ['e']);
  assert.deepEqual(v.t, [4, 5, 6, 7, 8], 'the row before t0; t1 falls on a row');
  assert.deepEqual(v.e, [40, 50, null, 70, 80]);
  assert.equal(v.points, 5);
  assert.deepEqual(s.view(5, 7.5, 100, ['e']).t, [4, 5, 6, 7, 8], 'the row after a t1 between rows');
  assert.deepEqual(s.view(0, 3, 100, ['e']).t, [0, 1, 2, 3], 'nothing before the first row');
});

test('an empty range or store has no rows', () => {
  const s = storeOf(20, (t) => t);
  for (const [t0, t1] of [[5, 5], [6, 5]]) assert.deepEqual(s.view(t0, t1, 100, ['e']), { t: [], e: [], points: 0 }, `[${t0}, ${t1}]`);
  assert.deepEqual(new ColumnStore(8, ['t', 'e']).view(0, 10, 100, ['e']), { t: [], e: [], points: 0 });
});

test('many rows: each bucket keeps its extremes in their order, at its first and last time', () => {
  // 0..999 in 10 buckets of 100 s; a peak at 250 and a trough at 280 in the third bucket.
  const s = storeOf(1000, (t) => (t === 250 ? 1e3 : t === 280 ? -1e3 : 0));
  const v = s.view(0, 999, 10, ['e']);
  assert.equal(v.points, 1000);
  assert.equal(v.t[0], 0, 'the first row exact');
  assert.equal(v.t.at(-1), 999, 'the last row exact');
  assert.ok(v.t.length <= 2 * 10 + 4, `decimated to ${v.t.length} rows`);
  const at = v.t.indexOf(200);
  assert.deepEqual(v.t.slice(at, at + 2), [200, 299], "the bucket's first and last time");
  assert.deepEqual(v.e.slice(at, at + 2), [1e3, -1e3], 'the maximum first: it came first');
  assert.deepEqual(v.e.filter((x) => x !== 0), [1e3, -1e3], 'nothing else but zeros');
  for (let i = 1; i < v.t.length; i++) assert.ok(v.t[i] > v.t[i - 1], 'times increase');
});

test('a bucket of NaN only is a gap; a bucket of one row keeps it as it is', () => {
  const s = storeOf(1000, (t) => (t >= 300 && t < 400 ? NaN : t));
  const v = s.view(0, 999, 10, ['e']);
  const at = v.t.indexOf(300);
  assert.deepEqual([v.e[at], v.e[at + 1]], [null, null]);
  // 0..99 densely, then 1000, 2000, ... 9000: one row in each bucket of 900 s after the first.
  const sparse = new ColumnStore(256, ['t', 'e']);
  const t = [...Array.from({ length: 100 }, (_, i) => i), ...Array.from({ length: 9 }, (_, i) => 1000 * (i + 1))];
  sparse.appendColumns({ t, e: t.map((x) => -x) });
  const w = sparse.view(0, 9000, 10, ['e']);
  assert.deepEqual(w.t, [0, 1, 99, 1000, 2000, 3000, 4000, 5000, 6000, 7000, 8000, 9000]);
  assert.deepEqual(w.e, w.t.map((x) => -x), 'a lone row as it is, once');
});

test('across the ring wrap: the newest rows in their order', () => {
  const s = storeOf(300, (t) => t, 256); // 44 overwritten
  assert.equal(s.firstT, 44);
  const few = s.view(100, 110, 100, ['e']);
  assert.deepEqual(few.t, Array.from({ length: 12 }, (_, i) => 99 + i));
  const many = s.view(44, 299, 4, ['e']);
  assert.equal(many.t[0], 44);
  assert.equal(many.t.at(-1), 299);
  assert.deepEqual(many.e, many.t, 'e = t: each extreme at its own time');
});
