// The gain panel's data without the DOM: the gains in force, whether the schema the rows were
// built from changed, whether an input is an edit of the value in force, what each input and its
// "= value" show, and the body of the gains command from the edits. panels.js builds the rows and
// reads them; tests/web/gain_form.test.mjs runs this under node --test.

import { ApiError } from './api_error.js';
import { num, parseNumber } from './format.js';

/** A gain's value as its input holds it ('' for none). */
export function gainText(v) { return v === undefined || v === null ? '' : String(v); }

export class GainValues {
  #current = {};
  #schema = null; // the schema the rows were built from, as JSON

  /** The gains in force, as last shown. */
  get current() { return this.#current; }

  /** Whether the rows exist (a schema was taken). */
  get built() { return this.#schema !== null; }

  /** Whether the rows must be built for `schema` (the first, or one that changed); remembers it. */
  takeSchema(schema) {
    const key = JSON.stringify(schema);
    if (key === this.#schema) return false;
    this.#schema = key;
    return true;
  }

  /** The gains in force (GET /api/gains, a hello, an applied command). */
  show(gains) { this.#current = Object.freeze({ ...gains }); }

  /** Whether `text` in the input of gain `name` (or the switching select's value) is an edit. */
  isEdited(name, text) {
    if (name === 'switching') return text !== this.#current.switching;
    return text.trim() !== gainText(this.#current[name]);
  }

  /** What the input of gain `name` holds when not edited (switching: null while unknown). */
  inputText(name) {
    if (name === 'switching') return this.#current.switching || null;
    return gainText(this.#current[name]);
  }

  /** The value in force shown beside the input of gain `name`. */
  currentText(name) {
    const v = this.#current[name];
    if (name === 'switching') return v ? `= ${v}` : '';
    return v === undefined ? '' : `= ${num(v)}`;
  }
}

/**
 * The body of the gains command from the edited inputs, [{name, text}] (switching: the select's
 * value, sent as it is). Throws an ApiError naming a gain whose text is not a number.
 */
export function gainsBody(edits) {
  const body = {};
  for (const { name, text } of edits) {
    if (name === 'switching') {
      body.switching = text;
      continue;
    }
    const v = parseNumber(text);
    if (Number.isNaN(v)) throw new ApiError('not a number', name);
    body[name] = v;
  }
  return body;
}

/** What the panel says once `body` was sent: the gains applied, or that nothing changed. */
export function gainsMessage(body) {
  const names = Object.keys(body);
  return names.length ? `applied ${names.join(', ')}` : 'nothing changed';
}
