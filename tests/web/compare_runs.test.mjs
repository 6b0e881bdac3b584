#!/usr/bin/env node
// web/js/compare.js, columns_frame.js and epoch.js without a browser: every run of a session
// taken from batches in either /ws encoding ("runs": [{name, status, t, e, ...}]; the compact
// one's header runs and "K.CH" columns), one history of every run with the batches that came
// before it put back, what a run's state says, and the epoch that tells a batch of an older load
// from the one shown. The e2e story (dashboard_e2e.test.mjs) sees the same through the page.
//
//   node tests/web/compare_runs.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const load = (name) => import(pathToFileURL(path.join(webDir, 'js', name)).href);
const { CompareRuns, RUN_COLOURS } = await load('compare.js');
const { HistoryParts, decodeColumnsFrame } = await load('columns_frame.js');
const { EpochGate } = await load('epoch.js');

const runs = (...names) => names.map((name, i) => ({ name, controller: name, status: 'ok', metrics: { max_abs_e: i } }));

/**
 * A compact frame as server/INTERFACES.md "Compact encoding" lays it out: magic, header length,
 * the header padded to 8 bytes, then the columns (float64 ones first), little-endian.
 */
function frame(header, columns) {
  const specs = Object.entries(columns).sort(([, a], [, b]) => (b.f64 ? 1 : 0) - (a.f64 ? 1 : 0));
  let head = JSON.stringify({ ...header, points: specs[0]?.[1].values.length ?? 0, columns: specs.map(([n, c]) => `${n}:${c.f64 ? 'f64' : 'f32'}`) });
  head += ' '.repeat((8 - ((8 + head.length) % 8)) % 8);
  const body = specs.reduce((n, [, c]) => n + c.values.length * (c.f64 ? 8 : 4), 0);
  const buf = new ArrayBuffer(8 + head.length + body);
  const bytes = new Uint8Array(buf);
  bytes.set([0x48, 0x53, 0x43, 0x31]);
  const view = new DataView(buf);
  view.setUint32(4, head.length, true);
  bytes.set(new TextEncoder().encode(head), 8);
  let at = 8 + head.length;
  for (const [, c] of specs) {
    for (const v of c.values) {
      if (c.f64) view.setFloat64(at, v ?? NaN, true);
      else view.setFloat32(at, v ?? NaN, true);
      at += c.f64 ? 8 : 4;
    }
  }
  return buf;
}

/** A batch as the JSON encoding has it: every run's rows at the times `t`. */
function jsonBatch(t, byRun, epoch = 1) {
  return { type: 'samples', epoch, state: { running: true, status: 'ok' }, runs: Object.entries(byRun).map(([name, c]) => ({ name, status: 'ok', t, ...c })) };
}

/** The same batch through a compact frame and decodeColumnsFrame. */
function binaryBatch(t, byRun, epoch = 1) {
  const header = { type: 'samples', epoch, state: { running: true, status: 'ok' }, runs: Object.keys(byRun).map((name) => ({ name, status: 'ok' })) };
  const columns = {};
  Object.entries(byRun).forEach(([, c], k) => {
    columns[`${k}.t`] = { f64: true, values: t };
    for (const ch of Object.keys(c)) columns[`${k}.${ch}`] = { f64: false, values: c[ch] };
  });
  return decodeColumnsFrame(frame(header, columns));
}

const rows = (store) => {
  const out = [];
  for (let i = 0; i < store.length; i++) out.push([store.at('t', i), store.at('e', i), store.at('ev', i), store.at('F', i)]);
  return out;
};

const row = (e, ev, F) => ({ e, ev, F });

