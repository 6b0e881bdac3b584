// The side panels: scenario and controller, fault injection and repair, gains, the event log and
// the snapshot. Every command is validated by the server; a refusal is shown next to the field it
// names (or under the panel when no such field is on screen), and nothing is changed client-side.

import { ApiError, getBlob, getJson } from './api.js';
import { FAULT_INPUTS, faultBody, faultRowView, suggestedFaultTime } from './fault_form.js';
import { GainValues, gainsBody, gainsMessage } from './gain_form.js';
import { snapshotQuery } from './meta.js';
import { ControllerPick, controllerLoad, fileLoad, presetLoad, shownPreset } from './scenario_form.js';

const $ = (id) => document.getElementById(id);

/** Shows `err` (ApiError or string) in a message element, or hides it when err is null. */
export function showMessage(el, err) {
  if (!err) {
    el.textContent = '';
    el.hidden = true;
    return;
  }
  const text = typeof err === 'string' ? err : (err.field ? `${err.field}: ${err.message}` : err.message);
  el.textContent = text;
  el.hidden = false;
}

/** Puts a server error next to the input it names, else into `fallback`. */
function showFieldError(form, fallback, err) {
  for (const slot of form.querySelectorAll('[data-error-for]')) {
    slot.textContent = '';
    slot.closest('.row, .gain-row')?.classList.remove('invalid');
  }
  showMessage(fallback, null);
  if (!err) return;
  const field = err.field || '';
  const top = field.split(/[.[]/)[0];
  const slot = [...form.querySelectorAll('[data-error-for]')].find((s) => s.dataset.errorFor === field)
    || [...form.querySelectorAll('[data-error-for]')].find((s) => s.dataset.errorFor === top);
  // An empty slot is display:none; whether its row is on screen is what counts.
  const row = slot && (slot.closest('.row, .gain-row') || slot);
  const visible = row && row.offsetParent !== null;
  if (visible) {
    slot.textContent = err.message;
    slot.title = field;
    row.classList.add('invalid');
  } else {
    showMessage(fallback, err);
  }
}

/** Editing a field clears the refusal shown next to it. */
function clearErrorsOnEdit(form) {
  const clear = (e) => {
    const row = e.target.closest('.row, .gain-row');
    if (!row) return;
    row.classList.remove('invalid');
    for (const slot of row.querySelectorAll('[data-error-for]')) slot.textContent = '';
  };
  form.addEventListener('input', clear);
  form.addEventListener('change', clear);
}

function flash(el, text) {
  el.textContent = text;
  clearTimeout(el._t);
  el._t = setTimeout(() => { el.textContent = ''; }, 4000);
}

// ----------------------------------------------------------------------------------------------
// Scenario: presets, file upload, controller (baselines by reloading with controller.kind), each
// a comparison when the picker (compare_panel.js) has two or more ticked.

/** Preset: the one picked loaded, a comparison when the picker names one. */
function bindPresetLoad(preset, err, { cmd, picker }) {
  $('btn-load-preset').addEventListener('click', async () => {
    showMessage(err, null);
    try {
      await cmd.command('scenario', presetLoad(preset.value, picker.picked()));
      picker.applied();
    } catch (e) {
      showMessage(err, e);
    }
  });
}

/** File: its JSON loaded (refused here when it is not JSON), its name said once it is. */
function bindFileLoad(desc, err, { cmd, picker }) {
  const file = $('scenario-file');
  file.addEventListener('change', async () => {
    showMessage(err, null);
    const f = file.files && file.files[0];
    if (!f) return;
    let body;
    try {
      body = JSON.parse(await f.text());
    } catch (e) {
      showMessage(err, `${f.name} is not JSON: ${e.message}`);
      file.value = '';
      return;
    }
    try {
      await cmd.command('scenario', fileLoad(body, picker.picked()));
      picker.applied();
      flash(desc, `loaded ${f.name}`);
    } catch (e) {
      showMessage(err, `${f.name}: ${e.field ? `${e.field}: ` : ''}${e.message}`);
    }
    file.value = '';
  });
}

/** Controller: the running scenario reloaded with the kind picked. */
function bindControllerLoad(kind, pick, { cmd, picker }) {
  const err = $('controller-error');
  kind.addEventListener('change', () => pick.picked());
  $('btn-controller').addEventListener('click', async () => {
    showMessage(err, null);
    try {
      const sc = await getJson('api/scenario');
      await cmd.command('scenario', controllerLoad(sc, kind.value, picker.picked()));
      pick.applied();
      picker.applied();
    } catch (e) {
      showMessage(err, e);
    }
  });
}

/** The scenario panel. `cmd` sends the loads, `picker` says whether each is a comparison. */
export function setupScenarioPanel({ cmd, picker }) {
  const preset = $('preset');
  const desc = $('preset-desc');
  const err = $('scenario-error');
  const kind = $('controller-kind');
  const pick = new ControllerPick();
  let presets = [];
  const describe = () => {
    const p = presets.find((x) => x.name === preset.value);
    desc.textContent = p ? p.description : '';
  };
  preset.addEventListener('change', describe);
  bindPresetLoad(preset, err, { cmd, picker });
  bindFileLoad(desc, err, { cmd, picker });
  bindControllerLoad(kind, pick, { cmd, picker });

  return {
    async refresh() {
      try {
        const list = await getJson('api/scenarios');
        presets = list.presets || [];
        const picked = preset.value;
        preset.replaceChildren(...presets.map((p) => new Option(p.name, p.name)));
        preset.value = shownPreset(presets, list.current, picked);
        describe();
      } catch (e) {
        showMessage(err, e);
      }
    },
    setController(k) {
      const shown = pick.session(k);
      if (shown) kind.value = shown;
    },
    /** The kinds to offer ({value, label}, from GET /api/meta); the pick or the session's stays. */
    setKinds(choices) {
      const keep = pick.keep(kind.value);
      kind.replaceChildren(...choices.map((c) => new Option(c.label, c.value)));
      if (choices.some((c) => c.value === keep)) kind.value = keep;
    },
  };
}

// ----------------------------------------------------------------------------------------------
// Faults.

/** Shows the fields of the picked kind (and of the unparameterizable term when ticked). */
function syncFaultFields(form, { kind, unparam, when, at }) {
  for (const row of form.querySelectorAll('.kind-field')) row.hidden = !row.dataset.kinds.split(' ').includes(kind.value);
  for (const row of form.querySelectorAll('.unparam-field')) row.hidden = !unparam.checked;
  at.disabled = when.value !== 'at';
}

/** The form's choices and texts as fault_form.js faultBody takes them. */
function faultValues({ kind, unparam, when }) {
  const values = { kind: kind.value, unparam: unparam.checked, when: when.value };
  for (const [name, id] of Object.entries(FAULT_INPUTS)) values[name] = $(id).value;
  return values;
}

/** One row of the fault list: id, motor, what, from–to, and Repair while it is active or pending. */
function faultRow(f) {
  const { id, state, cells, repairable } = faultRowView(f);
  const tr = document.createElement('tr');
  tr.dataset.faultId = id;
  tr.className = state;
  for (const c of cells) {
    const td = document.createElement('td');
    td.textContent = c;
    tr.append(td);
  }
  tr.children[2].title = state;
  const td = document.createElement('td');
  if (repairable) {
    const b = document.createElement('button');
    b.type = 'button';
    b.className = 'small';
    b.dataset.repair = id;
    b.textContent = 'Repair';
    b.title = `repair fault ${id} (${state})`;
    td.append(b);
  } else {
    td.textContent = state;
    td.className = 'muted small';
  }
  tr.append(td);
  return tr;
}

/** Injection: the form's body sent, its refusal shown next to the field it names. */
function bindFaultSubmit(form, fields, { cmd, refresh }) {
  const err = $('fault-error');
  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    showFieldError(form, err, null);
    try {
      const r = await cmd.command('fault', faultBody(faultValues(fields)));
      flash($('fault-ok'), `fault ${r.fault_id ?? ''} injected`);
      refresh();
    } catch (e) {
      showFieldError(form, err, e);
    }
  });
}

