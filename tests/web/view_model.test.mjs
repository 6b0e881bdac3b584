#!/usr/bin/env node
// web/js/view_model.js without a browser: the live window's gliding edge, the zoom, the view's
// label, the mode bands and fault markers a run's events and fault list make, and the stream's
// counters.
//
//   node tests/web/view_model.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const vm = await import(pathToFileURL(path.join(webDir, 'js/view_model.js')).href);
const { num } = await import(pathToFileURL(path.join(webDir, 'js/format.js')).href);

test('the live edge glides to the newest time over 1.5 batch intervals', () => {
  const g = new vm.Glide();
  g.arrived(10, 1000, true); // the first batch: a jump
  assert.equal(g.time(1000), 10);
  g.arrived(11, 1033, false);
  assert.equal(g.interval, 33, 'a batch 33 ms after the last keeps the interval');
  assert.equal(g.time(1033), 10, 'it starts from where it was shown');
  assert.ok(Math.abs(g.time(1033 + 0.75 * 33) - 10.5) < 1e-12, 'half way at 0.75 intervals');
  assert.equal(g.time(1033 + 2 * 33), 11, 'and there after 1.5');
  g.arrived(0, 1100, true);
  assert.equal(g.time(1100), 0, 'rewound: no glide backwards');
  // The interval follows the batches, within 16..200 ms.
  for (let i = 1; i <= 50; i++) g.arrived(i, 1100 + 1000 * i, false);
  assert.equal(g.interval, 200);
});

test('zooming keeps the time under the cursor where it is', () => {
  assert.deepEqual(vm.zoomedRange(0, 100, 0.5, 25), [12.5, 62.5]);
  assert.deepEqual(vm.zoomedRange(0, 100, 2, 50), [-50, 150]);
  const [a, b] = vm.zoomedRange(10, 10.01, 0.1, 10);
  assert.ok(Math.abs(b - a - 0.05) < 1e-12, 'never narrower than 50 ms');
});

test('the live window and the whole run', () => {
  assert.deepEqual(vm.liveWindow(300, 120), [180, 300]);
  assert.deepEqual(vm.liveWindow(30, 120), [0, 30]);
  assert.deepEqual(vm.liveWindow(0, 120), [0, 1e-3], 'never empty');
  assert.deepEqual(vm.wholeRun(0.01, 250), [0, 250]);
  assert.deepEqual(vm.wholeRun(NaN, NaN), [0, 1], 'an empty store: one second');
  assert.deepEqual(vm.wholeRun(-2, 0.5), [-2, 0.5]);
});

test('a view change makes a new view and leaves the old one as it was', () => {
  const live = Object.freeze({ mode: 'live', t0: 0, t1: 0, span: 120 });
  const zoomed = vm.rangeView(live, 10, 20);
  assert.deepEqual(zoomed, { mode: 'range', t0: 10, t1: 20, span: 120 });
  assert.equal(vm.rangeView(live, 20, 20), live, 'an empty range changes nothing');
  assert.equal(vm.rangeView(live, 20, 10), live);
  assert.deepEqual(vm.liveView(zoomed), { mode: 'live', t0: 10, t1: 20, span: 120 });
  assert.deepEqual(vm.spanView(live, 30), { mode: 'live', t0: 0, t1: 0, span: 30 });
  assert.equal(vm.spanView(live, NaN), live, 'a span that is not a number changes nothing');
  assert.equal(vm.spanView(live, 0), live);
});

test('the view label says zoomed, live or paused', () => {
  assert.equal(vm.viewLabel({ mode: 'range', t0: 12.5, t1: 62.5, span: 120 }, true, num), 'zoomed: 12.5–62.5 s');
  assert.equal(vm.viewLabel({ mode: 'live', t0: 0, t1: 0, span: 120 }, true, num), 'live: last 120 s');
  assert.equal(vm.viewLabel({ mode: 'live', t0: 0, t1: 0, span: 120 }, false, num), 'paused: whole run');
});

