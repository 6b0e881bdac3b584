// What a railway engineer reads besides the tracking, beside the comparison: each run's energy
// drawn from and returned to the line, its jerk, and the next stop of the line it has not made
// (metrics of GET /api/state and the batches; engine/MODEL.md, "Energy, comfort and stops").

import { num } from './format.js';

/** The columns: a heading and the cell's text from a run's metrics. */
export const RIDE_COLUMNS = [
  { head: 'drawn [kWh]', text: (m) => num(m.energy_drawn_kwh) },
  { head: 'returned [kWh]', text: (m) => num(m.energy_returned_kwh) },
  { head: 'max |jerk| [m/s³]', text: (m) => num(m.max_abs_jerk) },
  { head: 'RMS jerk [m/s³]', text: (m) => num(m.rms_jerk) },
  { head: 'next stop', text: nextStopText },
];

/**
 * The first stop not made yet: where, and when the reference stops there; after the last one,
 * the worst delay; '–' without a line (or before the metrics arrive).
 */
export function nextStopText(m) {
  const stops = m?.stations;
  if (!Array.isArray(stops) || stops.length === 0) return '–';
  const next = stops.find((s) => s.arrival === null || s.arrival === undefined);
  if (next) return `${num(next.position / 1000)} km at ${num(next.reference_arrival)} s`;
  return `all made, worst delay ${num(m.worst_delay_s)} s`;
}

/** The rows: [name, cell texts...] per run, in the order of `names`. */
export function rideRows(names, info) {
  return names.map((name) => {
    const m = info.get(name)?.metrics;
    return [name === '' ? 'run' : name, ...RIDE_COLUMNS.map((c) => (m ? c.text(m) : '–'))];
  });
}

/** The table in #panel-ride; render() takes the comparison's runs (a single run is one row). */
export function setupRideTable() {
  const $ = (id) => document.getElementById(id);
  const body = $('ride-rows');
  $('ride-head').replaceChildren(...['run', ...RIDE_COLUMNS.map((c) => c.head)].map((h) => {
    const th = document.createElement('th');
    th.textContent = h;
    return th;
  }));
  return {
    /** @param {import('./compare.js').CompareRuns} runs */
    render(runs) {
      body.replaceChildren(...rideRows(runs.names, runs.info).map((cells) => {
        const tr = document.createElement('tr');
        tr.append(...cells.map((text) => {
          const td = document.createElement('td');
          td.textContent = text;
          return td;
        }));
        return tr;
      }));
    },
  };
}
