// The hstsim dashboard: wires the /ws stream, the column store, the plots and the panels.
//
// Views: while running, a rolling window that ends at the newest sample and scrolls smoothly (it
// is redrawn on every animation frame); while paused, the whole run from the server's history
// (/api/trace); a zoom (drag, wheel) or pan freezes a range, fetched from /api/trace at full
// resolution, until "Reset zoom".

import { ApiError, Commander, getJson, token } from './api.js';
import { CompareRuns, RUN_COLUMNS } from './compare.js';
import { setupComparePicker, setupCompareTable } from './compare_panel.js';
import { Connection } from './connection.js';
import { setupEventLog, setupFaultPanel, setupGainPanel, setupScenarioPanel, setupSnapshot, showMessage } from './panels.js';
import { PlotBoard } from './plots.js';
import { ColumnStore } from './store.js';
import { LineStrip } from './line_strip.js';
import { choiceOf, controllerKindChoices, faultKindChoices, LastAnswer, speedChoices, stepLimits } from './meta.js';
import { eventRefreshes, Glide, RedrawGate, StreamStats, zoomedRange } from './view_model.js';
import { PageModel } from './page_model.js';
import { LiveHistory } from './live_history.js';
import { Debouncer, Throttle } from './pacing.js';
import { testHook } from './test_hook.js';
import { downloadQuery, frameView, TraceCache, traceQuery } from './trace_cache.js';
import { setupRideTable } from './ride_panel.js';
import { createSession, rightOf, sessionLabel, sessionOf, watchLink } from './session.js';

const $ = (id) => document.getElementById(id);

const conn = new Connection('ws');
const store = new ColumnStore();
const compare = new CompareRuns(); // every run and the load shown; the runs after the primary have stores of their own
const stats = new StreamStats(); // the stream's counters, for the test hook

// The page's state (page_model.js): changed here through its functions, read by the panels.
const model = new PageModel();
const cmd = new Commander(conn);
const comparePicker = setupComparePicker();

const debouncer = new Debouncer();
const debounce = (key, ms, fn) => debouncer.call(key, ms, fn);

// ------------------------------------------------------------------------------------------------
// Plots and the view.

const board = new PlotBoard($('plots'), {
  onSelect: (t0, t1) => setRange(t0, t1),
  onZoom: (factor, at) => setRange(...zoomedRange(board.t0, board.t1, factor, at)),
  onPan: (dt) => setRange(board.t0 + dt, board.t1 + dt),
  onReset: () => resetZoom(),
});
// The line under the train, under the distance plot (line scenarios only).
const lineStrip = new LineStrip($('plot-x'));

function setRange(t0, t1) {
  model.zoomTo(t0, t1);
  updateViewLabel();
}
function resetZoom() {
  model.resetZoom();
  updateViewLabel();
}

// The live window's right edge, gliding to the newest time (view_model.js).
const glide = new Glide();

// History from the server for frozen views: whole run when paused, or the zoomed range.
const trace = new TraceCache({
  fetchTrace: (t0, t1) => getJson(`api/trace?${traceQuery(t0, t1, board.buckets())}`),
  accept: (msg) => {
    const seen = compare.follow(msg.epoch, msg.runs);
    if (seen === 'new') followNewLoad();
    if (seen === 'old') stats.oldDropped();
    return seen !== 'old';
  },
  build: (msg) => {
    const [primary, ...others] = msg.runs;
    const runs = new Map();
    for (const r of others) {
      const rs = new ColumnStore(Math.max(2, r.t.length + 1), RUN_COLUMNS);
      rs.load(r);
      runs.set(r.name, rs);
    }
    const s = new ColumnStore(Math.max(2, primary.t.length + 1));
    s.load(primary);
    return { store: s, runs };
  },
  isOpen: () => conn.isOpen(),
  now: () => performance.now(),
  defer: (fn) => debounce('trace', 120, fn),
});

// The live run's samples and the generation of its history (reconnect, reset, new scenario).
const feed = new LiveHistory(store);
const redraw = new RedrawGate();
function frame(now) {
  requestAnimationFrame(frame);
  stats.frameSeen();
  const [t0, t1, src] = frameView({
    view: model.view, running: model.state.running, liveEdge: glide.time(now), live: store, gen: feed.gen, cache: trace,
  });
  // The other runs of a comparison from the live stores, or with a fetched trace, from its runs'.
  const runs = compare.overlays(src === store ? compare.stores : trace.runs);
  const width = board.charts[0].u.width;
  if (!redraw.due({ t0, t1, source: src === store ? 's' : 't', version: src.version, runsVersion: compare.version, width })) return;
  const a = performance.now();
  board.render(t0, t1, src, runs);
  if (lineStrip.line) lineStrip.setTrain(store.length ? store.at('x', store.length - 1) : NaN);
  stats.redrawn(performance.now() - a);
}
requestAnimationFrame(frame);

