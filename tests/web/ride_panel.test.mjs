#!/usr/bin/env node
// web/js/ride_panel.js without a browser: the energy, jerk and next-stop cells a run's metrics
// give, and what a run without a line or without metrics shows.
//
//   node tests/web/ride_panel.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const { nextStopText, rideRows } = await import(pathToFileURL(path.join(webDir, 'js', 'ride_panel.js')).href);

const metrics = {
  energy_drawn_kwh: 1234.5, energy_returned_kwh: 321.25, max_abs_jerk: 0.5, rms_jerk: 0.125,
  stations: [
    { position: 0, arrival: 0, reference_arrival: 0 },
    { position: 52000, arrival: null, reference_arrival: 1090.5 },
  ],
  worst_delay_s: 0,
};

test('a run on a line shows its energy, jerk and the first stop not made', () => {
  const rows = rideRows(['adaptive', 'pid'], new Map([['adaptive', { metrics }], ['pid', {}]]));
  assert.deepEqual(rows[0], ['adaptive', '1235', '321.3', '0.5', '0.125', '52 km at 1091 s']);
  assert.deepEqual(rows[1], ['pid', '–', '–', '–', '–', '–']);
});

test('after the last stop the worst delay; without a line a dash', () => {
  const done = { ...metrics, stations: [{ position: 0, arrival: 0 }, { position: 1, arrival: 9 }], worst_delay_s: 2.5 };
  assert.equal(nextStopText(done), 'all made, worst delay 2.5 s');
  assert.equal(nextStopText({ ...metrics, stations: [] }), '–');
  assert.deepEqual(rideRows([''], new Map([['', { metrics: { ...metrics, stations: [] } }]]))[0][0], 'run');
});