/** Repair: a row's button, disabled while the command is on its way. */
function bindFaultRepair(list, { cmd, refresh }) {
  const err = $('fault-error');
  list.addEventListener('click', async (ev) => {
    const btn = ev.target.closest('button[data-repair]');
    if (!btn) return;
    showMessage(err, null);
    btn.disabled = true;
    try {
      await cmd.command('repair', { fault_id: Number(btn.dataset.repair) });
      refresh();
    } catch (e) {
      showMessage(err, e);
      btn.disabled = false;
    }
  });
}

/**
 * The fault panel. `cmd` sends the commands, `refresh` reads the fault list again after one,
 * `now` is the run's time (an "at" picked starts 10 s ahead of it).
 */
export function setupFaultPanel({ cmd, refresh, now }) {
  const form = $('fault-form');
  const fields = { kind: $('fault-kind'), when: $('fault-when'), at: $('fault-at'), unparam: $('fault-unparam') };
  const { kind, when, at, unparam } = fields;
  const list = $('fault-list');
  clearErrorsOnEdit(form);

  const sync = () => syncFaultFields(form, fields);
  kind.addEventListener('change', sync);
  unparam.addEventListener('change', sync);
  when.addEventListener('change', () => {
    sync();
    if (when.value === 'at' && at.value === '') at.value = suggestedFaultTime(now()).toString();
  });
  sync();
  bindFaultSubmit(form, fields, { cmd, refresh });
  bindFaultRepair(list, { cmd, refresh });

  return {
    render(faults, motors) {
      if (motors) $('fault-motor').max = String(motors);
      list.replaceChildren(...faults.map(faultRow));
    },
    /** The kinds offered (meta.js faultKindChoices); the one picked stays, "stuck" at first. */
    setKinds(choices) {
      const keep = kind.value || 'stuck';
      kind.replaceChildren(...choices.map((c) => new Option(c.label, c.value)));
      if (choices.some((c) => c.value === keep)) kind.value = keep;
      sync();
    },
  };
}