for (const [encoding, make] of [['JSON', jsonBatch], ['compact', binaryBatch]]) {
  test(`${encoding} batches fill each other run's store, row for row, NaN where it ended`, () => {
    const c = new CompareRuns();
    c.setRuns(runs('adaptive', 'fixed_gain', 'pid'));
    assert.deepEqual(c.others, ['fixed_gain', 'pid']);
    assert.deepEqual([...c.colours.values()], RUN_COLOURS.slice(0, 2));
    c.batch(make([1, 2], {
      adaptive: row([0, 0], [0, 0], [0, 0]),
      fixed_gain: row([0.5, 0.25], [1, 2], [10, 20]),
      pid: row([-0.5, null], [3, null], [30, null]),
    }));
    assert.deepEqual(rows(c.stores.get('fixed_gain')), [[1, 0.5, 1, 10], [2, 0.25, 2, 20]]);
    const pid = rows(c.stores.get('pid'));
    assert.deepEqual(pid[0], [1, -0.5, 3, 30]);
    assert.equal(pid[1][0], 2);
    assert.ok(pid[1].slice(1).every(Number.isNaN), `an ended run's row is NaN: ${pid[1]}`);
    assert.equal(c.info.get('pid').t, undefined, 'the table keeps no columns');
  });

  test(`${encoding}: a single run is a batch of one run and nothing to overlay`, () => {
    const c = new CompareRuns();
    const msg = make([1, 2], { '': row([0.1, 0.2], [0, 0], [5, 6]) });
    c.batch(msg);
    assert.deepEqual(c.names, ['']);
    assert.equal(c.active, false);
    assert.equal(c.stores.size, 0);
    assert.deepEqual(Array.from(msg.runs[0].t), [1, 2], 'run 0\'s columns are where the page reads them');
    assert.equal(msg.runs[0].F[1], 6);
  });
}

test('a batch of one run ends the comparison; one of several starts a new one', () => {
  const c = new CompareRuns();
  c.setRuns(runs('adaptive', 'pid'));
  const g = c.generation;
  c.batch(jsonBatch([1], { '': row([0], [0], [0]) }));
  assert.equal(c.active, false);
  assert.equal(c.stores.size, 0);
  assert.ok(c.generation > g);
  c.batch(jsonBatch([0.01], { fixed_gain: row([0], [0], [0]), pid: row([1], [2], [3]) }));
  assert.deepEqual(c.names, ['fixed_gain', 'pid']);
  assert.deepEqual(rows(c.stores.get('pid')), [[0.01, 1, 2, 3]]);
});

test('the history (every run\'s, in parts) replaces the stores and the batches since the hello come back after it', () => {
  const c = new CompareRuns();
  const state = { runs: runs('adaptive', 'fixed_gain', 'pid') };
  c.hello(state);
  // The compact encoding sends the history behind the first live batches.
  c.batch(binaryBatch([5, 6], { adaptive: row([0, 0], [0, 0], [0, 0]), fixed_gain: row([5, 6], [0, 0], [0, 0]), pid: row([-5, -6], [0, 0], [0, 0]) }));
  assert.ok(c.waiting, 'the history still to come');
  const head = { type: 'history', epoch: 1, parts: 4,
    runs: [{ name: 'adaptive', points: 0 }, { name: 'fixed_gain', points: 1 }, { name: 'pid', points: 3 }] };
  const part = (p, k, t, e) => decodeColumnsFrame(frame({ ...head, part: p }, {
    [`${k}.t`]: { f64: true, values: t }, [`${k}.e`]: { f64: false, values: e }, [`${k}.ev`]: { f64: false, values: t.map(() => 0) },
    [`${k}.F`]: { f64: false, values: t.map(() => 0) } }));
  const parts = new HistoryParts();
  assert.equal(parts.add(part(0, 0, [], [])), null);
  assert.equal(parts.add(part(1, 1, [4], [4])), null);
  assert.equal(parts.add(part(2, 2, [3, 4], [-3, -4])), null);
  const whole = parts.add(part(3, 2, [5], [-5]));
  assert.ok(whole, 'the last part makes the whole');
  assert.deepEqual(whole.runs.map((r) => Array.from(r.t)), [[], [4], [3, 4, 5]]);
  c.history(whole);
  assert.deepEqual(rows(c.stores.get('pid')).map((r) => r.slice(0, 2)), [[3, -3], [4, -4], [5, -5], [6, -6]]);
  assert.deepEqual(rows(c.stores.get('fixed_gain')).map((r) => r.slice(0, 2)), [[4, 4], [5, 5], [6, 6]]);
  assert.equal(c.waiting, null, 'the history in: nothing kept');
  c.history({ type: 'history', runs: [{ name: 'adaptive' }, { name: 'nobody', t: [1], e: [1] }] }); // a run not compared: ignored
  assert.equal(c.stores.has('nobody'), false);
});

