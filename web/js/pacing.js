// When the page does things, decided without the DOM: a burst of events refreshes once after it
// settles (Debouncer), the tables are rebuilt at most a few times a second (Throttle). The timer
// functions are injected so that tests/web/pacing.test.mjs runs them under node --test.

const timers = { setTimeout: (...a) => globalThis.setTimeout(...a), clearTimeout: (id) => globalThis.clearTimeout(id) };

/** Runs fn `ms` after the last call under its key: a burst ends in one call. */
export class Debouncer {
  constructor({ setTimeout, clearTimeout } = timers) {
    Object.assign(this, { setTimeout, clearTimeout });
    this.pending = new Map();
  }

  call(key, ms, fn) {
    this.clearTimeout(this.pending.get(key));
    this.pending.set(key, this.setTimeout(() => { this.pending.delete(key); fn(); }, ms));
  }
}

/** Runs fn at most once per `ms`: the first call schedules it, the calls until then join it. */
export class Throttle {
  constructor(ms, fn, { setTimeout } = timers) {
    Object.assign(this, { ms, fn, setTimeout });
    this.timer = 0;
  }

  soon() {
    if (this.timer) return;
    this.timer = this.setTimeout(() => { this.timer = 0; this.fn(); }, this.ms);
  }
}
