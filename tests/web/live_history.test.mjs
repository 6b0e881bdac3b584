#!/usr/bin/env node
// web/js/live_history.js without a browser, on the page's real ColumnStore: the history replaces
// the store and the batches that came before it are put back after it (only those of its load),
// a new load starts empty, and every replacement of the history moves the generation on (a trace
// asked for the old one is then not drawn).
//
//   node tests/web/live_history.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const { LiveHistory } = await import(pathToFileURL(path.join(webDir, 'js/live_history.js')).href);
const { ColumnStore } = await import(pathToFileURL(path.join(webDir, 'js/store.js')).href);

const cols = (t0, n) => ({ t: Array.from({ length: n }, (_, i) => t0 + i), e: Array.from({ length: n }, (_, i) => 10 * (t0 + i)) });
const batch = (epoch, t0, n, state) => ({ type: 'samples', epoch, runs: [cols(t0, n)], ...(state ? { state } : {}) });
const times = (s) => Array.from({ length: s.length }, (_, i) => s.at('t', i));

test('the batches before the history are put back after it, those of its load only', () => {
  const live = new LiveHistory(new ColumnStore(64));
  live.hello();
  live.batch(batch(1, 8, 3), 0);    // 8, 9, 10: arrived before the history
  live.batch(batch(0, 100, 1), 0);  // of an older load: not put back
  const g = live.gen;
  live.history(cols(0, 9), 1);      // 0..8
  assert.deepEqual(times(live.store), [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10], 'the history, then the batches, each time once');
  assert.equal(live.store.at('e', 10), 100);
  assert.ok(live.gen > g, 'a new history: a new generation');
  // After the history, batches append and are no longer kept.
  live.batch(batch(1, 11, 1), 10);
  assert.equal(live.pending, null);
  live.history(cols(0, 2), 1);
  assert.deepEqual(times(live.store), [0, 1], 'a later history replaces all');
});

test('a batch appends; a time that goes back starts over in a new generation', () => {
  const live = new LiveHistory(new ColumnStore(64));
  assert.deepEqual(live.batch(batch(1, 0, 5), 0), { added: 5, rewound: false });
  let g = live.gen;
  assert.deepEqual(live.batch(batch(1, 5, 2, { t: 6 }), 4), { added: 2, rewound: false });
  assert.equal(live.gen, g, 'the run moved on: same history');
  assert.deepEqual(live.batch(batch(1, 0, 2), 6), { added: 2, rewound: true });
  assert.ok(live.gen > g, 'rewound');
  assert.deepEqual(times(live.store), [0, 1]);
  g = live.gen;
  live.batch({ type: 'samples', epoch: 1, runs: [{ t: [] }], state: { t: 0.5 } }, 6);
  assert.ok(live.gen > g, 'the state went back (a reset without samples yet)');
});

test('a new load empties the store and keeps its batches until its history; lost, they are not kept', () => {
  const live = new LiveHistory(new ColumnStore(64));
  live.batch(batch(1, 0, 5), 0);
  const g = live.gen;
  live.newLoad();
  assert.equal(live.store.length, 0);
  assert.ok(live.gen > g);
  live.batch(batch(2, 3, 2), 0);
  assert.equal(live.pending.length, 1);
  live.lost();
  assert.equal(live.pending, null);
  const g2 = live.gen;
  live.replaced();
  assert.ok(live.gen > g2, 'other runs: the trace held is of the old ones');
});
