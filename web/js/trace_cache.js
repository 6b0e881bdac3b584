// The server's history for the frozen views, decided without the DOM or the network: which
// answer of GET /api/trace the plots want (the whole run while paused, the range while zoomed),
// when to ask (not twice for one view, not while offline, not again at once after a failure, one
// request at a time), and whether an answer is still wanted when it comes. main.js injects the
// request and the clock; tests/web/trace_cache.test.mjs runs it under node --test.

import { liveWindow, wholeRun } from './view_model.js';

/** GET /api/trace's query for every run over [t0, t1] (the whole history when t0 is null). */
export function traceQuery(t0, t1, buckets) {
  const q = new URLSearchParams({ max_points: String(Math.min(20000, 4 * buckets)) });
  if (t0 !== null) {
    q.set('from', String(Math.max(0, t0)));
    q.set('to', String(Math.max(t1, t0 + 1e-3)));
  }
  // Every run over the same range in one answer (runs=all), read by the server at once, so that
  // all are of one load: asked for one by one, a scenario loaded in between left a name unknown
  // (a 404).
  q.set('runs', 'all');
  return q;
}

/** GET /api/trace's query for a download (CSV, MAT): the zoomed range, else the whole run. */
export function downloadQuery(format, view) {
  const q = new URLSearchParams({ format, max_points: '1000000' });
  if (view.mode === 'range') {
    q.set('from', String(Math.max(0, view.t0)));
    q.set('to', String(view.t1));
  }
  return q;
}

export class TraceCache {
  /**
   * fetchTrace(t0, t1): the promise of the answer; accept(answer): false when it is of an older
   * load than the one shown (dropped); build(answer): {store, runs} to draw from; isOpen(): whether
   * the stream is up (offline the live store stands in, the reconnect brings the history); now():
   * ms; defer(fn): fn after a short settling delay (a zoom being dragged asks once).
   */
  constructor({ fetchTrace, accept, build, isOpen, now, defer, retryMs = 2000 }) {
    Object.assign(this, { fetchTrace, accept, build, isOpen, now, defer, retryMs });
    this.store = null;    // the answer drawn from, for `key`
    this.runs = new Map(); // its other runs' stores, by name
    this.key = '';        // the view the answer is for
    this.wanted = '';     // the view asked for
    this.busy = false;
    this.failedAt = -Infinity;
  }

  /** Whether the answer held is the one for view `key`. */
  holds(key) {
    return this.key === key;
  }

  /** The view `key` wants the runs over [t0, t1] (t0 null: the whole history). */
  want(key, t0, t1) {
    if (this.key === key || this.wanted === key) return;
    if (!this.isOpen() || this.now() - this.failedAt < this.retryMs) return;
    this.wanted = key;
    this.defer(() => this.ask(key, t0, t1));
  }

  /** Returns when the answer is taken or given up (for the tests). */
  async ask(key, t0, t1) {
    if (this.busy) { this.wanted = ''; return; } // the next frame asks again
    this.busy = true;
    try {
      const msg = await this.fetchTrace(t0, t1);
      if (!this.accept(msg)) {
        if (this.wanted === key) this.wanted = '';
        return;
      }
      if (this.wanted === key) {
        const { store, runs } = this.build(msg);
        this.store = store;
        this.runs = runs;
        this.key = key;
      }
    } catch {
      // The live store stands in; a later frame asks again.
      this.failedAt = this.now();
      if (this.wanted === key) this.wanted = '';
    } finally {
      this.busy = false;
    }
  }
}

/**
 * The range to show and the store to draw it from: a zoomed range from its trace (the live store
 * until it comes), the live window ending at `liveEdge` while running, and paused the whole run
 * from its trace. `gen` counts replacements of the live history (a trace of an older one is not
 * drawn).
 */
export function frameView({ view, running, liveEdge, live, gen, cache }) {
  if (view.mode === 'range') {
    const key = `r:${view.t0}:${view.t1}:${gen}`;
    cache.want(key, view.t0, view.t1);
    return [view.t0, view.t1, cache.holds(key) ? cache.store : live];
  }
  if (running) return [...liveWindow(liveEdge, view.span), live];
  const key = `w:${live.lastT}:${gen}`;
  cache.want(key, null, null);
  const src = cache.holds(key) ? cache.store : live;
  return [...wholeRun(src.firstT, src.lastT), src];
}
