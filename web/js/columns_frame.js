// The compact /ws encoding (subprotocol hstsim.binary.v1; server/INTERFACES.md "Compact
// encoding"): a binary frame holding a JSON header (the message's fields, "points", "columns")
// and the columns as little-endian float64/float32 arrays, read in place as typed arrays.
// The history comes in parts ("part", "parts"); HistoryParts joins them into one message.

export const BINARY_SUBPROTOCOL = 'hstsim.binary.v1';

const MAGIC = [0x48, 0x53, 0x43, 0x31]; // "HSC1"
const LITTLE = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

/**
 * The message in a binary frame: the header's fields, and each column as a Float64Array or
 * Float32Array under its name (like the JSON encoding's arrays). Throws on a malformed frame.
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
    msg[name] = col;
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
    const whole = { ...parts[0], points: 0 };
    delete whole.part;
    delete whole.parts;
    for (const p of parts) whole.points += p.points;
    for (const spec of parts[0].columns) {
      const name = spec.split(':')[0];
      const col = new Float64Array(whole.points);
      let at = 0;
      for (const p of parts) { col.set(p[name], at); at += p.points; }
      whole[name] = col;
    }
    return whole;
  }
}
