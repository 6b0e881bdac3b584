// What the plots show, decided without the DOM: the live window's gliding right edge, the zoom
// arithmetic, the label of the view, and the mode bands and fault markers from the run's events
// and fault list, when a frame redraws, what an event makes the page read again and the
// stream's counters the test hook hands out. main.js feeds it what arrives and puts its answers
// on screen; tests/web/view_model.test.mjs runs it under node --test.

/**
 * Smooth scrolling: the window's right edge glides from where it is to the newest time over 1.5
 * batch intervals (so it is still moving when the next batch comes), and the plots move on every
 * frame rather than in 30 Hz jumps; the price is ~50 ms of display lag.
 */
export class Glide {
  constructor() {
    this.from = 0;
    this.to = 0;
    this.at = 0;        // ms, when the newest time arrived
    this.interval = 33; // ms, the batches' smoothed interval
  }

  /** The right edge at `now` [ms]. */
  time(now) {
    const f = Math.min(1, Math.max(0, (now - this.at) / (1.5 * this.interval)));
    return this.from + (this.to - this.from) * f;
  }

  /** The newest time `t` arrived at `now`; `rewound`: the run went back (reset, new load), jump. */
  arrived(t, now, rewound) {
    const shown = rewound ? t : this.time(now);
    if (this.at) this.interval = Math.min(200, Math.max(16, 0.8 * this.interval + 0.2 * (now - this.at)));
    this.from = Math.min(shown, t);
    this.to = t;
    this.at = now;
  }
}

/** The range [t0, t1] zoomed by `factor` around time `at`, never narrower than 50 ms. */
export function zoomedRange(t0, t1, factor, at) {
  const span = Math.max(0.05, (t1 - t0) * factor);
  const f = (at - t0) / (t1 - t0 || 1);
  return [at - f * span, at + (1 - f) * span];
}

/** The live window ending at `tRight` (at least 1 ms, so that it is never empty). */
export function liveWindow(tRight, span) {
  const t1 = Math.max(tRight, 1e-3);
  return [Math.max(0, t1 - span), t1];
}

/** The paused view: the whole run the store holds, from 0 (or earlier), at least 1 s wide. */
export function wholeRun(firstT, lastT) {
  const t0 = Number.isFinite(firstT) ? Math.min(firstT, 0) : 0;
  const t1 = Number.isFinite(lastT) ? lastT : 0;
  return [t0, Math.max(t1, t0 + 1)];
}

// The view: { mode: 'live' | 'range', t0, t1 (s, the frozen range), span (s, the live window) }.
// Each change makes a new one, so that what a frame read is never changed under it.

/** The range t0..t1 frozen (a drag, the wheel, a pan); the same view when the range is empty. */
export function rangeView(view, t0, t1) {
  return t1 > t0 ? { ...view, mode: 'range', t0, t1 } : view;
}

/** Back to the live window ("Reset zoom"). */
export function liveView(view) {
  return { ...view, mode: 'live' };
}

/** The live window `span` seconds wide; the same view for a span that is not a positive number. */
export function spanView(view, span) {
  return Number.isFinite(span) && span > 0 ? { ...view, span } : view;
}

/** What the label beside the zoom button says of the view. */
export function viewLabel(view, running, num) {
  if (view.mode === 'range') return `zoomed: ${num(view.t0, 5)}–${num(view.t1, 5)} s`;
  if (running) return `live: last ${num(view.span)} s`;
  return 'paused: whole run';
}

/** The events of the run as it stands: those since the last scenario load or reset. */
export function runEvents(events) {
  let first = 0;
  events.forEach((e, i) => {
    if (e.kind === 'scenario' || (e.kind === 'control' && e.action === 'reset')) first = i + 1;
  });
  return events.slice(first);
}

/**
 * Modes by position ("from": null) start when the train gets there: their stretches of time are
 * the run's, told by its mode events (one at every switch, at the crossing the engine located
 * inside its step). The run starts in the first mode; the current one reaches to the end.
 */
function positionModeIntervals(modes, events, end) {
  const label = (i) => modes[i]?.label ?? `M${i + 1}`;
  const out = [];
  let current = 0;
  let t0 = 0;
  for (const e of runEvents(events)) {
    if (e.kind !== 'mode' || !Number.isInteger(e.mode) || e.mode - 1 === current) continue;
    if (e.t > t0) out.push({ t0, t1: e.t, index: current, label: label(current) });
    current = e.mode - 1;
    t0 = e.t;
  }
  out.push({ t0, t1: Math.max(end, t0), index: current, label: label(current) });
  return out;
}

