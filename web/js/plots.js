// The plots: uPlot charts stacked on one shared time axis, with the scenario's mode intervals shaded
// and fault times marked.
//
// Why uPlot: it is made for exactly this, dense streaming time series on a plain <canvas>: ~50 kB
// minified with no dependencies, MIT, maintained, and one chart redraws in a millisecond or two, so
// seven charts can be redrawn on every animation frame while the simulation streams at 100x (the
// e2e test measures it). General-purpose libraries carry much more per update (Chart.js animates and
// re-parses datasets, Plotly is ~3.5 MB and diffs an SVG/DOM scene; SVG libraries create a node per
// point). The page feeds uPlot already decimated data (store.js: min/max per pixel column), so the
// cost of a frame does not grow with the history held.

import { num } from './format.js';
import { chartAxes, chartScales, chartSeries, dragSelection, TEAL } from './chart_options.js';

const uPlot = globalThis.uPlot;

const C = {
  red: '#c62828', blue: '#1565c0', grey: '#6b7280', green: '#2e7d32', orange: '#ef6c00', purple: '#6a1b9a',
  teal: TEAL,
};

/**
 * Each panel: its channels, their units (`k` scales the SI value for display) and styling.
 * `big` marks the headline chart; `runs` the panels that draw every run of a comparison (their
 * first series, in each run's colour).
 */
export const PANELS = [
  {
    id: 'e', title: 'Tracking error e = x − xₘ', unit: 'mm', big: true, runs: true,
    series: [{ col: 'e', label: 'e [mm]', k: 1e3, stroke: C.red, width: 1.6 }],
  },
  {
    id: 'healthy', title: 'Healthy motors: truth vs the adaptation’s estimate 1/ρ̂ₖᵥ', unit: 'motors',
    series: [
      { col: 'healthy', label: 'truth kᵥ', stroke: C.green, width: 2, stepped: true },
      { col: 'healthy_est', label: 'estimate 1/ρ̂ₖᵥ', stroke: C.red, dash: [4, 3] },
    ],
  },
  {
    id: 'xi', title: 'ξ̂ estimates: the failed force on the basis', unit: 'kN',
    series: [
      { col: 'xi0', label: 'ξ̂₀ [kN]', k: 1e-3, stroke: C.blue },
      { col: 'xi1', label: 'ξ̂₁ [kN]', k: 1e-3, stroke: C.orange },
    ],
  },
  {
    id: 'ev', title: 'Speed error eᵥ = v − vₘ', unit: 'm/s', runs: true,
    series: [{ col: 'ev', label: 'eᵥ [m/s]', stroke: C.orange }],
  },
  {
    id: 'F', title: 'Control: total force F and per-motor command ν₀', unit: 'kN', runs: true,
    series: [
      { col: 'F', label: 'F total [kN]', k: 1e-3, stroke: C.purple },
      { col: 'nu0', label: 'ν₀ per motor [kN]', k: 1e-3, stroke: C.teal, scale: 'nu' },
    ],
    rightAxis: { scale: 'nu', unit: 'kN' },
  },
  {
    id: 'x', title: 'Distance: desired xₘ vs actual x', unit: 'km',
    series: [
      { col: 'xm', label: 'xₘ desired [km]', k: 1e-3, stroke: C.grey, width: 3, dash: [6, 4] },
      { col: 'x', label: 'x actual [km]', k: 1e-3, stroke: C.blue },
    ],
  },
  {
    id: 'v', title: 'Speed: desired vₘ vs actual v', unit: 'm/s',
    series: [
      { col: 'vm', label: 'vₘ desired [m/s]', stroke: C.grey, width: 3, dash: [6, 4] },
      { col: 'v', label: 'v actual [m/s]', stroke: C.blue },
    ],
  },
];

const MODE_FILL = ['rgba(0,0,0,0)', 'rgba(21,101,192,0.10)', 'rgba(239,108,0,0.12)', 'rgba(46,125,50,0.10)',
  'rgba(106,27,154,0.10)', 'rgba(0,131,143,0.10)'];

/** Saves the canvas state and clips drawing to the chart's plotting area (restore when done). */
function clipToPlot(u) {
  const { left, top, width, height } = u.bbox;
  u.ctx.save();
  u.ctx.beginPath();
  u.ctx.rect(left, top, width, height);
  u.ctx.clip();
}

