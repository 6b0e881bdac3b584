#!/usr/bin/env node
// web/js/meta.js without a browser: the choices and limits the page builds from GET /api/meta,
// and the last answer kept (asked again after a failure).
// The answer is the one the served OpenAPI document pins (components.schemas.Meta, whose members
// the generator writes from the C++ tables), so these run on the tables as built.
//
//   node tests/web/meta.test.mjs [WEB_DIR] [OPENAPI_JSON]

import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const openapi = process.argv[3] || path.resolve(here, '../../build/release/server/openapi.json');
const m = await import(pathToFileURL(path.join(webDir, 'js/meta.js')).href);

/** GET /api/meta as the document pins it: each member's const. */
function metaOf(doc) {
  const schema = doc.components.schemas.Meta.properties;
  const consts = (props) => Object.fromEntries(Object.entries(props).map(([k, v]) => [k, v.const]));
  const ranges = Object.fromEntries(Object.entries(schema.ranges.properties)
    .map(([k, v]) => [k, { minimum: v.properties.minimum.const, maximum: v.properties.maximum.const }]));
  return { enums: consts(schema.enums.properties), ranges, labels: { controller_kind: {} } };
}
const meta = metaOf(JSON.parse(fs.readFileSync(openapi, 'utf8')));

test('the speeds offered are 1, 2, 5 per decade within the range, then max', () => {
  const speeds = m.speedChoices(meta.ranges.speed_factor).map((c) => c.value);
  assert.deepEqual(speeds, ['1', '2', '5', '10', '20', '50', '100', '200', '500', '1000', 'max']);
  assert.deepEqual(m.speedChoices(meta.ranges.speed_factor)[3], { value: '10', label: '10x' });
  // Another range, another list: nothing but the range decides.
  assert.deepEqual(m.speedChoices({ minimum: 2, maximum: 20 }).map((c) => c.value), ['2', '5', '10', '20', 'max']);
});

test('the controller kinds are those a session runs, labelled where the server labels them', () => {
  const kinds = meta.enums.session_controller_kind;
  const labelled = { ...meta, labels: { controller_kind: { [kinds[0]]: 'the first kind' } } };
  const choices = m.controllerKindChoices(labelled);
  assert.deepEqual(choices.map((c) => c.value), kinds);
  assert.equal(choices[0].label, 'the first kind');
  assert.equal(choices[1].label, kinds[1], 'no label: the name');
  // A plugin is a scenario file's kind, not a session's: the page does not offer it.
  assert.ok(meta.enums.controller_kind.includes('plugin'));
  assert.ok(!choices.some((c) => c.value === 'plugin'));
});

test('a server with plugin laws offers each law by name, sent as controller.plugin.name', () => {
  const served = { ...meta, enums: { ...meta.enums, session_controller_kind: [...meta.enums.session_controller_kind, 'plugin'] },
    controllers: [{ name: 'pid', form: 'continuous' }, { name: 'sliding_mode', form: 'discrete' }] };
  const choices = m.controllerKindChoices(served);
  assert.deepEqual(choices.map((c) => c.value), [...meta.enums.session_controller_kind, 'plugin:pid', 'plugin:sliding_mode']);
  assert.equal(choices.at(-1).label, 'plugin sliding_mode (discrete)');
  assert.deepEqual(m.controllerOf('plugin:pid'), { kind: 'plugin', plugin: { name: 'pid' } });
  assert.deepEqual(m.controllerOf('adaptive'), { kind: 'adaptive' });
  assert.deepEqual(m.compareEntry('plugin:pid'), { name: 'pid', kind: 'plugin', plugin: { name: 'pid' } });
  assert.equal(m.compareEntry('pid'), 'pid');
});

test('the select shows the law a session runs: its kind, or its plugin law by name', () => {
  const served = { ...meta, enums: { ...meta.enums, session_controller_kind: [...meta.enums.session_controller_kind, 'plugin'] },
    controllers: [{ name: 'pid', form: 'continuous' }] };
  for (const { value } of m.controllerKindChoices(served)) assert.equal(m.choiceOf(m.controllerOf(value)), value);
  assert.equal(m.choiceOf({ kind: 'plugin', plugin: { name: 'pid', config: {} }, period: 0.01 }), 'plugin:pid');
  assert.equal(m.choiceOf({ kind: 'fixed_gain', r1: 1 }), 'fixed_gain');
  assert.equal(m.choiceOf({ kind: 'plugin', plugin: { library: 'libx.so' } }), undefined, 'no choice: the select keeps its own');
  assert.equal(m.choiceOf(undefined), undefined);
});

test('the fault kinds are the table\'s, its force kind as the page\'s forms of a force', () => {
  const labelled = { ...meta, labels: { fault_kind: { effectiveness: 'loss of effectiveness' } } };
  const choices = m.faultKindChoices(labelled);
  const expected = meta.enums.fault_kind.flatMap((k) => (k === 'force' ? m.FORCE_FAULTS.map((f) => f.value) : [k]));
  assert.deepEqual(choices.map((c) => c.value), expected);
  assert.ok(meta.enums.fault_kind.includes('force') && meta.enums.fault_kind.length > 1);
  assert.equal(choices.find((c) => c.value === 'effectiveness').label, 'loss of effectiveness');
  const other = meta.enums.fault_kind.find((k) => k !== 'force' && k !== 'effectiveness');
  assert.equal(choices.find((c) => c.value === other).label, other, 'no label: the name');
  // A kind the table gains is offered.
  const grown = m.faultKindChoices({ ...meta, enums: { ...meta.enums, fault_kind: [...meta.enums.fault_kind, 'new_kind'] } });
  assert.equal(grown.at(-1).value, 'new_kind');
});

test('the step count input is limited to the server\'s range', () => {
  assert.deepEqual(m.stepLimits(meta), { min: String(meta.ranges.steps.minimum), max: String(meta.ranges.steps.maximum) });
});

test('the snapshot asks for the default theme and every panel, at a size the server allows', () => {
  const q = m.snapshotQuery(meta);
  assert.equal(q.theme, meta.enums.theme[0]);
  assert.equal(q.panels, meta.enums.panel.join(','));
  assert.deepEqual([q.width, q.height], ['1280', '720']);
  const small = m.snapshotQuery({ ...meta, ranges: { ...meta.ranges, image_side: { minimum: 800, maximum: 1000 } } });
  assert.deepEqual([small.width, small.height], ['1000', '800']);
});

test('the last answer of GET /api/meta is shared, asked again on reload, forgotten when it failed', async () => {
  const answers = [];
  const last = new m.LastAnswer(() => {
    const p = answers.length === 1 ? Promise.reject(new Error('502')) : Promise.resolve(answers.length);
    answers.push(p);
    return p;
  });
  assert.equal(await last.get(), 0);
  assert.equal(last.get(), answers[0], 'shared: not asked again');
  await assert.rejects(last.reload(), /502/);
  await new Promise((r) => setImmediate(r));
  assert.equal(await last.get(), 2, 'the failure forgotten: asked again');
  assert.equal(answers.length, 3);
});
