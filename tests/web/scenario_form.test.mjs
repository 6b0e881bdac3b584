#!/usr/bin/env node
// web/js/scenario_form.js without a browser: the scenario command of a preset, a file and a
// controller reload, each a comparison when the picker names one; the preset the list shows; and
// whose controller the select shows, the user's pick or the session's.
//
//   node tests/web/scenario_form.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const sf = await import(pathToFileURL(path.join(webDir, 'js/scenario_form.js')).href);

const COMPARE = ['adaptive', 'pid'];

test('a preset: a plain run, or a comparison of what the picker names', () => {
  assert.deepEqual(sf.presetLoad('paper-case2', null), { preset: 'paper-case2' });
  assert.deepEqual(sf.presetLoad('paper-case2', COMPARE), { preset: 'paper-case2', compare: COMPARE });
});

test("a file: its own comparison stands, else the picker's; what is no object is sent as it is", () => {
  const file = { duration: 60, controller: { kind: 'pid' } };
  assert.deepEqual(sf.fileLoad(file, null), { scenario: file });
  assert.deepEqual(sf.fileLoad(file, COMPARE), { scenario: { ...file, compare: COMPARE } });
  assert.equal('compare' in file, false, 'the parsed file is not changed');
  const own = { ...file, compare: ['lqr'] };
  assert.deepEqual(sf.fileLoad(own, COMPARE), { scenario: own });
  for (const odd of [[1, 2], 'text', null, 3]) assert.deepEqual(sf.fileLoad(odd, COMPARE), { scenario: odd }, JSON.stringify(odd));
});

test('a controller reload: the running scenario with the kind picked, its comparison from the picker', () => {
  const running = { duration: 600, controller: { kind: 'adaptive', gains: { k1: 2 } }, compare: ['adaptive', 'pid'] };
  assert.deepEqual(sf.controllerLoad(running, 'pid', null), { scenario: { duration: 600, controller: { kind: 'pid', gains: { k1: 2 } } } },
    'a plain run drops the comparison; the controller keeps its other settings');
  assert.deepEqual(sf.controllerLoad(running, 'pid', ['pid', 'lqr']).scenario.compare, ['pid', 'lqr']);
  assert.deepEqual(running.controller, { kind: 'adaptive', gains: { k1: 2 } }, 'the answer read is not changed');
  assert.deepEqual(sf.controllerLoad({ duration: 5 }, 'plugin:bang', null).scenario.controller,
    { kind: 'plugin', plugin: { name: 'bang' } }, 'a plugin law (meta.js controllerOf)');
});

test('the preset shown: the running one, else the one picked before, else the first', () => {
  const presets = [{ name: 'a' }, { name: 'b' }];
  assert.equal(sf.shownPreset(presets, 'b', 'a'), 'b');
  assert.equal(sf.shownPreset(presets, 'uploaded', 'a'), 'a', 'an uploaded scenario is no preset');
  assert.equal(sf.shownPreset(presets, undefined, ''), 'a');
  assert.equal(sf.shownPreset([], undefined, ''), '');
});

test("the controller select follows the session until the user picks, and again once it is sent", () => {
  const pick = new sf.ControllerPick();
  assert.equal(pick.keep('adaptive'), 'adaptive', 'nothing known: what it shows stays');
  assert.equal(pick.session('pid'), 'pid');
  assert.equal(pick.keep('adaptive'), 'pid', "the session's is shown once the kinds are listed");
  assert.equal(pick.session(''), null, 'no controller named: nothing to show');
  pick.picked();
  assert.equal(pick.session('lqr'), null, "the user's pick stands");
  assert.equal(pick.keep('adaptive'), 'adaptive');
  pick.applied();
  assert.equal(pick.keep('adaptive'), 'lqr', "the session's, remembered while the pick stood");
  assert.equal(pick.session('lqr'), 'lqr');
});