test('modes by time reach to the next one, modes by position follow the run\'s mode events', () => {
  const byTime = [{ from: 0, label: 'M1' }, { from: 100, label: 'M2' }];
  assert.deepEqual(vm.modeIntervals(byTime, [], 400), [
    { t0: 0, t1: 100, index: 0, label: 'M1' }, { t0: 100, t1: 400, index: 1, label: 'M2' }]);
  const byPosition = [{ from: null, label: 'tunnel' }, { from: null, label: 'slope' }];
  const events = [
    { kind: 'mode', mode: 2, t: 50 },
    { kind: 'scenario', t: 0 }, // a new load: what came before is another run's
    { kind: 'mode', mode: 1, t: 0 }, // the mode it starts in: no band of zero length
    { kind: 'mode', mode: 2, t: 80 },
    { kind: 'fault_start', t: 90, motor: 1, fault_id: 1 },
  ];
  assert.deepEqual(vm.modeIntervals(byPosition, events, 300), [
    { t0: 0, t1: 80, index: 0, label: 'tunnel' }, { t0: 80, t1: 300, index: 1, label: 'slope' }]);
  assert.deepEqual(vm.runEvents([{ kind: 'mode' }, { kind: 'control', action: 'reset' }, { kind: 'gains' }]), [{ kind: 'gains' }]);
});

test('fault markers: past ones from the events, scheduled ones from the list, each once', () => {
  const events = [
    { kind: 'fault_start', t: 600, motor: 1, fault_id: 1 },
    { kind: 'fault_repaired', t: 650, fault_id: 1 },
    { kind: 'fault_start', t: 700, motor: 2, fault_id: 2 },
  ];
  const faults = [
    { id: 2, motor: 2, from: 700, to: 800 }, // already started: the event's marker stands
    { id: 3, motor: 4, from: 900, to: null },
  ];
  assert.deepEqual(vm.faultMarks(events, faults), [
    { t: 600, label: 'motor 1 fails (#1)', end: false },
    { t: 650, label: '#1 repaired', end: true },
    { t: 700, label: 'motor 2 fails (#2)', end: false },
    { t: 800, label: '#2 ends', end: true },
    { t: 900, label: 'motor 4 fails (#3)', end: false },
  ]);
});

test('a frame redraws only when what it draws changed', () => {
  const g = new vm.RedrawGate();
  const f = { t0: 0, t1: 10, source: 's', version: 3, runsVersion: 1, width: 800 };
  assert.equal(g.due(f), true, 'the first frame');
  assert.equal(g.due({ ...f }), false, 'the same again');
  for (const [k, v] of Object.entries({ t0: 1, t1: 11, source: 't', version: 4, runsVersion: 2, width: 400 })) {
    assert.equal(g.due({ ...f, [k]: v }), true, `${k} changed`);
    assert.equal(g.due({ ...f }), true, `${k} back`);
  }
  g.markersMoved();
  assert.equal(g.due({ ...f }), true, 'the markers moved');
  assert.equal(g.due({ ...f }), false);
});

test('what an event makes the page read again', () => {
  const none = { runs: false, markers: false, faults: false, gains: false, all: false };
  const of = (e, comparing = false) => vm.eventRefreshes(e, comparing);
  assert.deepEqual(of({ kind: 'fault_injected' }), { ...none, markers: true, faults: true });
  assert.deepEqual(of({ kind: 'fault_end' }), { ...none, markers: true, faults: true });
  assert.deepEqual(of({ kind: 'gains' }), { ...none, gains: true });
  assert.deepEqual(of({ kind: 'scenario' }), { ...none, markers: true, all: true });
  assert.deepEqual(of({ kind: 'mode', mode: 2 }), { ...none, markers: true });
  assert.deepEqual(of({ kind: 'control', action: 'start' }), { ...none, markers: true });
  assert.deepEqual(of({ kind: 'control', action: 'reset' }), { ...none, markers: true, faults: true });
  assert.deepEqual(of({ kind: 'control', action: 'start' }, true), { ...none, markers: true, runs: true }, 'a comparison reads its runs again');
  assert.deepEqual(of({ kind: 'diverged', run: 'pid' }, true), { ...none, runs: true }, 'a run\'s own event');
  assert.deepEqual(of({ kind: 'diverged', run: 'pid' }, false), none);
});

test("the stream's counters count frames, redraws, batches and what an older load sent", () => {
  const s = new vm.StreamStats();
  s.frameSeen();
  s.frameSeen();
  s.redrawn(4);
  s.redrawn(2);
  s.batchTaken(30);
  s.batchTaken(0);
  s.oldDropped();
  assert.deepEqual(structuredClone(s), {
    frames: 2, redraws: 2, renderMs: 2, maxRenderMs: 4, batches: 2, samples: 30, dropped: 1,
  }, 'the last redraw, the slowest, and a batch that added nothing still counted');
  assert.deepEqual(structuredClone(new vm.StreamStats()), {
    frames: 0, redraws: 0, renderMs: 0, maxRenderMs: 0, batches: 0, samples: 0, dropped: 0,
  });
});
