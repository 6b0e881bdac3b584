// A live comparison (server/INTERFACES.md "A comparison, live"): the runs besides the primary,
// each with its own column store of e, ev and F, and every run's status and metrics so far.
//
// The primary (the comparison's first run) stays in the page's main store, drawn as a single run
// is; the others come in every batch row for row with it (JSON: "runs": [{name, e, ev, F}];
// compact: header "runs": [names] and the columns NAME.e, NAME.ev, NAME.F) and have a history of
// their own after the primary's ("run": NAME). Without a comparison every list here is empty.

import { ColumnStore } from './store.js';

/** The channels a compared run streams. */
export const RUN_COLUMNS = ['t', 'e', 'ev', 'F'];

/** The colours of the runs after the primary, in order (the primary keeps each panel's own). */
export const RUN_COLOURS = ['#1565c0', '#2e7d32', '#8d6e63', '#d81b60', '#37474f', '#f9a825'];

/** A run's columns out of a batch, in either encoding; null when the batch lacks that run. */
function runColumns(msg, name, index) {
  const r = msg.runs?.[index];
  if (r && typeof r === 'object') return r.name === name ? { t: msg.t, e: r.e, ev: r.ev, F: r.F } : null;
  if (r === name) return { t: msg.t, e: msg[`${name}.e`], ev: msg[`${name}.ev`], F: msg[`${name}.F`] };
  return null;
}

export class CompareRuns {
  constructor() {
    this.names = [];        // every run, the primary first ([] without a comparison)
    this.info = new Map();  // name -> {name, controller, status, reason, diverged_at, metrics}
    this.stores = new Map(); // name -> ColumnStore, the runs after the primary
    this.colours = new Map();
    this.generation = 0;    // bumps when the set of runs changes
    this.waiting = null;    // the batches since the hello, while some run's history is still coming
    this.missing = new Set();
  }

  get others() { return this.names.slice(1); }

  get active() { return this.names.length > 1; }

  /** The sum of the stores' versions: changes whenever something new is to be drawn. */
  get version() {
    let v = this.generation * 1e9;
    for (const s of this.stores.values()) v += s.version;
    return v;
  }

  /** Takes the runs of a full state (hello, GET /api/state) or a brief one; returns true when the set changed. */
  setRuns(runs) {
    const list = Array.isArray(runs) ? runs : [];
    const names = list.map((r) => r.name);
    const changed = names.length !== this.names.length || names.some((n, i) => n !== this.names[i]);
    if (changed) {
      this.names = names;
      this.info = new Map();
      this.stores = new Map();
      this.colours = new Map();
      this.others.forEach((n, i) => {
        this.stores.set(n, new ColumnStore(1 << 17, RUN_COLUMNS));
        this.colours.set(n, RUN_COLOURS[i % RUN_COLOURS.length]);
      });
      this.generation++;
    }
    for (const r of list) {
      const merged = { ...(this.info.get(r.name) || {}), ...r };
      if (merged.status !== 'diverged') { delete merged.diverged_at; delete merged.reason; } // a reset or reload
      this.info.set(r.name, merged);
    }
    return changed;
  }

  /** A new connection: the histories of the runs after the primary are on their way. */
  hello(state) {
    this.setRuns(state.runs);
    this.missing = new Set(this.others);
    this.waiting = this.missing.size ? [] : null;
  }

  /** A live batch: each run's rows, and its status and metrics from the brief state. */
  batch(msg) {
    // A brief state without runs is a single run's (a plain scenario loaded since).
    if (msg.state) this.setRuns(msg.state.runs);
    if (this.waiting) {
      this.waiting.push(msg);
      if (this.waiting.length > 600) this.waiting = null; // 20 s and a history still missing: none comes
    }
    this.others.forEach((name, i) => {
      const cols = runColumns(msg, name, i);
      if (cols) this.stores.get(name).appendColumns(cols);
    });
  }

  /** A history message with "run": that run's store is replaced, the batches since the hello put back. */
  history(msg) {
    const store = this.stores.get(msg.run);
    if (!store) return;
    store.load(msg);
    const i = this.others.indexOf(msg.run);
    for (const m of this.waiting || []) {
      const cols = runColumns(m, msg.run, i);
      if (cols) store.appendColumns(cols);
    }
    this.missing.delete(msg.run);
    if (!this.missing.size) this.waiting = null;
  }

  /** A run's own event (diverged, finished) brings its time. */
  event(e) {
    const r = e.run && this.info.get(e.run);
    if (!r) return;
    if (e.kind === 'diverged') this.info.set(e.run, { ...r, status: 'diverged', diverged_at: e.t, reason: e.reason ?? r.reason });
  }

  /** [{name, colour, store}] of the runs after the primary, from `stores` (the live ones by default). */
  overlays(stores = this.stores) {
    return this.others.filter((n) => stores.has(n)).map((n) => ({ name: n, colour: this.colours.get(n), store: stores.get(n) }));
  }
}
