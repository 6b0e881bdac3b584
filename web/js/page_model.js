// The page's state without the DOM: the run's status (the status line), the scenario and its
// modes, the fault list, the session's events and the view of the plots. main.js changes it only
// through the named functions below, as the stream and the REST answers arrive; the panels and the
// test hook only read it. Each change makes new objects, so that what a reader holds is never
// changed under it. tests/web/page_model.test.mjs runs it under node --test.

import { num, seconds } from './format.js';
import { faultMarks, liveView, modeIntervals, rangeView, spanView, viewLabel } from './view_model.js';

/** The events kept for the markers (the log keeps its own 400). */
export const MAX_EVENTS = 2000;

export class PageModel {
  #state = Object.freeze({
    t: 0, running: false, speed: 1, status: 'ok', mode: 1, healthy: NaN, healthy_est: NaN, realtime_factor: 0,
  });

  #meta = Object.freeze({ scenario: '', duration: 0, motors: 0 });

  #scenario = null; // GET /api/scenario
  #modes = [];      // GET /api/state's modes: [{mode, from, label}]
  #faults = [];     // GET /api/faults
  #events = [];
  #view = Object.freeze({ mode: 'live', t0: 0, t1: 0, span: 120 });

  get state() { return this.#state; }
  get meta() { return this.#meta; }
  get scenario() { return this.#scenario; }
  get faults() { return this.#faults; }
  get events() { return this.#events; }
  get view() { return this.#view; }

  /** A state (a batch's brief one, or a full state's): whether running or paused changed. */
  applyState(s) {
    const wasRunning = !!this.#state.running;
    this.#state = Object.freeze({ ...this.#state, ...s });
    return wasRunning !== !!this.#state.running;
  }

  /** A full state (hello, GET /api/state): the run's name, duration and motors, its modes and faults. */
  applyFullState(s) {
    this.#meta = Object.freeze({ scenario: s.scenario, duration: s.duration, motors: s.motors });
    this.#modes = Object.freeze([...(s.modes || [])]);
    this.setFaults(s.faults || []);
  }

  setScenario(scenario) { this.#scenario = scenario; }

  setFaults(faults) { this.#faults = Object.freeze([...faults]); }

  /** The session's events so far (GET /api/events). */
  setEvents(events) { this.#events = Object.freeze([...events]); }

  /** An event of the stream; the newest MAX_EVENTS are kept. */
  addEvent(e) { this.#events = Object.freeze([...this.#events, e].slice(-MAX_EVENTS)); }

  /** The range t0..t1 frozen (a drag, the wheel, a pan). */
  zoomTo(t0, t1) { this.#view = Object.freeze(rangeView(this.#view, t0, t1)); }

  /** Back to the live window ("Reset zoom"). */
  resetZoom() { this.#view = Object.freeze(liveView(this.#view)); }

  /** The live window `span` seconds wide. */
  setSpan(span) { this.#view = Object.freeze(spanView(this.#view, span)); }

  /** The label beside the zoom button. */
  viewLabel() { return viewLabel(this.#view, this.#state.running, num); }

  /** The run's length: the state's, else the scenario's. */
  duration() { return this.#meta.duration || this.#scenario?.duration || 0; }

  /** The mode bands of the plots (view_model.js modeIntervals). */
  modeBands() { return modeIntervals(this.#modes, this.#events, this.duration()); }

  /** The fault markers of the plots (view_model.js faultMarks). */
  faultMarks() { return faultMarks(this.#events, this.#faults); }

  /** The speed as the speed select's values spell it. */
  speedValue() { return this.#state.speed === 'max' ? 'max' : String(this.#state.speed); }

  /**
   * The status line's texts, the run button's label and its status, of state `s` as it arrived
   * (a batch's brief state names no reason: a divergence's is shown with the full state's).
   */
  statusLine(s = this.#state) {
    const d = this.#meta.duration;
    const band = this.modeBands()[s.mode - 1];
    return {
      simTime: d ? `${seconds(s.t)} / ${num(d)} s` : seconds(s.t),
      rtf: s.running ? `${num(s.realtime_factor, 3)}x` : `paused (${s.speed === 'max' ? 'max' : `${num(s.speed)}x`})`,
      mode: band ? band.label : `mode ${s.mode}`,
      healthyTrue: num(s.healthy, 4),
      healthyEst: num(s.healthy_est, 4),
      runStatus: s.status === 'diverged' && s.reason ? `diverged: ${s.reason}` : s.status,
      status: s.status,
      running: !!s.running,
      runLabel: s.running ? 'Pause' : 'Start',
    };
  }

  /** What the run button asks for: pause a running run, else start it. */
  toggleAction() { return this.#state.running ? 'pause' : 'start'; }
}
