// REST calls and commands. Commands go over the WebSocket when it is open (answered by an ack or an
// error with the command's id) and over REST otherwise; both report a refusal as an ApiError with
// the server's {message, field}, so panels can show it next to the offending field.

import { ApiError } from './api_error.js';
import { pageToken } from './session.js';

export { ApiError };

/**
 * The token the page steers with (sent as a bearer token, and on the WebSocket as ?token=): a
 * created session's, kept by this browser (session.js), or `?token=T` in the address (the
 * operator's, hstsim serve --token).
 */
export const token = pageToken(location.search, location.pathname, globalThis.localStorage || null);

export function apiUrl(path) {
  return new URL(path.replace(/^\//, ''), document.baseURI).toString();
}

async function errorOf(res) {
  let message = `${res.status} ${res.statusText}`;
  let field = '';
  try {
    const body = await res.json();
    if (body && body.error) {
      message = body.error.message || message;
      field = body.error.field || '';
    }
  } catch { /* not JSON */ }
  return new ApiError(message, field, res.status);
}

/** fetch() whose transport failures and non-2xx answers both reject with an ApiError. */
async function request(path, init) {
  let res;
  try {
    res = await fetch(apiUrl(path), init);
  } catch (e) {
    throw new ApiError(`cannot reach the server (${e.message})`);
  }
  if (!res.ok) throw await errorOf(res);
  return res;
}

/** GET a JSON resource. */
export async function getJson(path) {
  return (await request(path, { cache: 'no-store' })).json();
}

/** POST or DELETE with a JSON body; resolves with the JSON answer, rejects with ApiError. */
export async function send(method, path, body) {
  const headers = { 'Content-Type': 'application/json' };
  if (token) headers.Authorization = `Bearer ${token}`;
  const init = { method, headers, body: body === undefined ? undefined : JSON.stringify(body) };
  return (await request(path, init)).json();
}

/** GET a binary resource as a Blob (the snapshot PNG). */
export async function getBlob(path) {
  return (await request(path, { cache: 'no-store' })).blob();
}

/** The REST equivalent of each WebSocket command. */
function restOf(op, body) {
  switch (op) {
    case 'control': return ['POST', 'api/control', body];
    case 'speed': return ['POST', 'api/speed', body];
    case 'fault': return ['POST', 'api/faults', body];
    case 'repair': return ['DELETE', `api/faults/${encodeURIComponent(body.fault_id)}`, undefined];
    case 'gains': return ['POST', 'api/gains', body];
    case 'scenario': return ['POST', 'api/scenario', body.scenario ?? body];
    default: throw new ApiError(`unknown command ${op}`);
  }
}

/**
 * Sends commands over `connection` (see connection.js) when it is open, else over REST.
 * Resolves with {ok: true, t, fault_id?, gains?}.
 */
export class Commander {
  constructor(connection) {
    this.connection = connection;
    this.pending = new Map();
    this.next = 1;
    connection.addEventListener('message', (ev) => this.onMessage(ev.detail));
    connection.addEventListener('close', () => {
      for (const { reject } of this.pending.values()) reject(new ApiError('the connection closed before the server answered'));
      this.pending.clear();
    });
  }

  onMessage(msg) {
    if (msg.type !== 'ack' && msg.type !== 'error') return;
    const p = this.pending.get(msg.id);
    if (!p) return;
    this.pending.delete(msg.id);
    clearTimeout(p.timer);
    if (msg.type === 'ack') p.resolve({ ok: true, t: msg.t, fault_id: msg.fault_id, gains: msg.gains });
    else p.reject(new ApiError(msg.error?.message || 'refused', msg.error?.field || ''));
  }

  async command(op, body = {}) {
    if (!this.connection.isOpen()) {
      const [method, path, restBody] = restOf(op, body);
      const r = await send(method, path, restBody);
      return { ok: true, t: r.t, fault_id: r.id, gains: r.gains };
    }
    const id = `c${this.next++}`;
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => {
        if (this.pending.delete(id)) reject(new ApiError('no answer from the server within 10 s'));
      }, 10000);
      this.pending.set(id, { resolve, reject, timer });
      this.connection.sendJson({ ...body, type: 'command', id, op });
    });
  }
}