/**
 * The mode bands: [{t0, t1, index, label}]. The labels come from the server (GET /api/state
 * "modes"): the same the snapshot draws. Modes by time reach from their `from` to the next one's.
 */
export function modeIntervals(modes, events, end) {
  if (modes.some((m) => m.from === null)) return positionModeIntervals(modes, events, end);
  return modes.map((m, i) => ({
    t0: m.from,
    t1: i + 1 < modes.length ? modes[i + 1].from : end,
    index: i,
    label: m.label,
  }));
}

/**
 * The fault markers, by time: [{t, label, end}], each time and kind once. Past fault times come
 * from the run's events (a repaired fault leaves the fault list), the scheduled ones from the
 * fault list.
 */
export function faultMarks(events, faults) {
  const marks = [];
  const seen = new Set();
  const add = (t, label, end) => {
    if (!Number.isFinite(t)) return;
    const k = `${t.toFixed(3)}|${end}`;
    if (seen.has(k)) return;
    seen.add(k);
    marks.push({ t, label, end });
  };
  for (const e of runEvents(events)) {
    if (e.kind === 'fault_start') {
      add(e.t, `motor ${e.motor} fails (#${e.fault_id})`, false);
    } else if (e.kind === 'fault_end') {
      add(e.t, `#${e.fault_id} ends`, true);
    } else if (e.kind === 'fault_repaired') {
      add(e.t, `#${e.fault_id} repaired`, true);
    }
  }
  for (const f of faults) {
    add(f.from, `motor ${f.motor} fails (#${f.id})`, false);
    if (f.to !== null && f.to !== undefined) add(f.to, `#${f.id} ends`, true);
  }
  marks.sort((a, b) => a.t - b.t);
  return marks;
}

/**
 * Whether a frame must redraw: only when what it would draw changed (the range, the source and
 * its version, the comparison, the markers, the width). The markers count their own changes.
 */
export class RedrawGate {
  constructor() {
    this.last = '';
    this.markers = 0;
  }

  markersMoved() {
    this.markers++;
  }

  /** `source`: 's' the live store, 't' a fetched trace; `version`: that store's version. */
  due({ t0, t1, source, version, runsVersion, width }) {
    const key = `${t0}|${t1}|${source}${version}|${runsVersion}|${this.markers}|${width}`;
    if (key === this.last) return false;
    this.last = key;
    return true;
  }
}

const FAULT_LIST_EVENTS = new Set(['fault_injected', 'fault_repaired', 'fault_start', 'fault_end']);

/**
 * What an event makes the page read again or redraw: the runs' exact numbers (`runs`, in a
 * comparison: a run's own event or a control), the markers, the fault list, the gains, and
 * after a new scenario the whole state (`all`).
 */
export function eventRefreshes(e, comparing) {
  return {
    runs: comparing && (!!e.run || e.kind === 'control'),
    markers: e.kind.startsWith('fault_') || e.kind === 'control' || e.kind === 'scenario' || e.kind === 'mode',
    faults: FAULT_LIST_EVENTS.has(e.kind) || (e.kind === 'control' && e.action === 'reset'),
    gains: e.kind === 'gains',
    all: e.kind === 'scenario',
  };
}

/**
 * The stream's counters the test hook hands out and the rate benchmark reads (they are not on
 * the page): animation frames, the redraws among them and their cost, the batches and samples
 * taken in, and the batches and history answers dropped as being of an older load than the one
 * shown. Plain data: a copy (structuredClone) is the counters.
 */
export class StreamStats {
  constructor() {
    this.frames = 0;      // animation frames seen
    this.redraws = 0;     // frames in which the charts were redrawn
    this.renderMs = 0;    // time spent in the last redraw
    this.maxRenderMs = 0;
    this.batches = 0;
    this.samples = 0;
    this.dropped = 0;
  }

  frameSeen() {
    this.frames++;
  }

  /** A redraw that took `ms`. */
  redrawn(ms) {
    this.renderMs = ms;
    this.maxRenderMs = Math.max(this.maxRenderMs, ms);
    this.redraws++;
  }

  /** A batch of the load shown, which added `added` samples to the store. */
  batchTaken(added) {
    this.batches++;
    this.samples += added;
  }

  /** A batch or a history answer of an older load. */
  oldDropped() {
    this.dropped++;
  }
}