/** A column in display units (k: the scale of the SI value; nulls stay gaps). */
function scaled(col, k) {
  if (!k) return col;
  const out = new Array(col.length);
  for (let i = 0; i < col.length; i++) out[i] = col[i] === null ? null : col[i] * k;
  return out;
}

/** A chart's card: its caption, the host uPlot draws in and, for a panel of every run, its legend. */
function chartCard(panel) {
  const card = document.createElement('figure');
  card.className = `plot-card${panel.big ? ' big' : ''}`;
  card.id = `plot-${panel.id}`;
  const cap = document.createElement('figcaption');
  cap.textContent = panel.title;
  const host = document.createElement('div');
  host.className = 'plot-host';
  card.append(cap, host);
  let runLegend = null;
  if (panel.runs) {
    // A comparison's runs, named in their colours (hidden for a single run).
    runLegend = document.createElement('ul');
    runLegend.className = 'run-legend';
    runLegend.hidden = true;
    cap.after(runLegend);
  }
  return { card, host, runLegend };
}

export class PlotBoard {
  /**
   * @param {HTMLElement} container
   * @param {{onSelect(t0:number,t1:number):void, onZoom(factor:number, at:number):void,
   *          onPan(dt:number):void, onReset():void}} handlers
   */
  constructor(container, handlers) {
    this.container = container;
    this.handlers = handlers;
    this.t0 = 0;
    this.t1 = 1;
    this.modes = [];   // {t0, t1, label, index}
    this.faults = [];  // {t, label, end}
    this.draws = 0;    // uPlot draw hooks run on the headline chart (for the smoothness figure)
    this.charts = [];
    this.columns = [...new Set(PANELS.flatMap((p) => p.series.map((s) => s.col)))];
    for (const panel of PANELS) this.charts.push(this.makeChart(panel));
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
  }

  height(panel) {
    const narrow = this.container.clientWidth < 560;
    if (panel.big) return narrow ? 190 : 230;
    return narrow ? 130 : 140;
  }

  makeChart(panel) {
    const { card, host, runLegend } = chartCard(panel);
    this.container.append(card);
    const opts = {
      width: Math.max(200, host.clientWidth || this.container.clientWidth || 600),
      height: this.height(panel),
      scales: chartScales(panel, () => [this.t0, this.t1]),
      axes: chartAxes(panel),
      series: chartSeries(panel, () => uPlot.paths.stepped({ align: 1 })),
      legend: { live: true },
      cursor: {
        sync: { key: 'hstsim' },
        drag: { x: true, y: false, setScale: false },
        points: { size: 5 },
      },
      hooks: this.chartHooks(panel),
    };
    const empty = [[], ...panel.series.map(() => [])];
    const u = new uPlot(opts, empty, host);
    this.attachNavigation(u);
    return { panel, u, host, card, runLegend, runs: [] };
  }

  /** A drag selects a range to zoom to; the mode bands under the grid, labels and faults over it. */
  chartHooks(panel) {
    return {
      setSelect: [(u) => {
        const sel = dragSelection(u.select, (px) => u.posToVal(px, 'x'));
        if (!sel) return;
        u.setSelect({ left: 0, top: 0, width: 0, height: 0 }, false);
        if (sel.t1 > sel.t0) this.handlers.onSelect(sel.t0, sel.t1);
      }],
      drawClear: [(u) => this.drawModes(u)],
      draw: [(u) => {
        if (panel.big) this.drawModeLabels(u);
        this.drawFaults(u, panel);
        if (panel.big) this.draws++;
      }],
    };
  }

