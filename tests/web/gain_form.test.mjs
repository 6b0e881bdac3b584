#!/usr/bin/env node
// web/js/gain_form.js without a browser: when the rows are rebuilt, which inputs are edits of the
// gains in force, what the inputs and their "= value" show, the gains command's body from the
// edits and the field a text that is not a number is refused under.
//
//   node tests/web/gain_form.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const gf = await import(pathToFileURL(path.join(webDir, 'js/gain_form.js')).href);
const { ApiError } = await import(pathToFileURL(path.join(webDir, 'js/api_error.js')).href);

const SCHEMA = { gains: [{ name: 'k1', symbol: 'k₁' }, { name: 'eps', symbol: 'ε' }], switching: ['sign', 'sat'] };

test('the rows are built for the first schema and again only when it changes', () => {
  const g = new gf.GainValues();
  assert.equal(g.built, false);
  assert.equal(g.takeSchema(SCHEMA), true);
  assert.equal(g.built, true);
  assert.equal(g.takeSchema(structuredClone(SCHEMA)), false, 'the same schema from another hello');
  assert.equal(g.takeSchema({ ...SCHEMA, gains: SCHEMA.gains.slice(1) }), true, "another server's table");
});

test('an input is an edit while its text differs from the value in force', () => {
  const g = new gf.GainValues();
  g.show({ k1: 2.5, eps: 0.01, switching: 'sat' });
  assert.equal(g.isEdited('k1', '2.5'), false);
  assert.equal(g.isEdited('k1', ' 2.5 '), false, 'blanks around are no edit');
  assert.equal(g.isEdited('k1', '2.50'), true);
  assert.equal(g.isEdited('k2', ''), false, 'a gain without a value, left empty');
  assert.equal(g.isEdited('switching', 'sat'), false);
  assert.equal(g.isEdited('switching', 'sign'), true);
  const held = g.current;
  g.show({ k1: 3 });
  assert.equal(held.k1, 2.5, 'the gains shown before are not changed');
  assert.equal(g.isEdited('k1', '2.5'), true);
});

test('what the inputs and the values beside them show', () => {
  const g = new gf.GainValues();
  assert.equal(g.inputText('k1'), '');
  assert.equal(g.currentText('k1'), '');
  assert.equal(g.inputText('switching'), null, 'the select keeps its pick until the server names the law');
  assert.equal(g.currentText('switching'), '');
  g.show({ k1: 1234567.89, eps: null, switching: 'sign' });
  assert.equal(g.inputText('k1'), '1234567.89', 'the input holds the value in full');
  assert.equal(g.currentText('k1'), '= 1.235e6', 'beside it, compact');
  assert.equal(g.inputText('eps'), '');
  assert.equal(g.inputText('switching'), 'sign');
  assert.equal(g.currentText('switching'), '= sign');
  assert.equal(gf.gainText(0), '0');
  assert.equal(gf.gainText(undefined), '');
});

test('the body of the edits, and the message once sent', () => {
  const body = gf.gainsBody([{ name: 'k1', text: ' 3e2' }, { name: 'eps', text: '-0.5' }, { name: 'switching', text: 'sat' }]);
  assert.deepEqual(body, { k1: 300, eps: -0.5, switching: 'sat' });
  assert.equal(gf.gainsMessage(body), 'applied k1, eps, switching');
  assert.deepEqual(gf.gainsBody([]), {});
  assert.equal(gf.gainsMessage({}), 'nothing changed');
});

test('an edit that is not a number is refused under its gain', () => {
  for (const text of ['', 'fast', '1e400', '0x']) {
    assert.throws(() => gf.gainsBody([{ name: 'k1', text: '1' }, { name: 'eps', text }]),
      (e) => e instanceof ApiError && e.field === 'eps' && e.message === 'not a number', JSON.stringify(text));
  }
});