function updateViewLabel() {
  $('view-label').textContent = model.viewLabel();
}

$('window').addEventListener('change', (e) => {
  model.setSpan(Number(e.target.value));
  updateViewLabel();
});
$('btn-zoom-reset').addEventListener('click', resetZoom);

// ------------------------------------------------------------------------------------------------
// Markers: mode intervals from the scenario, fault times from the fault list and the events.

function updateMarkers() {
  board.setMarkers(model.modeBands(), model.faultMarks());
  redraw.markersMoved();
}

// ------------------------------------------------------------------------------------------------
// Status line.

function setText(id, text) {
  const el = $(id);
  if (el.textContent !== text) el.textContent = text;
}

function applyState(s) {
  const runningChanged = model.applyState(s);
  const line = model.statusLine(s);
  setText('sim-time', line.simTime);
  setText('rtf', line.rtf);
  setText('mode', line.mode);
  setText('healthy-true', line.healthyTrue);
  setText('healthy-est', line.healthyEst);
  setText('run-status', line.runStatus);
  $('run-status').dataset.status = line.status;
  const run = $('btn-run');
  if (run.textContent !== line.runLabel) run.textContent = line.runLabel;
  run.dataset.running = String(line.running);
  $('btn-step').disabled = line.running;
  const speed = $('speed');
  const sv = model.speedValue();
  if (document.activeElement !== speed && speed.value !== sv && [...speed.options].some((o) => o.value === sv)) speed.value = sv;
  if (runningChanged) updateViewLabel();
  setText('missed', String(conn.missed));
  document.querySelector('.missed-wrap').hidden = conn.missed === 0;
}

function connectionBadge(detail) {
  const el = $('conn-status');
  const { state } = detail;
  const text = {
    connecting: 'connecting…',
    open: 'live',
    reconnecting: 'reconnecting…',
    waiting: `reconnecting in ${((detail.delay || 0) / 1000).toFixed(1)} s`,
    closed: 'disconnected',
  }[state] || state;
  el.textContent = text;
  el.dataset.state = state;
}

// ------------------------------------------------------------------------------------------------
// Panels.

const scenarioPanel = setupScenarioPanel({ cmd, picker: comparePicker });
const refreshFaultsSoon = () => debounce('faults', 100, refreshFaults);
const refreshGainsSoon = () => debounce('gains', 100, refreshGains);
const faultPanel = setupFaultPanel({ cmd, refresh: refreshFaultsSoon, now: () => model.state.t });
const gainPanel = setupGainPanel({ cmd, refresh: refreshGainsSoon });
const eventLog = setupEventLog();
setupSnapshot({ visibleRange: () => [board.t0, board.t1], vocabulary: () => vocabulary.get() });

async function refreshFaults() {
  try {
    model.setFaults(await getJson('api/faults'));
    faultPanel.render(model.faults, model.meta.motors);
    updateMarkers();
  } catch { /* shown on the next successful refresh */ }
}

async function refreshGains() {
  try {
    gainPanel.show(await getJson('api/gains'));
  } catch { /* idem */ }
}

/** The gain panel's rows, from the server it is connected to (its table may differ from the last one's). */
async function refreshGainSchema() {
  try {
    gainPanel.build(await getJson('api/gains/schema'));
  } catch { /* retried with the next hello */ }
}

// The server's enumerations and ranges (GET /api/meta): what the selects offer and the inputs
// allow, asked again with each hello as the gain schema is (the server may have changed).
// The plugin laws of a server started with --controllers (GET /api/controllers) go with it.
const vocabulary = new LastAnswer(async () => {
  const [meta, laws] = await Promise.all([getJson('api/meta'), getJson('api/controllers')]);
  return { ...meta, controllers: laws.controllers };
});

function showVocabulary(meta) {
  const speed = $('speed');
  const sv = model.speedValue();
  speed.replaceChildren(...speedChoices(meta.ranges.speed_factor).map((c) => new Option(c.label, c.value)));
  if ([...speed.options].some((o) => o.value === sv)) speed.value = sv;
  scenarioPanel.setKinds(controllerKindChoices(meta));
  faultPanel.setKinds(faultKindChoices(meta));
  comparePicker.setKinds(controllerKindChoices(meta).map((c) => c.value));
  Object.assign($('step-count'), stepLimits(meta));
}

async function refreshVocabulary() {
  try {
    showVocabulary(await vocabulary.reload());
  } catch { /* retried with the next hello */ }
}

