#!/usr/bin/env node
// web/js/trace_cache.js without a browser: which GET /api/trace the frozen views ask for, when
// (once per view, not offline, not at once after a failure, one at a time), which answers are
// drawn (not one for a view left meanwhile, nor one of an older load), and the view of a frame.
//
//   node tests/web/trace_cache.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const { downloadQuery, frameView, TraceCache, traceQuery } = await import(pathToFileURL(path.join(webDir, 'js/trace_cache.js')).href);

/** A cache whose requests wait until the test answers them, with a clock and deferral by hand. */
function harness({ open = true } = {}) {
  const h = { asked: [], deferred: [], now: 10000, open, accepted: [] };
  h.cache = new TraceCache({
    fetchTrace: (t0, t1) => new Promise((resolve, reject) => h.asked.push({ t0, t1, resolve, reject })),
    accept: (msg) => { h.accepted.push(msg); return msg.epoch !== 'old'; },
    build: (msg) => ({ store: { name: msg.name }, runs: new Map([['other', { name: `${msg.name}/other` }]]) }),
    isOpen: () => h.open,
    now: () => h.now,
    defer: (fn) => h.deferred.push(fn),
  });
  /** Runs the deferred asks; returns their promises. */
  h.flush = () => h.deferred.splice(0).map((fn) => fn());
  return h;
}

test('the query: every run in one answer, the range when zoomed, at most 20000 points', () => {
  assert.equal(String(traceQuery(null, null, 300)), 'max_points=1200&runs=all');
  assert.equal(String(traceQuery(10, 20, 300)), 'max_points=1200&from=10&to=20&runs=all');
  assert.equal(String(traceQuery(-5, -5, 9000)), 'max_points=20000&from=0&to=-4.999&runs=all', 'never empty, never before 0');
});

test('a download: the zoomed range, else the whole run, at full resolution', () => {
  assert.equal(String(downloadQuery('csv', { mode: 'live', t0: 5, t1: 9, span: 120 })), 'format=csv&max_points=1000000');
  assert.equal(String(downloadQuery('mat', { mode: 'range', t0: -1, t1: 9, span: 120 })), 'format=mat&max_points=1000000&from=0&to=9');
});

test('a view asks once, after the deferral, and its answer is drawn', async () => {
  const h = harness();
  h.cache.want('w:1', null, null);
  h.cache.want('w:1', null, null);
  assert.equal(h.deferred.length, 1, 'asked once for one view');
  assert.equal(h.asked.length, 0, 'not before the deferral');
  const [done] = h.flush();
  assert.deepEqual(h.asked.map(({ t0, t1 }) => [t0, t1]), [[null, null]]);
  assert.equal(h.cache.holds('w:1'), false, 'not until it comes');
  h.asked[0].resolve({ epoch: 1, name: 'a' });
  await done;
  assert.equal(h.cache.holds('w:1'), true);
  assert.deepEqual(h.cache.store, { name: 'a' });
  assert.deepEqual(h.cache.runs.get('other'), { name: 'a/other' });
  h.cache.want('w:1', null, null);
  assert.equal(h.deferred.length, 0, 'held: not asked again');
});

test('an answer for a view left meanwhile is not drawn; one of an older load is dropped', async () => {
  const h = harness();
  h.cache.want('r:1', 0, 10);
  const [first] = h.flush();
  h.cache.want('r:2', 0, 5); // the user zoomed again while the first was coming
  h.asked[0].resolve({ epoch: 1, name: 'first' });
  await first;
  assert.equal(h.cache.holds('r:1'), false);
  assert.equal(h.cache.store, null);
  const [second] = h.flush();
  h.asked[1].resolve({ epoch: 'old', name: 'second' });
  await second;
  assert.equal(h.cache.holds('r:2'), false, 'an older load is not drawn');
  assert.equal(h.accepted.length, 2, 'every answer is shown to accept (it follows newer loads)');
  h.cache.want('r:2', 0, 5);
  assert.equal(h.deferred.length, 1, 'and the view asks again');
});

test('one request at a time: an ask while one is out gives way, the next frame asks again', async () => {
  const h = harness();
  h.cache.want('r:1', 0, 10);
  const [first] = h.flush();
  h.cache.want('r:2', 0, 5);
  const [second] = h.flush();
  await second;
  assert.equal(h.asked.length, 1, 'the second did not ask while the first was out');
  h.cache.want('r:2', 0, 5);
  assert.equal(h.deferred.length, 1, 'it may ask again');
  h.asked[0].resolve({ epoch: 1, name: 'first' });
  await first;
  const [again] = h.flush();
  h.asked[1].resolve({ epoch: 1, name: 'second' });
  await again;
  assert.equal(h.cache.holds('r:2'), true);
});

test('offline nothing is asked; after a failure not for two seconds', async () => {
  const h = harness({ open: false });
  h.cache.want('w:1', null, null);
  assert.equal(h.deferred.length, 0, 'offline: the live store stands in');
  h.open = true;
  h.cache.want('w:1', null, null);
  const [done] = h.flush();
  h.asked[0].reject(new Error('502'));
  await done;
  assert.equal(h.cache.holds('w:1'), false);
  h.now += 1999;
  h.cache.want('w:1', null, null);
  assert.equal(h.deferred.length, 0, 'not within 2 s of the failure');
  h.now += 1;
  h.cache.want('w:1', null, null);
  assert.equal(h.deferred.length, 1, 'asked again after 2 s');
});

test('a frame\'s view: live window, paused whole run and zoom, each from the store it is held in', async () => {
  const h = harness();
  const live = { firstT: 5, lastT: 50, name: 'live' };
  const view = { mode: 'live', t0: 0, t1: 0, span: 20 };
  assert.deepEqual(frameView({ view, running: true, liveEdge: 49.5, live, gen: 0, cache: h.cache }), [29.5, 49.5, live]);
  assert.equal(h.deferred.length, 0, 'running: no trace');
  // Paused: the whole run, from the live store until the trace of this history comes.
  assert.deepEqual(frameView({ view, running: false, liveEdge: 0, live, gen: 3, cache: h.cache }), [0, 50, live]);
  const [done] = h.flush();
  const traced = { firstT: 0, lastT: 50.5 };
  h.cache.build = () => ({ store: traced, runs: new Map() });
  h.asked[0].resolve({ epoch: 1 });
  await done;
  assert.deepEqual(frameView({ view, running: false, liveEdge: 0, live, gen: 3, cache: h.cache }), [0, 50.5, traced]);
  // A new history (generation 4): the old trace is not drawn, the new one is asked for.
  assert.deepEqual(frameView({ view, running: false, liveEdge: 0, live, gen: 4, cache: h.cache }), [0, 50, live]);
  assert.equal(h.deferred.length, 1);
  h.flush();
  // Zoomed: the range, whatever the run does.
  const zoom = { ...view, mode: 'range', t0: 10, t1: 12 };
  assert.deepEqual(frameView({ view: zoom, running: true, liveEdge: 49.5, live, gen: 4, cache: h.cache }), [10, 12, live]);
  await Promise.all(h.flush());
  assert.equal(h.asked.length, 2, 'one request at a time: the whole run\'s is still out');
  h.asked[1].resolve({ epoch: 1 });
  await new Promise((r) => setImmediate(r));
  frameView({ view: zoom, running: true, liveEdge: 49.5, live, gen: 4, cache: h.cache });
  h.flush();
  assert.deepEqual(h.asked.slice(2).map(({ t0, t1 }) => [t0, t1]), [[10, 12]], 'then the range is asked for');
});
