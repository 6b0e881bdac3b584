#!/usr/bin/env node
// web/js/chart_options.js without a browser, on the page's own panels (plots.js PANELS): each
// chart's series, axes and scales, the tick labels, and the range a drag selects.
//
//   node tests/web/chart_options.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const mod = (f) => import(pathToFileURL(path.join(webDir, 'js', f)).href);
const { axisValues, chartAxes, chartScales, chartSeries, dragSelection } = await mod('chart_options.js');
const { PANELS } = await mod('plots.js');
const panel = (id) => PANELS.find((p) => p.id === id);

test('tick labels carry the decimals their spacing needs, exponents for extreme magnitudes', () => {
  assert.deepEqual(axisValues(null, [79.99, 80, 80.01], null, null, 0.01), ['79.99', '80.00', '80.01']);
  assert.deepEqual(axisValues(null, [0, 2.5, 5], null, null, 2.5), ['0.0', '2.5', '5.0'], 'a step of 2.5: one more decimal');
  assert.deepEqual(axisValues(null, [0, 100, 200], null, null, 100), ['0', '100', '200']);
  assert.deepEqual(axisValues(null, [0, 1e6, 2e6], null, null, 1e6), ['0', '1e6', '2e6']);
  assert.deepEqual(axisValues(null, [1e-4, 2e-4], null, null, 1e-4), ['1e-4', '2e-4']);
  assert.deepEqual(axisValues(null, [1e-4, 1.5e-4], null, null, 5e-5), ['1.0e-4', '1.5e-4'], 'the digits the step needs');
  assert.deepEqual(axisValues(null, [null, 1, 2], null, null, 0), ['', '1', '2'], 'no incr: the spacing of the values');
});

test('series: time first, then each channel on its scale, the stepped ones with the stepped path', () => {
  const stepped = () => 'steps';
  const healthy = chartSeries(panel('healthy'), stepped);
  assert.deepEqual(healthy.map((s) => s.label), ['t [s]', 'truth kᵥ', 'estimate 1/ρ̂ₖᵥ']);
  assert.deepEqual(healthy.slice(1).map((s) => s.paths), ['steps', undefined], 'the truth in steps only');
  assert.deepEqual(healthy.slice(1).map((s) => [s.width, s.dash, s.spanGaps]), [[2, undefined, false], [1.25, [4, 3], false]]);
  const force = chartSeries(panel('F'), stepped);
  assert.deepEqual(force.slice(1).map((s) => s.scale), ['y', 'nu'], 'ν₀ on its own scale');
  // The legend's values.
  assert.equal(healthy[0].value(null, 12.345), '12.35');
  assert.equal(healthy[0].value(null, null), '–');
  assert.equal(force[1].value(null, 123.456789), '123.46');
  assert.equal(force[1].value(null, null), '–');
  // A lone sample shows as a dot, a curve does not.
  assert.equal(force[1].points.show({ data: [[1, 2, 3]] }), true);
  assert.equal(force[1].points.show({ data: [[1, 2, 3, 4]] }), false);
});

test('axes and scales: the unit on the left, a right axis and its scale only where the panel has one', () => {
  for (const p of PANELS) {
    const axes = chartAxes(p);
    assert.equal(axes[1].label, p.unit, p.id);
    assert.ok(axes.every((a) => a.values === axisValues), `${p.id}: every axis labelled by axisValues`);
    const scales = chartScales(p, () => [0, 1]);
    if (p.id === 'F') {
      assert.deepEqual(axes.map((a) => a.scale), [undefined, undefined, 'nu']);
      assert.equal(axes[2].label, 'ν₀ kN');
      assert.equal(axes[2].side, 1);
      assert.deepEqual(Object.keys(scales), ['x', 'y', 'nu']);
    } else {
      assert.equal(axes.length, 2, p.id);
      assert.deepEqual(Object.keys(scales), ['x', 'y'], p.id);
    }
  }
  // The x range is asked of the board each time (it moves every frame).
  let range = [0, 10];
  const { x } = chartScales(panel('e'), () => range);
  assert.equal(x.time, false);
  range = [5, 15];
  assert.deepEqual(x.range(), [5, 15]);
});

test('a drag selects its times; a click or a drag of 3 px or less selects nothing', () => {
  const toTime = (px) => px / 10;
  assert.deepEqual(dragSelection({ left: 100, width: 50 }, toTime), { t0: 10, t1: 15 });
  assert.equal(dragSelection({ left: 100, width: 3 }, toTime), null);
  assert.equal(dragSelection({ left: 100, width: 0 }, toTime), null);
  assert.deepEqual(dragSelection({ left: 100, width: 4 }, () => 7), { t0: 7, t1: 7 }, 'no time: the caller zooms to nothing');
});
