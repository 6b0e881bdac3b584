#!/usr/bin/env node
// web/js/line_geometry.js without a browser: the line strip's elevation profile and axes from
// GET /api/state's "line", and the round steps of its km axis.
//
//   node tests/web/line_geometry.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const { kmTicks, lineProfile } = await import(pathToFileURL(path.join(webDir, 'js/line_geometry.js')).href);

const line = {
  sections: {
    from: [1000, 3000, 4000], to: [3000, 4000, 8000],
    gradient_permille: [5, -20, 0], speed_limit: [50, 80, 60], tunnel: [false, true, false],
  },
};

test('the profile: the gradients integrated, the line\'s extent, the axes\' ranges', () => {
  const p = lineProfile(line);
  assert.deepEqual(p.z, [0, 10, -10, -10], '+10 m over 2 km at 5 ‰, -20 m over 1 km at -20 ‰, level');
  assert.equal(p.x0, 1000);
  assert.equal(p.x1, 8000);
  assert.equal(p.vmax, 350, '80 m/s = 288 km/h, 15 % over it, up to a multiple of 50');
  assert.equal(p.zmin, -10);
  assert.equal(p.zmax, 10);
  assert.equal(p.zlo, -13, 'a margin of 15 % of the 20 m span');
  assert.equal(p.zhi, 13);
  const flat = lineProfile({ sections: { ...line.sections, gradient_permille: [0, 0, 0] } });
  assert.deepEqual([flat.zlo, flat.zhi], [-1, 1], 'at least 1 m of margin on a level line');
});

test('the km axis: about one label per 80 px at a round step, from the first multiple on the line', () => {
  assert.deepEqual(kmTicks(1000, 8000, 800).map((t) => t.label), ['1', '2', '3', '4', '5', '6', '7', '8'], '7 km on 10 labels: 1 km');
  assert.deepEqual(kmTicks(1000, 8000, 240).map((t) => t.m), [5000], '7 km on 3 labels: at least 2.33 km apart, so 5 km');
  assert.deepEqual(kmTicks(0, 1200, 400).map((t) => t.label), ['0', '0.5', '1'], '1.2 km on 5 labels: 0.5 km');
  assert.deepEqual(kmTicks(300, 700, 400).map((t) => t.label), ['0.3', '0.4', '0.5', '0.6', '0.7'], 'decimals rounded, not 0.30000000000000004');
  assert.equal(kmTicks(0, 10000, 40).length, 2, 'a narrow strip: still a step, 10 km');
});
