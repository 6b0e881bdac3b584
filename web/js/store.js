// Column store for the streamed samples: one Float64Array ring per channel, sized so that ten
// minutes of simulated time fit at every speed (the server streams at most 100 samples per
// simulated second; at 100x it thins to ~64 per 33 ms batch), and a per-pixel min/max
// decimator, so a redraw costs O(points in view) in plain array work and O(plot width) in
// canvas work however much history is held.

/** The channels the dashboard keeps, by the names the server streams (the trace CSV's columns). */
export const COLUMNS = ['t', 'x', 'v', 'xm', 'vm', 'e', 'ev', 'z2', 'F', 'nu0', 'healthy', 'healthy_est',
  'rho_h', 'xi0', 'xi1', 'lambda', 'V2', 'mode'];

/** A column as either /ws encoding has it: a JSON array, or a typed array (columns_frame.js). */
const isColumn = (a) => Array.isArray(a) || ArrayBuffer.isView(a);

export class ColumnStore {
  /**
   * @param {number} capacity samples kept; the oldest are dropped beyond it
   * @param {string[]} columns the channels kept (with 't'); a compared run keeps only its own few
   */
  constructor(capacity = 1 << 17, columns = COLUMNS) {
    this.capacity = capacity;
    this.columns = columns;
    this.cols = {};
    for (const c of columns) this.cols[c] = new Float64Array(capacity);
    this.head = 0; // index of the oldest
    this.length = 0;
    this.version = 0; // bumps on every change, for redraw decisions
    this.envelope = false; // true when the data are (min, max) pairs per bucket (server overview)
  }

  clear() {
    this.head = 0;
    this.length = 0;
    this.envelope = false;
    this.version++;
  }

  get firstT() { return this.length ? this.cols.t[this.head] : NaN; }
  get lastT() { return this.length ? this.cols.t[(this.head + this.length - 1) % this.capacity] : NaN; }

  /** Value of channel `c` at logical index i (0 = oldest). */
  at(c, i) { return this.cols[c][(this.head + i) % this.capacity]; }

  /**
   * Appends the rows of a message with column arrays (samples, history or /api/trace).
   * Rows at or before the last time are dropped (a batch may repeat the history's last samples);
   * a time going backwards (reset, new scenario) clears the store first.
   * @returns {{added:number, rewound:boolean}}
   */
  appendColumns(msg, { allowEqual = false } = {}) {
    const t = msg.t;
    if (!isColumn(t) || t.length === 0) return { added: 0, rewound: false };
    const names = this.columns;
    const src = names.map((c) => (isColumn(msg[c]) ? msg[c] : null));
    let added = 0;
    let rewound = false;
    for (let i = 0; i < t.length; i++) {
      const ti = t[i];
      if (ti === null || ti === undefined) continue;
      if (this.length) {
        const last = this.lastT;
        if (ti < last - 1e-9) {
          // Time went back: the run was reset or another scenario loaded.
          this.clear();
          rewound = true;
        } else if (ti < last + 1e-12 && !allowEqual) {
          continue;
        }
      }
      let slot;
      if (this.length < this.capacity) {
        slot = (this.head + this.length) % this.capacity;
        this.length++;
      } else {
        slot = this.head;
        this.head = (this.head + 1) % this.capacity;
      }
      for (let k = 0; k < names.length; k++) {
        const col = src[k];
        const v = col ? col[i] : null;
        this.cols[names[k]][slot] = v === null || v === undefined ? NaN : v;
      }
      added++;
    }
    if (added || rewound) this.version++;
    return { added, rewound };
  }

  /** Replaces the content with a message's columns (history after connecting, /api/trace). */
  load(msg) {
    this.clear();
    this.appendColumns(msg, { allowEqual: true });
    this.envelope = !!msg.envelope;
  }

  /** First logical index with t >= value (binary search; t is non-decreasing). */
  lowerBound(value) {
    let lo = 0;
    let hi = this.length;
    const t = this.cols.t;
    const cap = this.capacity;
    const h = this.head;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (t[(h + mid) % cap] < value) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  }

  /** The latest value of a channel (NaN when empty). */
  last(c) { return this.length ? this.at(c, this.length - 1) : NaN; }

