#!/usr/bin/env node
// web/js/pacing.js without a browser, on a clock driven by hand: a burst under one key ends in one
// call after it settles, keys apart; the throttle runs at most once per interval.
//
//   node tests/web/pacing.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const { Debouncer, Throttle } = await import(pathToFileURL(path.join(webDir, 'js/pacing.js')).href);

/** setTimeout/clearTimeout on a clock that moves by advance(ms). */
function clock() {
  let now = 0;
  let next = 1;
  const due = new Map();
  return {
    setTimeout: (fn, ms) => { due.set(next, { fn, at: now + ms }); return next++; },
    clearTimeout: (id) => due.delete(id),
    advance(ms) {
      now += ms;
      for (const [id, d] of [...due].sort((a, b) => a[1].at - b[1].at)) {
        if (d.at <= now) { due.delete(id); d.fn(); }
      }
    },
  };
}

test('a burst under one key ends in one call, after the last', () => {
  const c = clock();
  const d = new Debouncer(c);
  const calls = [];
  for (let i = 0; i < 5; i++) { d.call('faults', 100, () => calls.push(`faults${i}`)); c.advance(50); }
  assert.deepEqual(calls, []);
  d.call('gains', 100, () => calls.push('gains'));
  c.advance(50);
  assert.deepEqual(calls, ['faults4'], 'the last of the burst, 100 ms after it');
  c.advance(50);
  assert.deepEqual(calls, ['faults4', 'gains'], 'another key is its own');
  d.call('faults', 0, () => calls.push('again'));
  c.advance(0);
  assert.deepEqual(calls.at(-1), 'again');
});

test('the throttle runs once per interval, whatever the calls', () => {
  const c = clock();
  let runs = 0;
  const t = new Throttle(250, () => runs++, c);
  for (let i = 0; i < 10; i++) { t.soon(); c.advance(20); }
  assert.equal(runs, 0, 'not before 250 ms');
  c.advance(50);
  assert.equal(runs, 1, 'once for the ten');
  c.advance(1000);
  assert.equal(runs, 1, 'not again without a call');
  t.soon();
  c.advance(250);
  assert.equal(runs, 2);
});