/** The full state (hello, GET /api/state): session, faults, gains, status, then the scenario. */
function applyFullState(s, fromRest = false) {
  if (fromRest) {
    const seen = compare.follow(s.epoch, s.runs);
    if (seen === 'old') return; // an answer that took longer than the next load
    if (seen === 'new') followNewLoad(false);
  }
  model.applyFullState(s);
  applyRuns(s.runs);
  // GET /api/state carries the line's profile; the WebSocket hello's state does not (null), so a
  // hello asks for it (refreshLine).
  if (fromRest) lineStrip.setLine(s.line);
  setText('scenario-name', s.scenario);
  document.title = `hstsim: ${s.scenario}`;
  faultPanel.render(model.faults, s.motors);
  gainPanel.show(s.gains || {}, { keepEdits: false });
  applyState({
    t: s.t, running: s.running, speed: s.speed, status: s.status, mode: s.sample?.mode ?? 1,
    healthy: s.sample?.healthy, healthy_est: s.estimates?.healthy_est, realtime_factor: s.realtime_factor,
    reason: s.reason,
  });
  refreshScenario();
  scenarioPanel.refresh();
}

// ------------------------------------------------------------------------------------------------
// A comparison: its runs' overlays and legends, the metrics table, the picker following the session.

const compareTable = setupCompareTable();
const rideTable = setupRideTable();

function showRuns() {
  board.setRuns(compare.names[0] || '', compare.overlays().map(({ name, colour }) => ({ name, colour })));
  compareTable.render(compare);
  rideTable.render(compare);
}

/** The runs of a full state (hello, GET /api/state). */
function applyRuns(runs) {
  if (compare.setRuns(runs)) feed.replaced(); // a fetched trace holds other runs
  comparePicker.follow(runs);
  showRuns();
}

/** The table at most four times a second from the batches' brief states. */
const tables = new Throttle(250, () => { compareTable.render(compare); rideTable.render(compare); });

/** After a pause, a reset or a run's own event: the exact numbers and times from GET /api/state. */
async function refreshRuns() {
  try {
    const s = await getJson('api/state');
    const seen = compare.follow(s.epoch, s.runs);
    if (seen === 'new') followNewLoad();
    if (seen !== 'old') applyRuns(s.runs);
  } catch { /* the next batch updates the table */ }
}

async function refreshLine() {
  try {
    lineStrip.setLine((await getJson('api/state')).line);
  } catch { /* the next hello refreshes */ }
}

async function refreshAll() {
  try {
    applyFullState(await getJson('api/state'), true);
  } catch { /* the next hello or event refreshes */ }
}

async function refreshScenario() {
  try {
    model.setScenario(await getJson('api/scenario'));
    scenarioPanel.setController(choiceOf(model.scenario?.controller));
    updateMarkers();
    applyState(model.state);
  } catch { /* idem */ }
}

async function refreshEvents() {
  try {
    const r = await getJson('api/events?since=0');
    model.setEvents(r.events || []);
    eventLog.clear();
    eventLog.add(model.events);
    updateMarkers();
  } catch { /* idem */ }
}

function onEvent(e) {
  compare.event(e);
  const again = eventRefreshes(e, compare.active);
  if (again.runs) debounce('runs', 100, refreshRuns);
  model.addEvent(e);
  eventLog.add([e]);
  if (again.markers) updateMarkers();
  if (again.faults) refreshFaultsSoon();
  if (again.gains) refreshGainsSoon();
  if (again.all) debounce('all', 50, refreshAll);
}

// ------------------------------------------------------------------------------------------------
// The stream.

conn.addEventListener('state', (ev) => connectionBadge(ev.detail));

/** A history message or answer (every run's): the stores replaced, the batches since put back. */
function applyHistory(msg, now) {
  const primary = msg.runs?.[0];
  if (!primary) return;
  const seen = compare.history(msg);
  if (seen === 'old') {
    stats.oldDropped();
    return;
  }
  // The compact encoding sends the history behind the first live batches: they are put back.
  feed.history(primary, msg.epoch);
  glide.arrived(Number.isFinite(store.lastT) ? store.lastT : 0, now, true);
}

/**
 * The session moved on to a newer load than the one shown (seen in a batch or a state): what is
 * held is of the old one, so the history of the new one is read (its batches until then kept).
 */
