// The runs of the session (server/INTERFACES.md "A comparison, live"): every run's status and
// metrics so far, and the runs besides the primary each with its own column store of e, ev and F.
//
// A batch and a history are every run's, run 0 first ("runs": [{name, status, t, e, ...}], in
// either /ws encoding once decoded); run 0, the primary, is drawn from the page's main store as a
// single run is, which is a display convention only: a single run is the one run of the list, and
// then there is nothing to overlay.

import { EpochGate } from './epoch.js';
import { ColumnStore } from './store.js';

/** The channels a compared run streams. */
export const RUN_COLUMNS = ['t', 'e', 'ev', 'F'];

/** The colours of the runs after the primary, in order (the primary keeps each panel's own). */
export const RUN_COLOURS = ['#1565c0', '#2e7d32', '#8d6e63', '#d81b60', '#37474f', '#f9a825'];

/** Run `index`'s entry of a batch or history when it is the run `name`; else null. */
function runOf(msg, name, index) {
  const r = msg.runs?.[index];
  return r && r.name === name ? r : null;
}

export class CompareRuns {
  constructor() {
    this.names = [];        // every run, the primary first (one, "", for a single run)
    this.info = new Map();  // name -> {name, controller, status, reason, diverged_at, metrics}
    this.stores = new Map(); // name -> ColumnStore, the runs after the primary
    this.colours = new Map();
    this.generation = 0;    // bumps when the set of runs changes
    this.waiting = null;    // the batches since the hello, while the runs' history is still coming
    this.epochs = new EpochGate(); // the load shown
  }

  get others() { return this.names.slice(1); }

  get active() { return this.names.length > 1; }

  /** The sum of the stores' versions: changes whenever something new is to be drawn. */
  get version() {
    let v = this.generation * 1e9;
    for (const s of this.stores.values()) v += s.version;
    return v;
  }

  /** Takes the runs of a full state (hello, GET /api/state) or a batch; returns true when the set changed. */
  setRuns(runs) {
    const list = Array.isArray(runs) ? runs : [];
    const names = list.map((r) => r.name);
    // A batch's runs carry their columns too: the table keeps only what describes the run.
    const info = (r) => {
      const { name, controller, status, reason, diverged_at: at, metrics } = r;
      return Object.fromEntries(Object.entries({ name, controller, status, reason, diverged_at: at, metrics })
        .filter(([, v]) => v !== undefined));
    };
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
      const merged = { ...(this.info.get(r.name) || {}), ...info(r) };
      if (merged.status !== 'diverged') { delete merged.diverged_at; delete merged.reason; } // a reset or reload
      this.info.set(r.name, merged);
    }
    return changed;
  }

  /**
   * A new connection's hello, or a new load followed: the runs' history is on its way; the batches
   * until it comes are kept to be put back after it.
   */
  hello(state) {
    this.epochs.reset(state.epoch);
    this.expectHistory(state.runs);
  }

  /** @private */
  expectHistory(runs) {
    this.setRuns(runs);
    this.waiting = this.others.length ? [] : null;
  }

  /**
   * What a message of load `epoch` (with its runs) is to the page (EpochGate.see): for 'new',
   * nothing held is of that load any more, and its history is to be read.
   */
  follow(epoch, runs) {
    const seen = this.epochs.see(epoch);
    if (seen === 'new') {
      this.names = [];
      this.expectHistory(runs);
    }
    return seen;
  }

  /** A live batch: each run's rows, status and metrics; returns follow()'s verdict ('old': dropped). */
  batch(msg) {
    const seen = this.follow(msg.epoch, msg.runs);
    if (seen === 'old') return seen;
    this.setRuns(msg.runs);
    if (this.waiting) {
      this.waiting.push(msg);
      if (this.waiting.length > 600) this.waiting = null; // 20 s and no history: none comes
    }
    this.others.forEach((name, i) => {
      const r = runOf(msg, name, i + 1);
      if (r) this.stores.get(name).appendColumns(r);
    });
    return seen;
  }

  /** A history (every run's): the stores are replaced, the batches since the hello put back. */
  history(msg) {
    const seen = this.follow(msg.epoch, msg.runs);
    if (seen === 'old') return seen;
    this.others.forEach((name, i) => {
      const r = runOf(msg, name, i + 1);
      if (!r) return;
      const store = this.stores.get(name);
      store.load(r);
      for (const m of this.waiting || []) {
        const rm = runOf(m, name, i + 1);
        if (rm) store.appendColumns(rm);
      }
    });
    this.waiting = null;
    return seen;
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
