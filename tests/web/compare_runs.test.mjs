#!/usr/bin/env node
// web/js/compare.js without a browser: a comparison's other runs taken from batches in either /ws
// encoding (JSON "runs": [{name, e, ev, F}], or the compact one's header names and NAME.e/ev/F
// columns), their histories ("run": NAME) with the batches that came before them put back, and
// what a run's state says. The e2e story (dashboard_e2e.test.mjs) sees the same through the page.
//
//   node tests/web/compare_runs.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const { CompareRuns, RUN_COLOURS } = await import(pathToFileURL(path.join(webDir, 'js/compare.js')).href);

const runs = (...names) => names.map((name, i) => ({ name, controller: name, status: 'ok', metrics: { max_abs_e: i } }));
const brief = (list) => ({ running: true, status: 'ok', runs: list });

/** A batch as the JSON encoding has it. */
function jsonBatch(t, byRun, state) {
  return { type: 'samples', t, e: t.map(() => 0), state, runs: Object.entries(byRun).map(([name, c]) => ({ name, ...c })) };
}

/** The same batch as decodeColumnsFrame hands it on from a compact frame. */
function binaryBatch(t, byRun, state) {
  const msg = { type: 'samples', t: Float64Array.from(t), e: new Float32Array(t.length), state, runs: Object.keys(byRun) };
  for (const [name, c] of Object.entries(byRun)) {
    for (const k of ['e', 'ev', 'F']) msg[`${name}.${k}`] = Float32Array.from(c[k], (v) => (v === null ? NaN : v));
  }
  return msg;
}

const rows = (store) => {
  const out = [];
  for (let i = 0; i < store.length; i++) out.push([store.at('t', i), store.at('e', i), store.at('ev', i), store.at('F', i)]);
  return out;
};

for (const [encoding, make] of [['JSON', jsonBatch], ['compact', binaryBatch]]) {
  test(`${encoding} batches fill each other run's store, row for row, NaN where it ended`, () => {
    const c = new CompareRuns();
    c.setRuns(runs('adaptive', 'fixed_gain', 'pid'));
    assert.deepEqual(c.others, ['fixed_gain', 'pid']);
    assert.deepEqual([...c.colours.values()], RUN_COLOURS.slice(0, 2));
    c.batch(make([1, 2], {
      fixed_gain: { e: [0.5, 0.25], ev: [1, 2], F: [10, 20] },
      pid: { e: [-0.5, null], ev: [3, null], F: [30, null] },
    }, brief(runs('adaptive', 'fixed_gain', 'pid'))));
    assert.deepEqual(rows(c.stores.get('fixed_gain')), [[1, 0.5, 1, 10], [2, 0.25, 2, 20]]);
    const pid = rows(c.stores.get('pid'));
    assert.deepEqual(pid[0], [1, -0.5, 3, 30]);
    assert.equal(pid[1][0], 2);
    assert.ok(pid[1].slice(1).every(Number.isNaN), `an ended run's row is NaN: ${pid[1]}`);
  });
}

test('a batch without runs in its state ends the comparison; one with others starts a new one', () => {
  const c = new CompareRuns();
  c.setRuns(runs('adaptive', 'pid'));
  const g = c.generation;
  c.batch({ type: 'samples', t: [1], e: [0], state: { running: true, status: 'ok' } });
  assert.equal(c.active, false);
  assert.equal(c.stores.size, 0);
  assert.ok(c.generation > g);
  c.batch(jsonBatch([0.01], { pid: { e: [1], ev: [2], F: [3] } }, brief(runs('fixed_gain', 'pid'))));
  assert.deepEqual(c.names, ['fixed_gain', 'pid']);
  assert.deepEqual(rows(c.stores.get('pid')), [[0.01, 1, 2, 3]]);
});

test('a run\'s history replaces its store and the batches since the hello come back after it', () => {
  const c = new CompareRuns();
  const state = { runs: runs('adaptive', 'fixed_gain', 'pid') };
  c.hello(state);
  // The compact encoding sends the histories behind the first live batches.
  c.batch(binaryBatch([5, 6], { fixed_gain: { e: [5, 6], ev: [0, 0], F: [0, 0] }, pid: { e: [-5, -6], ev: [0, 0], F: [0, 0] } }, brief(state.runs)));
  c.history({ type: 'history', run: 'pid', t: Float64Array.from([3, 4, 5]), e: Float64Array.from([-3, -4, -5]), ev: new Float64Array(3), F: new Float64Array(3) });
  assert.deepEqual(rows(c.stores.get('pid')).map((r) => r.slice(0, 2)), [[3, -3], [4, -4], [5, -5], [6, -6]]);
  assert.ok(c.waiting, 'fixed_gain\'s history still to come');
  c.history({ type: 'history', run: 'fixed_gain', t: [4], e: [4], ev: [0], F: [0] });
  assert.deepEqual(rows(c.stores.get('fixed_gain')).map((r) => r.slice(0, 2)), [[4, 4], [5, 5], [6, 6]]);
  assert.equal(c.waiting, null, 'every history in: nothing kept');
  c.history({ type: 'history', run: 'nobody', t: [1], e: [1] }); // a run not compared: ignored
  assert.equal(c.stores.has('nobody'), false);
});

test('a diverged run keeps its time until a state says it runs again', () => {
  const c = new CompareRuns();
  c.setRuns(runs('adaptive', 'pid'));
  c.event({ kind: 'diverged', run: 'pid', t: 26.4, reason: '|e| exceeds limits.max_abs_e' });
  assert.equal(c.info.get('pid').status, 'diverged');
  assert.equal(c.info.get('pid').diverged_at, 26.4);
  c.setRuns([{ name: 'adaptive', status: 'ok' }, { name: 'pid', status: 'diverged', metrics: { max_abs_e: 5 } }]);
  assert.equal(c.info.get('pid').diverged_at, 26.4, 'a brief state (no time in it) keeps the time');
  assert.equal(c.info.get('pid').controller, 'pid', 'and what the full state said');
  c.setRuns(runs('adaptive', 'pid')); // reset or reload: running again
  assert.equal(c.info.get('pid').status, 'ok');
  assert.equal(c.info.get('pid').diverged_at, undefined);
  c.event({ kind: 'diverged', t: 1 }); // a single run's event: no run named, nothing here
  assert.equal(c.info.get('adaptive').status, 'ok');
});