async function followNewLoad(withState = true) {
  feed.newLoad();
  if (withState) debounce('all', 0, refreshAll);
  const epoch = compare.epochs.epoch;
  try {
    const q = new URLSearchParams({ runs: 'all', max_points: '6000' }); // a new load: its whole history is short
    const msg = await getJson(`api/trace?${q}`);
    if (compare.epochs.epoch === epoch) applyHistory(msg, performance.now());
  } catch {
    feed.lost(); // the next hello brings the history
  }
}
conn.addEventListener('message', (ev) => {
  const msg = ev.detail;
  const now = performance.now();
  switch (msg.type) {
    case 'hello':
      compare.hello(msg.state);
      feed.hello();
      refreshGainSchema();
      refreshVocabulary();
      applyFullState(msg.state);
      refreshLine();
      refreshEvents();
      break;
    case 'history':
      applyHistory(msg, now);
      break;
    case 'samples': {
      const before = compare.generation;
      const seen = compare.batch(msg);
      if (seen === 'old') { // in flight when the next load was published
        stats.oldDropped();
        break;
      }
      if (seen === 'new') followNewLoad();
      if (compare.generation !== before) {
        feed.replaced();
        showRuns();
        debounce('runs', 100, refreshRuns); // the new runs' controllers
      } else {
        tables.soon(); // the ride table shows a single run too
      }
      const { added, rewound } = feed.batch(msg, model.state.t);
      stats.batchTaken(added);
      if (added) glide.arrived(store.lastT, now, rewound);
      if (msg.state) applyState(msg.state);
      break;
    }
    case 'event':
      onEvent(msg);
      break;
    default:
      break;
  }
});

// ------------------------------------------------------------------------------------------------
// Toolbar.

const toolbarError = $('toolbar-error');
async function control(body) {
  showMessage(toolbarError, null);
  try {
    await cmd.command('control', body);
  } catch (e) {
    showMessage(toolbarError, e);
  }
}

function toggleRun() {
  control({ action: model.toggleAction() });
}

$('btn-run').addEventListener('click', toggleRun);
$('btn-step').addEventListener('click', () => {
  const n = Number($('step-count').value);
  if (!Number.isInteger(n) || n < 1) {
    showMessage(toolbarError, new ApiError('a positive whole number of steps', 'steps'));
    return;
  }
  control({ action: 'step', steps: n });
});
$('btn-reset').addEventListener('click', () => control({ action: 'reset' }));
$('speed').addEventListener('change', async (e) => {
  showMessage(toolbarError, null);
  const v = e.target.value;
  try {
    await cmd.command('speed', { factor: v === 'max' ? 'max' : Number(v) });
  } catch (err) {
    showMessage(toolbarError, err);
  }
});
for (const format of ['csv', 'mat']) {
  $(`lnk-${format}`).addEventListener('click', (e) => {
    e.currentTarget.href = `api/trace?${downloadQuery(format, model.view)}`;
  });
}

// The session this page shows, whether it may steer it, and a session of one's own.
function showSession() {
  const { id } = sessionOf(location.pathname);
  const right = rightOf(location.pathname, token);
  setText('session-name', sessionLabel(id));
  $('session-name').title = id ? `session ${id}` : 'the server\'s root session, shared by everyone who opens its address';
  const badge = $('session-right');
  badge.dataset.right = right;
  badge.textContent = { root: 'shared', steer: 'steering', watch: 'watching' }[right];
  badge.title = {
    root: 'the root session: whoever opens this address sees and steers the same run',
    steer: 'this browser holds the session\'s token: it may steer the run',
    watch: 'no token for this session: the page watches, and its commands are refused',
  }[right];
  const link = $('lnk-watch');
  link.hidden = right !== 'steer';
  link.href = watchLink(location.href);
}
$('btn-new-session').addEventListener('click', async () => {
  showMessage(toolbarError, null);
  try {
    location.assign(await createSession(fetch, location.origin, sessionOf(location.pathname).mount, globalThis.localStorage || null));
  } catch (e) {
    showMessage(toolbarError, new ApiError(`new session: ${e.message}`));
  }
});
$('lnk-watch').addEventListener('click', async (e) => {
  // Copied rather than followed: opened here, this browser (which holds the token) would steer.
  e.preventDefault();
  try {
    await navigator.clipboard.writeText(e.currentTarget.href);
    showMessage(toolbarError, null);
  } catch {
    showMessage(toolbarError, `watch-only link: ${e.currentTarget.href}`);
  }
});

// Space toggles run/pause, except while typing in a field or on a focused control.
document.addEventListener('keydown', (e) => {
  if (e.code !== 'Space' && e.key !== ' ') return;
  if (e.repeat || e.ctrlKey || e.metaKey || e.altKey) return;
  const t = e.target;
  if (t instanceof HTMLElement && (t.isContentEditable || t.closest('input, textarea, select, button, a, [contenteditable]'))) return;
  e.preventDefault();
  toggleRun();
});

// ?test in the address: the one hook the end-to-end test reads what the page does not show
// through (test_hook.js, web/README.md "Test hook").
if (new URLSearchParams(location.search).has('test')) {
  globalThis.__hstsimTestHook = testHook({ model, store, board, conn, compare, lineStrip, stats });
}

updateViewLabel();
showSession();
conn.start();
