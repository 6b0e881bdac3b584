// The fault panel's data without the DOM: the request body of an injection from the form's texts,
// the time an "at" field starts from, and what a row of the fault list says. panels.js reads the
// form into `values` and puts the rows on screen; tests/web/fault_form.test.mjs runs this under
// node --test.

import { ApiError } from './api_error.js';
import { faultText, num, parseNumber } from './format.js';

/** The form's inputs by the names `values` uses (ids of index.html). */
export const FAULT_INPUTS = {
  motor: 'fault-motor', force: 'fault-force', amp: 'fault-amp', omega: 'fault-omega', phase: 'fault-phase',
  A: 'fault-A', eff: 'fault-eff', unparamAmp: 'fault-unparam-amp', unparamOmega: 'fault-unparam-omega',
  unparamBound: 'fault-unparam-bound', at: 'fault-at', until: 'fault-until',
};

/** The force of fault `kind` (undefined for the kinds that have none), read by `number(name, field)`. */
function faultForce(kind, number) {
  switch (kind) {
    case 'total': return [{ const: 0 }];
    case 'stuck': return [{ const: number('force', 'force') }];
    case 'periodic':
      return [{ sine: { amp: number('amp', 'force'), omega: number('omega', 'force'), phase: number('phase', 'force') } }];
    case 'timevarying': {
      // The paper's basis (67): A (1 + sin(0.05 t - 30)).
      const A = number('A', 'force');
      return [{ const: A }, { sine: { amp: A, omega: 0.05, phase: -30 } }];
    }
    default: return undefined;
  }
}

/**
 * The body of the fault command from the form: `values` holds the picked `kind`, `unparam`
 * (ticked or not), `when` ('now' or 'at') and the text of each input of FAULT_INPUTS. Throws an
 * ApiError naming the field of a text that is not a number; only the fields the kind uses are read.
 */
export function faultBody(values) {
  const number = (name, field) => {
    const v = parseNumber(values[name] ?? '');
    if (Number.isNaN(v)) throw new ApiError('not a number', field);
    return v;
  };
  const b = { motor: number('motor', 'motor') };
  const force = faultForce(values.kind, number);
  if (force) b.force = force;
  if (values.kind === 'effectiveness') b.effectiveness = number('eff', 'effectiveness');
  if (values.kind === 'lock_in_place') b.lock_in_place = true;
  if (values.unparam) {
    b.unparam = [{ sine: { amp: number('unparamAmp', 'unparam'), omega: number('unparamOmega', 'unparam'), phase: 0 } }];
    b.unparam_bound = number('unparamBound', 'unparam');
  }
  if (values.when === 'at') b.at = number('at', 'at');
  if (String(values.until ?? '').trim() !== '') b.until = number('until', 'until');
  return b;
}

/** The time an empty "at" field is given when "at" is picked: the next whole second 10 s ahead. */
export function suggestedFaultTime(t) {
  return Math.ceil(t + 10);
}

/** What the fault list says of fault `f`: its state, its cells, whether it can be repaired. */
export function faultRowView(f) {
  const state = f.active ? 'active' : f.pending ? 'pending' : f.cancelled ? 'cancelled' : 'over';
  return {
    id: f.id,
    state,
    cells: [f.id, f.motor, faultText(f), `${num(f.from)}–${f.to === null ? 'end' : num(f.to)}`].map(String),
    repairable: !!(f.active || f.pending),
  };
}