// ----------------------------------------------------------------------------------------------
// Gains.

// The gains and their labels come from the server (GET /api/gains/schema: the one table in the
// engine), so that the panel lists exactly what the server accepts.

/** A gain's row: its symbol, an input, the value in force and the slot for a refusal. */
function gainRow({ name, symbol, unit, description }) {
  const help = `${name}: ${description}${unit ? ` [${unit}]` : ''}`;
  const row = document.createElement('div');
  row.className = 'gain-row';
  const l = document.createElement('label');
  l.htmlFor = `gain-${name}`;
  l.textContent = symbol;
  l.title = help;
  const input = document.createElement('input');
  input.id = `gain-${name}`;
  input.name = name;
  input.type = 'text';
  input.inputMode = 'decimal';
  input.autocomplete = 'off';
  input.spellcheck = false;
  input.title = help;
  const cur = document.createElement('span');
  cur.className = 'current muted small';
  cur.id = `gain-current-${name}`;
  const e = document.createElement('span');
  e.className = 'error field-error';
  e.id = `gain-error-${name}`;
  e.dataset.errorFor = name;
  row.append(l, input, cur, e);
  return { row, name, input, cur };
}

/** The switching row: sgn or sat. */
function switchingRow(kinds) {
  const row = document.createElement('div');
  row.className = 'gain-row';
  const l = document.createElement('label');
  l.htmlFor = 'gain-switching';
  l.textContent = 'switching';
  const sel = document.createElement('select');
  sel.id = 'gain-switching';
  sel.name = 'switching';
  const label = { sign: 'sgn(z₂)', sat: 'sat(z₂/ε)' };
  for (const k of kinds) sel.append(new Option(label[k] || k, k));
  const cur = document.createElement('span');
  cur.className = 'current muted small';
  cur.id = 'gain-current-switching';
  const e = document.createElement('span');
  e.className = 'error field-error';
  e.dataset.errorFor = 'switching';
  row.append(l, sel, cur, e);
  return { row, name: 'switching', input: sel, cur };
}

/**
 * The gain panel's rows built from a schema: each input marked "edited" while it differs from
 * the value in force (`values`, gain_form.js), and put on screen with it.
 */
function gainRows(host, schema, values) {
  const rows = [...schema.gains.map(gainRow), switchingRow(schema.switching || [])];
  for (const { name, input } of rows) {
    const event = name === 'switching' ? 'change' : 'input';
    input.addEventListener(event, () => input.classList.toggle('edited', values.isEdited(name, input.value)));
  }
  host.replaceChildren(...rows.map((r) => r.row));
  return rows;
}

/** The gains in force on screen; the inputs being edited keep their text when `keepEdits`. */
function showGainRows(rows, values, keepEdits) {
  for (const { name, input, cur } of rows) {
    cur.textContent = values.currentText(name);
    const text = values.inputText(name);
    if (keepEdits && input.classList.contains('edited')) continue;
    if (text === null) continue; // the switching law, until the server names it
    input.value = text;
    input.classList.remove('edited');
  }
}

/** The edited rows as gain_form.js gainsBody takes them. */
function gainEdits(rows) {
  return rows.filter((r) => r.input.classList.contains('edited')).map(({ name, input }) => ({ name, text: input.value }));
}

/**
 * Applying: the edits sent (a text that is not a number refused before), the rows shown with the
 * gains the answer names, else read again (`refresh`).
 */
function bindGainSubmit(form, { rows, show }, { cmd, refresh }) {
  const err = $('gains-error');
  const ok = $('gains-ok');
  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    showFieldError(form, err, null);
    try {
      const body = gainsBody(gainEdits(rows()));
      if (!Object.keys(body).length) {
        flash(ok, gainsMessage(body));
        return;
      }
      const r = await cmd.command('gains', body);
      for (const { input } of rows()) input.classList.remove('edited');
      if (r.gains) show(r.gains, { keepEdits: false });
      else refresh();
      flash(ok, gainsMessage(body));
    } catch (e) {
      showFieldError(form, err, e);
    }
  });
}

