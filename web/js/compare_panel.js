// The comparison on screen beside the plots: the picker of the controllers to compare when a
// scenario is loaded, and the table of each run's metrics so far (hidden for a single run).

import { num } from './format.js';
import { compareEntry } from './meta.js';

const $ = (id) => document.getElementById(id);

/** The table's columns: a metric of the server's, its unit's scale from SI and its heading. */
const METRICS = [
  { key: 'max_abs_e', k: 1e3, head: 'max |e| [mm]' },
  { key: 'rms_e', k: 1e3, head: 'RMS e [mm]' },
  { key: 'max_abs_e_after_100s', k: 1e3, head: 'max |e| after 100 s [mm]' },
  { key: 'max_abs_F', k: 1e-3, head: 'max |F| [kN]' },
];

/**
 * The picker: a checkbox per controller kind. Two or more ticked make the next load (preset, file,
 * controller reload) a comparison of those, in the order listed; none or one, a plain run. Until
 * the user ticks something, it follows the session's comparison.
 */
export function setupComparePicker() {
  const picker = $('compare-picker');
  const boxes = () => [...picker.querySelectorAll('input[type=checkbox]')];
  let touched = false;
  let followed = null; // the runs last followed, ticked again once the kinds are listed
  picker.addEventListener('change', () => { touched = true; });
  return {
    /** A checkbox per controller kind (GET /api/meta), in its order; what was ticked stays. */
    setKinds(kinds) {
      const ticked = new Set(this.ticked());
      for (const label of picker.querySelectorAll('label.check')) label.remove();
      for (const k of kinds) {
        const label = document.createElement('label');
        label.className = 'check';
        const box = document.createElement('input');
        box.type = 'checkbox';
        box.value = k;
        box.checked = ticked.has(k);
        label.append(box, ` ${k}`);
        picker.append(label);
      }
      if (!touched && followed) this.follow(followed);
    },
    /** The kinds ticked, in the order listed. */
    ticked() { return boxes().filter((b) => b.checked).map((b) => b.value); },
    /** The compare list to send, or null for a plain run. */
    picked() {
      const kinds = this.ticked();
      return kinds.length >= 2 ? kinds.map(compareEntry) : null;
    },
    /** The list was sent: from now on the picker follows the session again. */
    applied() { touched = false; },
    /**
     * The session's runs (GET /api/state "runs"), shown unless the user is choosing; a single
     * run (one run) ticks nothing, as the next plain load is picked with nothing ticked.
     */
    follow(runs) {
      followed = runs;
      if (touched) return;
      const list = runs || [];
      const kinds = new Set(list.length > 1 ? list.map((r) => r.controller) : []);
      for (const b of boxes()) b.checked = kinds.has(b.value);
    },
  };
}

/** The status of a run as the table shows it. */
function statusText(r) {
  if (r.status === 'diverged') return Number.isFinite(r.diverged_at) ? `diverged at ${num(r.diverged_at, 5)} s` : 'diverged';
  return r.status || '–';
}

/** The metrics table: one row per run, the primary first, in the colours of the plots. */
export function setupCompareTable() {
  const panel = $('panel-compare');
  const body = $('compare-rows');
  $('compare-head').replaceChildren(...['run', 'status', ...METRICS.map((m) => m.head)].map((h) => {
    const th = document.createElement('th');
    th.textContent = h;
    return th;
  }));
  return {
    /** @param {import('./compare.js').CompareRuns} runs */
    render(runs) {
      panel.hidden = !runs.active;
      if (!runs.active) {
        body.replaceChildren();
        return;
      }
      const rows = runs.names.map((name, i) => {
        const r = runs.info.get(name) || { name };
        const tr = document.createElement('tr');
        tr.dataset.run = name;
        tr.dataset.status = r.status || '';
        const who = document.createElement('td');
        who.className = 'run-name';
        who.style.setProperty('--run-colour', i === 0 ? 'var(--red)' : runs.colours.get(name));
        who.textContent = i === 0 ? `${name} (primary)` : name;
        const status = document.createElement('td');
        status.dataset.metric = 'status';
        status.textContent = statusText(r);
        tr.append(who, status);
        for (const m of METRICS) {
          const td = document.createElement('td');
          const v = r.metrics?.[m.key];
          td.dataset.metric = m.key;
          td.dataset.value = v === null || v === undefined ? '' : String(v);
          td.textContent = typeof v === 'number' ? num(v * m.k) : '–';
          tr.append(td);
        }
        return tr;
      });
      body.replaceChildren(...rows);
    },
  };
}
