// The scenario panel's data without the DOM: the body of each load (a preset, a file, the running
// scenario with another controller), each a comparison when the picker names one; the preset the
// list shows; and whose controller the select shows, the user's pick or the session's.
// panels.js sends them and puts them on screen; tests/web/scenario_form.test.mjs runs this under
// node --test.

import { controllerOf } from './meta.js';

/** The scenario command of preset `name`: a comparison of `compare` (the picker's) or a plain run. */
export function presetLoad(name, compare) {
  return compare ? { preset: name, compare } : { preset: name };
}

/** The scenario command of a file's JSON: a file's own comparison stands, else the picker's. */
export function fileLoad(body, compare) {
  const isObject = body && typeof body === 'object' && !Array.isArray(body);
  return { scenario: compare && isObject && !('compare' in body) ? { ...body, compare } : body };
}

/**
 * The scenario command reloading `scenario` (GET /api/scenario) with controller `choice` (a
 * select's value, meta.js controllerOf): the picker says whether it is a comparison, of which.
 */
export function controllerLoad(scenario, choice, compare) {
  const sc = { ...scenario, controller: { ...(scenario.controller || {}), ...controllerOf(choice) } };
  if (compare) sc.compare = compare;
  else delete sc.compare;
  return { scenario: sc };
}

/** The preset the list shows: the running one, else the one picked before, else the first. */
export function shownPreset(presets, current, picked) {
  return presets.some((p) => p.name === current) ? current : (picked || presets[0]?.name || '');
}

/**
 * Whose controller the select shows: the user's pick stands until it is applied; till then the
 * session's (GET /api/scenario) does not overwrite it, and is shown once the kinds are listed.
 */
export class ControllerPick {
  #picked = false;
  #session = '';

  /** The user picked a kind. */
  picked() { this.#picked = true; }

  /** The pick was sent: from now on the select follows the session. */
  applied() { this.#picked = false; }

  /** The session's controller `kind`: what the select is to show now, or null to leave it. */
  session(kind) {
    if (kind) this.#session = kind;
    return kind && !this.#picked ? kind : null;
  }

  /** The kind the select keeps when its kinds are listed anew, `shown` being its value now. */
  keep(shown) { return this.#picked ? shown : this.#session || shown; }
}
