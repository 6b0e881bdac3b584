// What the page offers, from the server's GET /api/meta (its enumerations and ranges, each from
// the one C++ table the server checks with): the choices of the selects, the limits of the inputs
// and the snapshot's query. Plain data and functions, no DOM: main.js and panels.js put them on
// screen, tests/web/meta.test.mjs runs them under node --test.

/** The speed factors offered: 1, 2, 5 times each power of ten within the range, then "max". */
export function speedChoices(range) {
  const out = [];
  for (let decade = 1; decade <= range.maximum; decade *= 10) {
    for (const m of [1, 2, 5]) {
      const f = m * decade;
      if (f >= range.minimum && f <= range.maximum) out.push({ value: String(f), label: `${f}x` });
    }
  }
  out.push({ value: 'max', label: 'max' });
  return out;
}

/**
 * The controller kinds as the select shows them: each kind a session runs with its label; the
 * plugin kind (only on a server started with --controllers) as one choice per law it loaded
 * (meta.controllers: GET /api/controllers), "plugin:NAME".
 */
export function controllerKindChoices(meta) {
  const labels = meta.labels?.controller_kind || {};
  return meta.enums.session_controller_kind.flatMap((k) => (k === 'plugin'
    ? (meta.controllers || []).map((c) => ({ value: `plugin:${c.name}`, label: `plugin ${c.name} (${c.form})` }))
    : [{ value: k, label: labels[k] || k }]));
}

const PLUGIN_CHOICE = 'plugin:';

/** The controller fields a choice of controllerKindChoices sets. */
export function controllerOf(choice) {
  if (!choice.startsWith(PLUGIN_CHOICE)) return { kind: choice };
  return { kind: 'plugin', plugin: { name: choice.slice(PLUGIN_CHOICE.length) } };
}

/**
 * The choice of controllerKindChoices that a scenario's controller (GET /api/scenario) is, so that
 * the select shows the law running: its kind, or "plugin:NAME" for a plugin law named by the
 * server's --controllers (a server runs no other).
 */
export function choiceOf(controller) {
  if (controller?.kind !== 'plugin') return controller?.kind;
  const name = controller.plugin?.name;
  return name ? PLUGIN_CHOICE + name : undefined;
}

/** A choice as an entry of a scenario's compare list: the kind, or a plugin law by its name. */
export function compareEntry(choice) {
  if (!choice.startsWith(PLUGIN_CHOICE)) return choice;
  return { name: choice.slice(PLUGIN_CHOICE.length), ...controllerOf(choice) };
}

/**
 * The forms of a force fault the fault form offers (panels.js builds each one's signal): in the
 * select, they stand where the server's table has its "force" kind.
 */
export const FORCE_FAULTS = [
  { value: 'total', label: 'total failure (0 N)' },
  { value: 'stuck', label: 'stuck at a force' },
  { value: 'periodic', label: 'periodic (sine)' },
  { value: 'timevarying', label: 'time-varying, paper basis' },
];

/** The fault form's kinds: the server's, in its order and with its labels, "force" as FORCE_FAULTS. */
export function faultKindChoices(meta) {
  const labels = meta.labels?.fault_kind || {};
  return meta.enums.fault_kind.flatMap((k) => (k === 'force' ? FORCE_FAULTS : [{ value: k, label: labels[k] || k }]));
}

/** The step count input's limits. */
export function stepLimits(meta) {
  const r = meta.ranges.steps;
  return { min: String(r.minimum), max: String(r.maximum) };
}

/**
 * The snapshot the page asks for: 1280 x 720 (within the server's image sides), the first theme
 * (the default) and every panel in the table's order.
 */
export function snapshotQuery(meta) {
  const side = meta.ranges.image_side;
  const clamp = (v) => String(Math.min(side.maximum, Math.max(side.minimum, v)));
  return { width: clamp(1280), height: clamp(720), theme: meta.enums.theme[0], panels: meta.enums.panel.join(',') };
}

/**
 * The last GET /api/meta asked for (`load()` makes the request): `get()` shares the pending or
 * last answer, `reload()` asks again (with each hello: the server may have changed); a failed
 * answer is forgotten, so that the next `get()` asks again.
 */
export class LastAnswer {
  constructor(load) {
    this.load = load;
    this.promise = null;
  }

  get() {
    return this.promise || this.reload();
  }

  reload() {
    const p = this.load();
    this.promise = p;
    p.catch(() => { if (this.promise === p) this.promise = null; });
    return p;
  }
}
