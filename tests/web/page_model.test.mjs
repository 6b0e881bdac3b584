#!/usr/bin/env node
// web/js/page_model.js without a browser: the page's state changed only through its functions
// (a state, a full state, the faults, the events, the view), what it hands out frozen, and the
// status line, the mode bands and the markers it derives.
//
//   node tests/web/page_model.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const { MAX_EVENTS, PageModel } = await import(pathToFileURL(path.join(webDir, 'js/page_model.js')).href);

const FULL = {
  scenario: 'paper-case2', duration: 600, motors: 16,
  modes: [{ mode: 1, from: 0, label: 'accelerate' }, { mode: 2, from: 100, label: 'cruise' }],
  faults: [{ id: 1, motor: 3, from: 50, to: null }],
};

test('a state is merged into the one held, which is replaced and frozen, never changed', () => {
  const m = new PageModel();
  const before = m.state;
  assert.equal(m.applyState({ t: 1.5, running: true, speed: 10 }), true, 'paused to running is a change');
  assert.equal(before.t, 0, 'what a reader held stays as it was');
  assert.ok(Object.isFrozen(m.state));
  assert.throws(() => { m.state.t = 3; }, TypeError);
  assert.deepEqual({ t: m.state.t, running: m.state.running, speed: m.state.speed, status: m.state.status }, { t: 1.5, running: true, speed: 10, status: 'ok' });
  assert.equal(m.applyState({ t: 2, running: true }), false, 'still running');
  assert.equal(m.applyState({ t: 2, running: false }), true, 'paused');
  assert.equal(m.toggleAction(), 'start');
  m.applyState({ running: true });
  assert.equal(m.toggleAction(), 'pause');
});

test('a full state sets the run, its modes and faults; the bands reach to its duration', () => {
  const m = new PageModel();
  m.applyFullState(FULL);
  assert.deepEqual(m.meta, { scenario: 'paper-case2', duration: 600, motors: 16 });
  assert.deepEqual(m.faults, FULL.faults);
  assert.notEqual(m.faults, FULL.faults, 'a copy, not the answer itself');
  assert.deepEqual(m.modeBands().map((b) => [b.t0, b.t1, b.label]), [[0, 100, 'accelerate'], [100, 600, 'cruise']]);
  assert.deepEqual(m.faultMarks(), [{ t: 50, label: 'motor 3 fails (#1)', end: false }]);
  m.setFaults([]);
  assert.deepEqual(m.faultMarks(), []);
});

test("the scenario's duration stands in while the state names none", () => {
  const m = new PageModel();
  m.applyFullState({ ...FULL, duration: 0 });
  assert.equal(m.duration(), 0);
  m.setScenario({ duration: 300, controller: { kind: 'adaptive' } });
  assert.equal(m.duration(), 300);
  assert.equal(m.modeBands().at(-1).t1, 300);
});

test('events: the markers read them, the stream adds them, the newest MAX_EVENTS are kept', () => {
  const m = new PageModel();
  m.applyFullState({ ...FULL, faults: [] });
  m.setEvents([{ seq: 1, kind: 'fault_start', t: 20, motor: 2, fault_id: 7 }]);
  m.addEvent({ seq: 2, kind: 'fault_repaired', t: 30, fault_id: 7 });
  assert.deepEqual(m.faultMarks().map((f) => [f.t, f.end]), [[20, false], [30, true]]);
  for (let i = 0; i < MAX_EVENTS + 5; i++) m.addEvent({ seq: 3 + i, kind: 'control', action: 'start', t: i });
  assert.equal(m.events.length, MAX_EVENTS);
  assert.equal(m.events.at(-1).seq, MAX_EVENTS + 7);
  assert.equal(m.events[0].seq, 8, 'the oldest went first');
  assert.ok(Object.isFrozen(m.events));
});

test('the view: a zoom freezes a range, a span sets the live window, Reset zoom goes live', () => {
  const m = new PageModel();
  assert.equal(m.viewLabel(), 'paused: whole run');
  m.applyState({ running: true });
  assert.equal(m.viewLabel(), 'live: last 120 s');
  m.setSpan(30);
  m.setSpan(-1); // not a span: ignored
  assert.equal(m.viewLabel(), 'live: last 30 s');
  const live = m.view;
  m.zoomTo(10, 20);
  assert.deepEqual(m.view, { mode: 'range', t0: 10, t1: 20, span: 30 });
  assert.equal(live.mode, 'live', 'the view a frame read is not changed under it');
  assert.equal(m.viewLabel(), 'zoomed: 10–20 s');
  m.zoomTo(20, 20); // empty: ignored
  assert.deepEqual([m.view.t0, m.view.t1], [10, 20]);
  m.resetZoom();
  assert.equal(m.view.mode, 'live');
  assert.equal(m.view.span, 30);
});

test('the status line from a state as it arrived', () => {
  const m = new PageModel();
  m.applyFullState(FULL);
  m.applyState({ t: 123.456, running: true, speed: 10, realtime_factor: 9.87654, status: 'ok', mode: 2, healthy: 16, healthy_est: 15.98765 });
  assert.deepEqual(m.statusLine(), {
    simTime: '123.5 s / 600 s', rtf: '9.88x', mode: 'cruise', healthyTrue: '16', healthyEst: '15.99',
    runStatus: 'ok', status: 'ok', running: true, runLabel: 'Pause',
  });
  m.applyState({ running: false, speed: 'max', status: 'diverged', reason: 'e beyond 1 m' });
  assert.equal(m.statusLine().rtf, 'paused (max)');
  assert.equal(m.speedValue(), 'max');
  assert.equal(m.statusLine().runStatus, 'diverged: e beyond 1 m');
  assert.equal(m.statusLine().runLabel, 'Start');
  const brief = { t: 130, running: false, speed: 'max', status: 'diverged', mode: 3 };
  m.applyState(brief);
  assert.equal(m.statusLine(brief).runStatus, 'diverged', "a brief state's status, without the full state's reason");
  assert.equal(m.statusLine(brief).mode, 'mode 3', 'a mode without a band is named by its number');
  m.applyState({ speed: 2.5 });
  assert.equal(m.speedValue(), '2.5');
  assert.equal(new PageModel().statusLine().simTime, '0.0 s', 'no duration yet');
});