/** The gain panel. `cmd` sends the gains, `refresh` reads them again when the answer has none. */
export function setupGainPanel({ cmd, refresh }) {
  const form = $('gain-form');
  const values = new GainValues();
  let rows = [];
  clearErrorsOnEdit(form);

  const show = (gains, { keepEdits = true } = {}) => {
    values.show(gains);
    showGainRows(rows, values, keepEdits);
  };
  /** (Re)builds the rows from the server's schema; a no-op when it has not changed. */
  const build = (schema) => {
    if (!values.takeSchema(schema)) return;
    rows = gainRows($('gain-fields'), schema, values);
    showGainRows(rows, values, false);
  };
  bindGainSubmit(form, { rows: () => rows, show }, { cmd, refresh });
  $('btn-gains-revert').addEventListener('click', () => {
    showFieldError(form, $('gains-error'), null);
    for (const { input } of rows) input.classList.remove('edited');
    show(values.current, { keepEdits: false });
  });

  return { show, build };
}

// ----------------------------------------------------------------------------------------------
// Event log.

const EVENT_LABEL = {
  mode: 'mode', fault_start: 'fault', fault_end: 'fault end', fault_injected: 'injected', fault_repaired: 'repaired',
  gains: 'gains', command_error: 'refused', diverged: 'diverged', finished: 'finished', control: 'control',
  speed: 'speed', scenario: 'scenario',
};

export function setupEventLog() {
  const list = $('event-log');
  const seen = new Set();
  const MAX = 400;
  return {
    clear() {
      seen.clear();
      list.replaceChildren();
    },
    /** Adds events (from /api/events or the stream), each once, newest on top. */
    add(events) {
      const sorted = [...events].sort((a, b) => a.seq - b.seq);
      for (const e of sorted) {
        if (seen.has(e.seq)) continue;
        seen.add(e.seq);
        const li = document.createElement('li');
        li.dataset.kind = e.kind;
        li.dataset.seq = e.seq;
        const t = document.createElement('span');
        t.className = 'ev-t';
        t.textContent = `${Number(e.t).toFixed(1)} s`;
        const k = document.createElement('span');
        k.className = `ev-kind ev-${e.kind}`;
        k.textContent = EVENT_LABEL[e.kind] || e.kind;
        const x = document.createElement('span');
        x.className = 'ev-text';
        x.textContent = e.text;
        li.append(t, k, x);
        list.prepend(li);
      }
      while (list.children.length > MAX) list.lastElementChild.remove();
    },
  };
}

// ----------------------------------------------------------------------------------------------
// Snapshot: the server's OSMesa render of the current view.

/** The snapshot panel: the plots' `visibleRange()` rendered with the `vocabulary()` of GET /api/meta. */
export function setupSnapshot({ visibleRange, vocabulary }) {
  const panel = $('panel-snapshot');
  const img = $('snapshot-img');
  const err = $('snapshot-error');
  const btn = $('btn-snapshot');
  let url = '';
  img.addEventListener('load', () => { img.dataset.loaded = String(img.naturalWidth); });
  img.addEventListener('error', () => showMessage(err, 'the snapshot is not a readable PNG'));
  $('btn-snapshot-close').addEventListener('click', () => { panel.hidden = true; });
  btn.addEventListener('click', async () => {
    panel.hidden = false;
    showMessage(err, null);
    btn.disabled = true;
    const [t0, t1] = visibleRange();
    let q;
    try {
      q = new URLSearchParams(snapshotQuery(await vocabulary()));
    } catch (e) {
      showMessage(err, e);
      btn.disabled = false;
      return;
    }
    if (t1 > t0 + 1e-6) {
      q.set('from', String(t0));
      q.set('to', String(t1));
    }
    try {
      const blob = await getBlob(`api/snapshot.png?${q}`);
      if (url) URL.revokeObjectURL(url);
      url = URL.createObjectURL(blob);
      delete img.dataset.loaded;
      img.src = url;
      img.hidden = false;
      $('snapshot-link').href = url;
      $('snapshot-save').href = url;
      $('snapshot-save').hidden = false;
      panel.scrollIntoView({ block: 'nearest' });
    } catch (e) {
      img.hidden = true;
      $('snapshot-save').hidden = true;
      showMessage(err, e instanceof ApiError && e.status === 503 ? `no snapshot: ${e.message}` : e);
    } finally {
      btn.disabled = false;
    }
  });
}
