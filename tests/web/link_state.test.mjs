#!/usr/bin/env node
// web/js/link_state.js without a browser: the batches lost between those that arrived (only
// while the simulation runs, afresh on each connection) and the waits before reconnecting.
//
//   node tests/web/link_state.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const { BatchGaps, retryDelay } = await import(pathToFileURL(path.join(webDir, 'js/link_state.js')).href);

const running = { running: true, status: 'ok' };
const batch = (seq, state = running) => ({ type: 'samples', seq, state });

test('a gap between two batches of a running simulation is a loss', () => {
  const g = new BatchGaps();
  for (const m of [batch(1), batch(2), batch(5), batch(6)]) g.take(m);
  assert.equal(g.missed, 2);
  assert.equal(g.lastRunning, true);
});

test('no loss across a pause, a stop, a new connection, or from other messages', () => {
  const g = new BatchGaps();
  g.take(batch(1));
  g.take(batch(9, { running: false, status: 'ok' })); // paused: the server sends no empty batch
  g.take(batch(20));
  assert.equal(g.missed, 0, 'the batch after a paused one');
  g.take(batch(30, { running: true, status: 'diverged' }));
  g.take(batch(40));
  assert.equal(g.missed, 0, 'a run that stopped');
  g.connected();
  assert.equal(g.lastRunning, false);
  g.take(batch(1));
  g.take(batch(2));
  assert.equal(g.missed, 0, 'a new connection numbers its batches afresh');
  g.take({ type: 'event', seq: 99 });
  g.take({ type: 'samples', state: running });
  g.take(batch(3));
  assert.equal(g.missed, 0, 'events and batches without seq do not count');
  g.take(batch(5));
  assert.equal(g.missed, 1, 'counted since the page loaded');
});

test('the waits before reconnecting: 0.5 s doubling to 5 s, 10 % jitter either way', () => {
  assert.deepEqual([1, 2, 3, 4, 5, 9].map((a) => retryDelay(a, () => 0.5)), [500, 1000, 2000, 4000, 5000, 5000]);
  assert.equal(retryDelay(1, () => 0), 450);
  assert.ok(Math.abs(retryDelay(5, () => 1) - 5500) < 1e-9);
});
