// The line strip's geometry, without the DOM (line_strip.js draws it): the profile of GET
// /api/state's "line" (the elevation integrated from the gradients, the ranges of the axes) and
// the round steps of its km axis.

/**
 * What the strip's axes span: the elevation at each section's start and at the line's end (m,
 * the gradient in per mille integrated along the line), the line's extent (m), the speed axis'
 * top (km/h, a multiple of 50 above the highest limit) and the elevation axis with a margin.
 */
export function lineProfile(line) {
  const s = line.sections;
  const z = [0];
  for (let i = 0; i < s.from.length; i++) z.push(z[i] + s.gradient_permille[i] * 1e-3 * (s.to[i] - s.from[i]));
  const zmin = Math.min(...z), zmax = Math.max(...z);
  const margin = Math.max(1, 0.15 * (zmax - zmin));
  return {
    z,
    x0: s.from[0],
    x1: s.to[s.to.length - 1],
    vmax: Math.ceil((Math.max(...s.speed_limit) * 3.6 * 1.15) / 50) * 50,
    zmin,
    zmax,
    zlo: zmin - margin,
    zhi: zmax + margin,
  };
}

/**
 * The km axis' labels over [x0, x1] m on a plot `widthCss` css px wide: about one per 80 px, at a
 * step of 1, 2 or 5 times a power of ten; each at `m` metres with its `label`.
 */
export function kmTicks(x0, x1, widthCss) {
  const km = (x1 - x0) / 1e3;
  const raw = km / Math.max(1, widthCss / 80);
  const p = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((k) => k * p).find((v) => v >= raw);
  const ticks = [];
  for (let k = Math.ceil(x0 / 1e3 / step) * step; k <= x1 / 1e3 + 1e-9; k += step) ticks.push({ m: k * 1e3, label: `${+k.toFixed(6)}` });
  return ticks;
}
