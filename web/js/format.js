// Number formatting for the status line, tables and axes.

/** A compact number: 4 significant digits, exponent form for very large or small magnitudes. */
export function num(v, digits = 4) {
  if (v === null || v === undefined || Number.isNaN(v)) return '–';
  if (!Number.isFinite(v)) return v > 0 ? '∞' : '−∞';
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e6 || a < 1e-3) return v.toExponential(digits - 1).replace('e+', 'e');
  return Number(v.toPrecision(digits)).toString();
}

/** Simulated time in seconds with one decimal. */
export function seconds(v) {
  if (v === null || v === undefined || !Number.isFinite(v)) return '–';
  return `${v.toFixed(1)} s`;
}

/** Parses a number typed by the user ("2e5", "-30", "0.05"); NaN when it is not one. */
export function parseNumber(text) {
  const s = String(text).trim();
  if (s === '') return NaN;
  const v = Number(s);
  return Number.isFinite(v) ? v : NaN;
}

/** A signal (list of terms) as a short formula. */
export function signalText(sig) {
  if (!Array.isArray(sig) || sig.length === 0) return '0';
  return sig.map((term) => {
    if ('const' in term) return num(term.const);
    if (term.sine) return `${num(term.sine.amp)} sin(${num(term.sine.omega)} t${term.sine.phase ? (term.sine.phase < 0 ? ' − ' : ' + ') + num(Math.abs(term.sine.phase)) : ''})`;
    if (term.exp_rise) return `${num(term.exp_rise.amp)} (1 − e^−${num(term.exp_rise.rate)}τ)`;
    return '?';
  }).join(' + ');
}

/** One fault (as GET /api/faults lists it) in words. */
export function faultText(f) {
  let what;
  if (f.kind === 'effectiveness') what = `delivers ${num(f.effectiveness)} of its command`;
  else if (f.kind === 'lock_in_place') what = 'locked in place';
  else {
    const s = signalText(f.force);
    what = s === '0' ? 'total failure' : `outputs ${s} N`;
  }
  if (f.unparam && f.unparam.length) what += ` + δ(t) = ${signalText(f.unparam)} (|δ| ≤ ${num(f.unparam_bound)})`;
  return what;
}