  /** Wheel zoom, Shift+wheel / Shift+drag / middle-drag pan, double-click reset. */
  attachNavigation(u) {
    const over = u.over;
    over.addEventListener('wheel', (e) => {
      e.preventDefault();
      const rect = over.getBoundingClientRect();
      const w = rect.width || 1;
      if (e.shiftKey || Math.abs(e.deltaX) > Math.abs(e.deltaY)) {
        const d = (Math.abs(e.deltaX) > Math.abs(e.deltaY) ? e.deltaX : e.deltaY) / w;
        this.handlers.onPan(d * (this.t1 - this.t0));
      } else {
        const at = u.posToVal(e.clientX - rect.left, 'x');
        this.handlers.onZoom(Math.exp(e.deltaY * 0.0015), at);
      }
    }, { passive: false });
    over.addEventListener('dblclick', () => this.handlers.onReset());
    // Captured on the chart's root, before uPlot's own mousedown on `over` starts a selection.
    u.root.addEventListener('mousedown', (e) => {
      if (!(e.shiftKey || e.button === 1) || !over.contains(e.target)) return;
      e.stopPropagation();
      e.preventDefault();
      const w = over.getBoundingClientRect().width || 1;
      let lastX = e.clientX;
      const move = (m) => {
        const dx = m.clientX - lastX;
        lastX = m.clientX;
        if (dx) this.handlers.onPan((-dx / w) * (this.t1 - this.t0));
      };
      const up = () => {
        window.removeEventListener('mousemove', move);
        window.removeEventListener('mouseup', up);
      };
      window.addEventListener('mousemove', move);
      window.addEventListener('mouseup', up);
    }, true);
  }

  drawModes(u) {
    if (!this.modes.length) return;
    const { ctx } = u;
    const { left, top, width, height } = u.bbox;
    clipToPlot(u);
    for (const m of this.modes) {
      if (m.t1 < this.t0 || m.t0 > this.t1 || m.index === 0) continue;
      const x0 = Math.max(left, u.valToPos(m.t0, 'x', true));
      const x1 = Math.min(left + width, u.valToPos(m.t1, 'x', true));
      if (x1 <= x0) continue;
      ctx.fillStyle = MODE_FILL[m.index % MODE_FILL.length] || MODE_FILL[1];
      ctx.fillRect(x0, top, x1 - x0, height);
    }
    ctx.restore();
  }

  /** The mode names, on the headline chart, over the grid (drawn after it). */
  drawModeLabels(u) {
    const { ctx } = u;
    const { left, top, width, height } = u.bbox;
    const dpr = devicePixelRatio;
    clipToPlot(u);
    ctx.font = `${Math.round(11 * dpr)}px system-ui, sans-serif`;
    ctx.textBaseline = 'top';
    ctx.textAlign = 'left'; // uPlot leaves its axes' alignment on the context
    for (const m of this.modes) {
      if (m.t1 < this.t0 || m.t0 > this.t1 || m.index === 0) continue;
      const x0 = Math.max(left, u.valToPos(m.t0, 'x', true));
      const x1 = Math.min(left + width, u.valToPos(m.t1, 'x', true));
      const w = ctx.measureText(m.label).width;
      if (x1 - x0 < w + 8 * dpr) continue; // no room: the band alone says it
      ctx.fillStyle = 'rgba(255,255,255,0.8)';
      ctx.fillRect(x0 + 2 * dpr, top + 2 * dpr, w + 4 * dpr, 14 * dpr);
      ctx.fillStyle = '#444';
      ctx.fillText(m.label, x0 + 4 * dpr, top + 3 * dpr);
    }
    ctx.restore();
  }

  drawFaults(u, panel) {
    if (!this.faults.length) return;
    const { ctx } = u;
    const { left, top, width, height } = u.bbox;
    const dpr = devicePixelRatio;
    clipToPlot(u);
    ctx.lineWidth = 1.5 * dpr;
    ctx.setLineDash([5 * dpr, 3 * dpr]);
    let labelRow = 0;
    for (const f of this.faults) {
      if (f.t < this.t0 || f.t > this.t1) continue;
      const x = Math.round(u.valToPos(f.t, 'x', true)) + 0.5;
      ctx.strokeStyle = f.end ? C.green : C.red;
      ctx.beginPath();
      ctx.moveTo(x, top);
      ctx.lineTo(x, top + height);
      ctx.stroke();
      if (panel.big) {
        ctx.fillStyle = f.end ? C.green : C.red;
        ctx.font = `${Math.round(11 * dpr)}px system-ui, sans-serif`;
        ctx.textBaseline = 'bottom';
        // Right of the line, or left of it near the right edge.
        const w = ctx.measureText(f.label).width;
        const right = x + 3 * dpr + w <= left + width;
        ctx.textAlign = right ? 'left' : 'right';
        ctx.fillText(f.label, right ? x + 3 * dpr : x - 3 * dpr, top + height - (3 + 13 * (labelRow % 3)) * dpr);
        labelRow++;
      }
    }
    ctx.restore();
  }