test('a part that went missing drops that history', () => {
  const parts = new HistoryParts();
  const head = { type: 'history', epoch: 1, parts: 2, runs: [{ name: '', points: 2 }] };
  const part = (p) => decodeColumnsFrame(frame({ ...head, part: p }, { '0.t': { f64: true, values: [p] } }));
  assert.equal(parts.add(part(1)), null, 'part 1 without part 0');
  assert.equal(parts.add(part(0)), null);
  assert.ok(parts.add(part(1)));
});

test('a frame\'s column of no run is refused', () => {
  assert.throws(() => decodeColumnsFrame(frame({ type: 'samples', runs: [{ name: '' }] }, { '1.t': { f64: true, values: [1] } })), /of no run/);
});

test('a batch or history of an older epoch than the one shown is dropped; a newer one is followed', () => {
  const gate = new EpochGate();
  gate.reset(5); // the hello's
  assert.equal(gate.see(5), 'current');
  assert.equal(gate.see(4), 'old', 'in flight when load 5 was published');
  assert.equal(gate.see(6), 'new', 'the session moved on: read the history again');
  assert.equal(gate.epoch, 6);
  assert.equal(gate.see(5), 'old', 'once 6 is shown, 5 is old');
  assert.equal(gate.see(6), 'current');
  gate.reset(2); // a reconnect to a restarted server: its hello is the truth
  assert.equal(gate.see(2), 'current');
  assert.equal(gate.see(3), 'new');
});

for (const [encoding, make] of [['JSON', jsonBatch], ['compact', binaryBatch]]) {
  test(`${encoding}: a batch of an older epoch changes nothing; one of a newer epoch starts afresh`, () => {
    const c = new CompareRuns();
    c.hello({ epoch: 7, runs: runs('adaptive', 'pid') });
    c.history({ type: 'history', epoch: 7, runs: [{ name: 'adaptive', t: [1] }, { name: 'pid', t: [1], e: [1], ev: [0], F: [0] }] });
    assert.equal(c.batch(make([2], { adaptive: row([0], [0], [0]), pid: row([2], [0], [0]) }, 7)), 'current');
    const before = rows(c.stores.get('pid'));
    const generation = c.generation;
    // Load 6's last batch, still in flight when load 7 was published, under the same run names.
    assert.equal(c.batch(make([3], { adaptive: row([0], [0], [0]), pid: row([99], [0], [0]) }, 6)), 'old');
    assert.deepEqual(rows(c.stores.get('pid')), before, 'an older load\'s rows are not drawn');
    assert.equal(c.generation, generation);
    assert.equal(c.history({ type: 'history', epoch: 6, runs: [{ name: 'adaptive', t: [] }, { name: 'pid', t: [0.5], e: [5] }] }), 'old');
    assert.deepEqual(rows(c.stores.get('pid')), before, 'nor its history');
    // Load 8, of the same names: what is held is load 7's, so the stores start empty.
    assert.equal(c.batch(make([0.01], { adaptive: row([0], [0], [0]), pid: row([8], [0], [0]) }, 8)), 'new');
    assert.deepEqual(rows(c.stores.get('pid')), [[0.01, 8, 0, 0]]);
    assert.ok(c.waiting, 'load 8\'s history is to come, the batches until then kept');
    assert.equal(c.epochs.epoch, 8);
  });
}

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
