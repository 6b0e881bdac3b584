// The primary run's samples as the stream and the history bring them, decided without the DOM:
// the history replaces the store and the batches that came before it are put back after it; a
// generation counts every replacement of the history (reconnect, reset, new load, other runs), so
// that an answer asked for an older one is not drawn. main.js feeds it the messages;
// tests/web/live_history.test.mjs runs it under node --test.

export class LiveHistory {
  /** `store`: the ColumnStore the plots draw the live run from. */
  constructor(store) {
    this.store = store;
    this.gen = 0;
    this.pending = null; // the batches since the hello (or a new load) while its history is coming
  }

  /** What is held no longer matches the history (the runs changed): bump the generation. */
  replaced() {
    this.gen++;
  }

  /** A hello: the history follows it; keep the batches until then. */
  hello() {
    this.pending = [];
  }

  /** A newer load than the one shown: drop what is held, keep its batches until its history. */
  newLoad() {
    this.store.clear();
    this.pending = [];
    this.gen++;
  }

  /** The new load's history could not be read: the next hello brings it. */
  lost() {
    this.pending = null;
  }

  /**
   * A history message or answer of load `epoch` (its primary run `primary`): the store replaced,
   * then the batches of that load that came since put back (those it holds are skipped by time).
   */
  history(primary, epoch) {
    this.store.load(primary);
    for (const m of this.pending || []) if (m.epoch === epoch) this.store.appendColumns(m.runs?.[0] ?? {});
    this.pending = null;
    this.gen++;
  }

  /**
   * A batch of the load shown, `prevT` the state's time before it: its primary samples appended.
   * Returns {added, rewound} (rewound: the run went back, the store started over).
   */
  batch(msg, prevT) {
    if (this.pending) this.pending.push(msg);
    const r = this.store.appendColumns(msg.runs?.[0] ?? {});
    if (r.rewound || (msg.state && msg.state.t < prevT - 1e-9)) this.gen++;
    return r;
  }
}
