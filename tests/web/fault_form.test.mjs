#!/usr/bin/env node
// web/js/fault_form.js without a browser: the fault command's body from the form's texts for each
// kind, the field a text that is not a number is refused under, the time an "at" starts from and
// what a row of the fault list says.
//
//   node tests/web/fault_form.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const ff = await import(pathToFileURL(path.join(webDir, 'js/fault_form.js')).href);
const { ApiError } = await import(pathToFileURL(path.join(webDir, 'js/api_error.js')).href);

// The form as index.html fills it at first, every input given.
const FORM = {
  kind: 'stuck', unparam: false, when: 'now', motor: '3', force: '-2e4', amp: '1000', omega: '0.5', phase: '0',
  A: '5000', eff: '0.4', unparamAmp: '200', unparamOmega: '1', unparamBound: '300', at: '', until: '',
};

test('each kind makes its force, effectiveness or lock', () => {
  const body = (kind) => ff.faultBody({ ...FORM, kind });
  assert.deepEqual(body('total'), { motor: 3, force: [{ const: 0 }] });
  assert.deepEqual(body('stuck'), { motor: 3, force: [{ const: -2e4 }] });
  assert.deepEqual(body('periodic'), { motor: 3, force: [{ sine: { amp: 1000, omega: 0.5, phase: 0 } }] });
  assert.deepEqual(body('timevarying'), { motor: 3, force: [{ const: 5000 }, { sine: { amp: 5000, omega: 0.05, phase: -30 } }] });
  assert.deepEqual(body('effectiveness'), { motor: 3, effectiveness: 0.4 });
  assert.deepEqual(body('lock_in_place'), { motor: 3, lock_in_place: true });
  assert.deepEqual(body('none-such'), { motor: 3 }, 'a kind the page does not know: the server refuses what is missing');
});

test('the unparameterizable term, a start time and an end are added when asked for', () => {
  const b = ff.faultBody({ ...FORM, unparam: true, when: 'at', at: ' 120 ', until: '180' });
  assert.deepEqual(b, {
    motor: 3, force: [{ const: -2e4 }],
    unparam: [{ sine: { amp: 200, omega: 1, phase: 0 } }], unparam_bound: 300, at: 120, until: 180,
  });
  assert.deepEqual(Object.keys(b), ['motor', 'force', 'unparam', 'unparam_bound', 'at', 'until'], 'in the order sent');
  assert.equal('at' in ff.faultBody({ ...FORM, at: '120' }), false, '"now" sends no time');
  assert.equal('until' in ff.faultBody({ ...FORM, until: '  ' }), false, 'a blank end is no end');
});

test('a text that is not a number is refused under the field the server names', () => {
  const refused = (values) => {
    try {
      ff.faultBody({ ...FORM, ...values });
    } catch (e) {
      assert.ok(e instanceof ApiError);
      assert.equal(e.message, 'not a number');
      return e.field;
    }
    return null;
  };
  assert.equal(refused({ motor: 'three' }), 'motor');
  assert.equal(refused({ motor: '' }), 'motor', 'an empty field is no number');
  assert.equal(refused({ force: '1e' }), 'force');
  assert.equal(refused({ kind: 'periodic', phase: 'x' }), 'force');
  assert.equal(refused({ kind: 'effectiveness', eff: 'half' }), 'effectiveness');
  assert.equal(refused({ unparam: true, unparamBound: '' }), 'unparam');
  assert.equal(refused({ when: 'at', at: 'soon' }), 'at');
  assert.equal(refused({ until: 'later' }), 'until');
  assert.equal(refused({ kind: 'total', force: 'unused' }), null, "a field the kind does not use is not read");
});

test('an "at" picked starts at the next whole second 10 s ahead', () => {
  assert.equal(ff.suggestedFaultTime(0), 10);
  assert.equal(ff.suggestedFaultTime(41.2), 52);
  assert.equal(ff.suggestedFaultTime(50), 60);
});

test('a row of the fault list: its state, cells and whether Repair is offered', () => {
  const f = { id: 4, motor: 2, from: 12.5, to: null, active: true, force: [{ const: 0 }] };
  const row = ff.faultRowView(f);
  assert.equal(row.id, 4);
  assert.equal(row.state, 'active');
  assert.deepEqual(row.cells.slice(0, 2), ['4', '2']);
  assert.equal(row.cells[3], '12.5–end');
  assert.equal(typeof row.cells[2], 'string');
  assert.equal(row.repairable, true);
  assert.deepEqual(ff.faultRowView({ ...f, active: false, pending: true, from: 100, to: 150 }).cells[3], '100–150');
  assert.equal(ff.faultRowView({ ...f, active: false, pending: true }).repairable, true);
  assert.deepEqual(['cancelled', 'over'].map((s) => ff.faultRowView({ ...f, active: false, cancelled: s === 'cancelled' })).map((r) => [r.state, r.repairable]),
    [['cancelled', false], ['over', false]]);
});

test('every value the body reads has its input', () => {
  for (const name of ['motor', 'force', 'amp', 'omega', 'phase', 'A', 'eff', 'unparamAmp', 'unparamOmega', 'unparamBound', 'at', 'until']) {
    assert.match(ff.FAULT_INPUTS[name], /^fault-/, name);
  }
});
