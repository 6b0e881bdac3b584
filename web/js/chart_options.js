// A chart's uPlot options from its panel (plots.js PANELS), without the DOM and without uPlot
// itself (its stepped path builder is handed in), so that they are tested under Node: the series
// and their legend values, the axes and their tick labels, the scales, and the time range a drag
// selects.

import { num } from './format.js';

export const TEAL = '#00838f';

/**
 * Tick labels with as many decimals as the tick spacing needs (so 79.99, 80, 80.01 stay apart),
 * in exponent form for very large or very small magnitudes.
 */
export function axisValues(_u, vals, _axis, _space, incr) {
  const finite = vals.filter((v) => v !== null && Number.isFinite(v));
  const mag = finite.reduce((m, v) => Math.max(m, Math.abs(v)), 0);
  const step = incr > 0 ? incr : (finite.length > 1 ? Math.abs(finite[1] - finite[0]) : 1);
  let stepExp = Math.floor(Math.log10(step || 1));
  const mant = step / 10 ** stepExp; // 1, 2, 2.5, 5: 2.5 needs one more decimal
  if (Math.abs(mant - Math.round(mant)) > 1e-6) stepExp -= 1;
  if (mag >= 1e6 || (mag > 0 && mag < 1e-3)) {
    const magExp = Math.floor(Math.log10(mag));
    const digits = Math.min(6, Math.max(0, magExp - stepExp));
    return vals.map((v) => (v === null ? '' : v === 0 ? '0' : v.toExponential(digits).replace('e+', 'e')));
  }
  const decimals = Math.min(8, Math.max(0, -stepExp));
  return vals.map((v) => (v === null ? '' : v.toFixed(decimals)));
}

/**
 * The time series then one per channel of the panel; `stepped()`: uPlot's stepped path builder
 * (uPlot.paths.stepped({ align: 1 })) for the channels drawn as steps.
 */
export function chartSeries(panel, stepped) {
  const series = [{ label: 't [s]', value: (_u, v) => (v === null ? '–' : v.toFixed(2)) }];
  for (const s of panel.series) {
    series.push({
      label: s.label,
      scale: s.scale || 'y',
      stroke: s.stroke,
      width: s.width || 1.25,
      dash: s.dash,
      spanGaps: false,
      points: { show: (u) => u.data[0].length < 4, size: 6 }, // a lone sample shows as a dot
      paths: s.stepped ? stepped() : undefined,
      value: (_u, v) => (v === null ? '–' : num(v, 5)),
    });
  }
  return series;
}

/** The time axis, the panel's unit on the left and its right axis if it has one. */
export function chartAxes(panel) {
  const axes = [
    { stroke: '#444', grid: { stroke: '#eee' }, ticks: { stroke: '#ddd' }, values: axisValues },
    { stroke: '#444', grid: { stroke: '#eee' }, ticks: { stroke: '#ddd' }, size: 56, space: 22, label: panel.unit, labelSize: 14, values: axisValues },
  ];
  if (panel.rightAxis) {
    axes.push({ scale: panel.rightAxis.scale, side: 1, size: 56, space: 22, grid: { show: false }, stroke: TEAL,
      label: `ν₀ ${panel.rightAxis.unit}`, labelSize: 14, values: axisValues });
  }
  return axes;
}

/** Time on x over `range()` (the board's [t0, t1], shared by every chart), the values' scales auto. */
export function chartScales(panel, range) {
  const scales = {
    x: { time: false, range },
    y: { auto: true },
  };
  if (panel.rightAxis) scales[panel.rightAxis.scale] = { auto: true };
  return scales;
}

/**
 * What a drag over the plot selected (`select`: uPlot's, in css px; `toTime`: its posToVal on x):
 * null for a click or a drag of 3 px or less (nothing to clear), else its times { t0, t1 }, a
 * range to zoom to when t1 > t0.
 */
export function dragSelection(select, toTime) {
  if (!(select.width > 3)) return null;
  return { t0: toTime(select.left), t1: toTime(select.left + select.width) };
}