  /**
   * The rows with t0 <= t <= t1 (plus one on each side, so lines reach the plot's edges),
   * decimated to at most about 2 * buckets rows: within each bucket of time, every channel keeps
   * its minimum and its maximum, in the order they occur, at the bucket's first and last time.
   * Peaks survive at any zoom. NaN becomes null (a gap for uPlot).
   * @param {string[]} names channels wanted besides t
   * @returns {{t:number[], [name:string]: (number|null)[], points:number}}
   */
  view(t0, t1, buckets, names) {
    const out = { t: [], points: 0 };
    for (const n of names) out[n] = [];
    const [a, b] = this.rowsAround(t0, t1);
    if (b <= a) return out;
    out.points = b - a;
    const rows = new RowWriter(this, out, names);
    if (b - a <= 2 * buckets + 2) {
      for (let i = a; i < b; i++) rows.row(i);
      return out;
    }
    // Keep the edge rows exact, decimate the inside.
    rows.row(a);
    const width = (t1 - t0) / buckets;
    for (let i = a + 1; i < b - 1;) i = rows.bucket(i, b - 1, t0 + (Math.floor((this.at('t', i) - t0) / width) + 1) * width);
    rows.row(b - 1);
    return out;
  }

  /** The logical rows [a, b) of [t0, t1] with one more on each side ([0, 0) when there are none). */
  rowsAround(t0, t1) {
    if (!this.length || !(t1 > t0)) return [0, 0];
    return [Math.max(0, this.lowerBound(t0) - 1), Math.min(this.length, this.lowerBound(t1) + 1)];
  }
}

/** Appends a store's rows to a view (store.view): a row as it is, or a bucket's extremes. */
class RowWriter {
  constructor(store, out, names) {
    this.store = store;
    this.T = store.cols.t;
    this.t = out.t;
    this.cols = names.map((n) => store.cols[n]);
    this.outs = names.map((n) => out[n]);
    const nn = names.length;
    this.lo = new Float64Array(nn);
    this.hi = new Float64Array(nn);
    this.loAt = new Int32Array(nn);
    this.hiAt = new Int32Array(nn);
  }

  slot(i) { return (this.store.head + i) % this.store.capacity; }

  /** Logical row i, NaN as null. */
  row(i) {
    const slot = this.slot(i);
    this.t.push(this.T[slot]);
    for (let k = 0; k < this.cols.length; k++) {
      const v = this.cols[k][slot];
      this.outs[k].push(Number.isNaN(v) ? null : v);
    }
  }

  /**
   * The bucket that starts at row `first` and holds the rows before `end` with t < `limit` (at
   * least one, whatever the rounding of `limit`): one row alone as it is, else each channel's
   * minimum and maximum in the order they occur, at the first and last row's times. Returns the
   * row after the bucket.
   */
  bucket(first, end, limit) {
    const last = this.extremes(first, end, limit);
    if (last === first) {
      this.row(first);
      return first + 1;
    }
    this.t.push(this.T[this.slot(first)], this.T[this.slot(last)]);
    for (let k = 0; k < this.outs.length; k++) {
      const o = this.outs[k];
      if (this.loAt[k] < 0) { o.push(null, null); continue; } // all NaN in this bucket
      if (this.loAt[k] <= this.hiAt[k]) o.push(this.lo[k], this.hi[k]);
      else o.push(this.hi[k], this.lo[k]);
    }
    return last + 1;
  }

  /** Each channel's extremes over the bucket from row `first` (lo, hi and their rows); its last row. */
  extremes(first, end, limit) {
    const { T, cols, lo, hi, loAt, hiAt } = this;
    const nn = cols.length;
    for (let k = 0; k < nn; k++) { lo[k] = Infinity; hi[k] = -Infinity; loAt[k] = -1; hiAt[k] = -1; }
    let i = first;
    do {
      const slot = this.slot(i);
      for (let k = 0; k < nn; k++) {
        const v = cols[k][slot];
        if (v < lo[k]) { lo[k] = v; loAt[k] = i; }
        if (v > hi[k]) { hi[k] = v; hiAt[k] = i; }
      }
      i++;
    } while (i < end && T[this.slot(i)] < limit);
    return i - 1;
  }
}
