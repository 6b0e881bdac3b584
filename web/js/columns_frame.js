// The compact /ws encoding (subprotocol hstsim.binary.v1; server/INTERFACES.md "Compact
// encoding"): a binary frame holding a JSON header (the message's fields, "points", "columns")
// and the columns as little-endian float64/float32 arrays, read in place as typed arrays. A
// column "K.CH" is channel CH of run K, and lands in the header's runs[K], so that a message
// has the JSON encoding's shape: {..., runs: [{name, status, t, x, ...}]}.
// The history comes in parts ("part", "parts"), each a piece of one run; HistoryParts joins them
// into one message.

export const BINARY_SUBPROTOCOL = 'hstsim.binary.v1';

const MAGIC = [0x48, 0x53, 0x43, 0x31]; // "HSC1"
const LITTLE = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;
const RUN_COLUMN = /^(\d+)\.(.+)$/;

/**
 * The message in a binary frame: the header's fields, and each column as a Float64Array or
 * Float32Array under its channel's name in its run's object (like the JSON encoding's arrays).
 * Throws on a malformed frame.
 * @param {ArrayBuffer} buf
 */
export function decodeColumnsFrame(buf) {
  const bytes = new Uint8Array(buf);
  if (bytes.length < 8 || MAGIC.some((b, i) => bytes[i] !== b)) throw new Error('not a columns frame');
  const view = new DataView(buf);
  const len = view.getUint32(4, true);
  if (8 + len > bytes.length) throw new Error('columns frame: header beyond the frame');
  const msg = JSON.parse(new TextDecoder().decode(bytes.subarray(8, 8 + len)));
  const n = msg.points;
  let at = 8 + len;
  for (const spec of msg.columns) {
    const [name, type] = spec.split(':');
    const size = type === 'f64' ? 8 : 4;
    if (at + n * size > bytes.length) throw new Error(`columns frame: column ${name} beyond the frame`);
    let col;
    if (LITTLE) {
      col = type === 'f64' ? new Float64Array(buf, at, n) : new Float32Array(buf, at, n);
    } else {
      col = type === 'f64' ? new Float64Array(n) : new Float32Array(n);
      for (let i = 0; i < n; i++) col[i] = type === 'f64' ? view.getFloat64(at + 8 * i, true) : view.getFloat32(at + 4 * i, true);
    }
    const m = RUN_COLUMN.exec(name);
    const run = m && msg.runs?.[Number(m[1])];
    if (!run || typeof run !== 'object') throw new Error(`columns frame: column ${name} of no run`);
    run[m[2]] = col;
    at += n * size;
  }
  return msg;
}

/** Collects the parts of a history; add() returns the whole history once its last part is in. */
export class HistoryParts {
  constructor() { this.parts = []; }

  add(msg) {
    if (msg.part === 0) this.parts = [];
    if (msg.part !== this.parts.length) { this.parts = []; return null; } // a part went missing: wait for the next history
    this.parts.push(msg);
    if (this.parts.length < msg.parts) return null;
    const parts = this.parts;
    this.parts = [];
    const whole = { ...parts[0], runs: parts[0].runs.map((r) => ({ ...r })) };
    for (const k of ['part', 'parts', 'points', 'columns']) delete whole[k];
    whole.runs.forEach((run, k) => {
      const pieces = parts.map((p) => p.runs[k]).filter((r) => ArrayBuffer.isView(r.t));
      for (const ch of Object.keys(pieces[0] || {})) {
        if (!ArrayBuffer.isView(pieces[0][ch])) continue;
        const col = new Float64Array(run.points);
        let at = 0;
        for (const p of pieces) { col.set(p[ch], at); at += p[ch].length; }
        run[ch] = col;
      }
    });
    return whole;
  }
}