  /** Mode intervals and fault instants to mark on every chart. */
  setMarkers(modes, faults) {
    this.modes = modes;
    this.faults = faults;
  }

  resize() {
    for (const c of this.charts) {
      const width = Math.max(200, c.host.clientWidth);
      const height = this.height(c.panel);
      if (c.u.width !== width || c.u.height !== height) c.u.setSize({ width, height });
    }
  }

  /** Widest plotting area in CSS px: the number of decimation buckets. */
  buckets() {
    let w = 0;
    for (const c of this.charts) w = Math.max(w, c.u.bbox.width / devicePixelRatio);
    return Math.max(100, Math.ceil(w || 800));
  }

  /**
   * The runs of a comparison besides the primary, [{name, colour}] ([] for a single run): one more
   * series each in the panels that draw every run, and the legend naming them all.
   * @param {string} primary the primary run's name
   */
  setRuns(primary, runs) {
    for (const c of this.charts) {
      if (!c.panel.runs) continue;
      const same = c.runs.length === runs.length && c.runs.every((r, i) => r.name === runs[i].name && r.colour === runs[i].colour);
      if (same && c.primary === primary) continue;
      const first = 1 + c.panel.series.length;
      while (c.u.series.length > first) c.u.delSeries(c.u.series.length - 1);
      const s0 = c.panel.series[0];
      for (const r of runs) {
        c.u.addSeries({
          label: `${r.name} ${s0.label}`,
          scale: 'y',
          stroke: r.colour,
          width: 1.25,
          spanGaps: false,
          points: { show: false },
          value: (_u, v) => (v === null || v === undefined ? '–' : num(v, 5)),
        });
      }
      c.runs = runs.map((r) => ({ ...r }));
      c.primary = primary;
      const item = (name, colour) => {
        const li = document.createElement('li');
        li.dataset.run = name;
        li.style.setProperty('--run-colour', colour);
        li.textContent = name;
        return li;
      };
      c.runLegend.replaceChildren(...(runs.length ? [item(primary, s0.stroke), ...runs.map((r) => item(r.name, r.colour))] : []));
      c.runLegend.hidden = runs.length === 0;
    }
  }

  /**
   * Draws every chart over [t0, t1] from `store` (ColumnStore), and in the panels that draw every
   * run, each of `runs` ([{name, store}], in the order of setRuns) from its own store. Returns the
   * points in view.
   */
  render(t0, t1, store, runs = []) {
    this.t0 = t0;
    this.t1 = t1 > t0 ? t1 : t0 + 1;
    const buckets = this.buckets();
    const v = store.view(this.t0, this.t1, buckets, this.columns);
    const rv = runs.map((r) => r.store.view(this.t0, this.t1, buckets, ['e', 'ev', 'F']));
    for (const c of this.charts) {
      let data = [v.t];
      for (const s of c.panel.series) data.push(scaled(v[s.col], s.k));
      if (c.runs.length && rv.length === c.runs.length) {
        // Each run on its own times (its history may be thinned apart from the primary's):
        // uPlot.join aligns them, leaving undefined (not a gap) where a run has no point.
        const s0 = c.panel.series[0];
        data = uPlot.join([data, ...rv.map((r) => [r.t, scaled(r[s0.col], s0.k)])]);
      } else if (c.runs.length) {
        for (let i = 0; i < c.runs.length; i++) data.push(v.t.map(() => null));
      }
      // Immediate mode: drawn now, not in a microtask, so a frame's cost is measurable.
      c.u.batch(() => c.u.setData(data));
    }
    return v.points;
  }

  /** The headline chart's current data, for tests and the status line. */
  info(id = 'e') {
    const c = this.charts.find((x) => x.panel.id === id);
    const xs = c.u.data[0] || [];
    return { points: xs.length, xmin: this.t0, xmax: this.t1, lastT: xs.length ? xs[xs.length - 1] : null };
  }
}
