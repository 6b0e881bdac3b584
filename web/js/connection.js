// The /ws link: connects, reconnects with backoff when the server goes away, and tells the page
// what it receives. Every (re)connection starts with the server's hello (the full state) and
// history (the last 10 minutes), so a reconnect re-fetches the history by itself.
//
// The page asks for the compact encoding (columns_frame.js): the batches and the history arrive
// as binary typed columns, the history in parts behind the first live batches; a message is
// handed on in the same shape as the JSON encoding's, the history once all its parts are in.
//
// Events (CustomEvent, detail in brackets): 'state' {state, attempt, delay?}, 'message' {msg},
// 'close'.

import { token } from './api.js';
import { BINARY_SUBPROTOCOL, HistoryParts, decodeColumnsFrame } from './columns_frame.js';
import { BatchGaps, retryDelay } from './link_state.js';

export class Connection extends EventTarget {
  constructor(path = 'ws') {
    super();
    const url = new URL(path, document.baseURI);
    url.protocol = url.protocol === 'https:' ? 'wss:' : 'ws:';
    if (token) url.searchParams.set('token', token);
    this.url = url.toString();
    this.ws = null;
    this.state = 'connecting';
    this.attempt = 0;
    this.timer = 0;
    this.gaps = new BatchGaps();
    this.stopped = false;
    this.received = { text: 0, binary: 0, bytes: 0, textSamples: 0 }; // frames and bytes since the page loaded
    this.historyParts = new HistoryParts();
  }

  /** Batches lost to gaps in seq since the page loaded. */
  get missed() { return this.gaps.missed; }
  /** Whether the last batch was of a running simulation. */
  get lastRunning() { return this.gaps.lastRunning; }

  isOpen() { return this.ws !== null && this.ws.readyState === WebSocket.OPEN && this.state === 'open'; }

  setState(state, extra = {}) {
    this.state = state;
    this.dispatchEvent(new CustomEvent('state', { detail: { state, attempt: this.attempt, ...extra } }));
  }

  start() {
    this.stopped = false;
    this.open();
  }

  stop() {
    this.stopped = true;
    clearTimeout(this.timer);
    if (this.ws) this.ws.close();
  }

  open() {
    clearTimeout(this.timer);
    this.setState(this.attempt ? 'reconnecting' : 'connecting');
    let ws;
    try {
      ws = new WebSocket(this.url, [BINARY_SUBPROTOCOL]);
      ws.binaryType = 'arraybuffer';
    } catch {
      this.retry();
      return;
    }
    this.ws = ws;
    ws.onopen = () => this.opened();
    ws.onmessage = (ev) => {
      const msg = this.decode(ev.data);
      if (!msg) return;
      this.gaps.take(msg);
      this.dispatchEvent(new CustomEvent('message', { detail: msg }));
    };
    ws.onclose = () => this.closed(ws);
    ws.onerror = () => { /* onclose follows and schedules the retry */ };
  }

  opened() {
    this.attempt = 0;
    this.gaps.connected();
    this.historyParts = new HistoryParts();
    this.setState('open');
  }

  /** A frame as a message, counted; null for one that is not (yet) a whole message. */
  decode(data) {
    try {
      if (typeof data === 'string') {
        this.received.text++;
        this.received.bytes += data.length;
        const msg = JSON.parse(data);
        if (msg.type === 'samples') this.received.textSamples++;
        return msg;
      }
      this.received.binary++;
      this.received.bytes += data.byteLength;
      const msg = decodeColumnsFrame(data);
      return msg.type === 'history' ? this.historyParts.add(msg) : msg;
    } catch {
      return null;
    }
  }

  closed(ws) {
    if (this.ws !== ws) return;
    this.ws = null;
    this.dispatchEvent(new CustomEvent('close'));
    if (!this.stopped) this.retry();
    else this.setState('closed');
  }

  retry() {
    this.attempt++;
    const delay = retryDelay(this.attempt);
    this.setState('waiting', { delay });
    this.timer = setTimeout(() => this.open(), delay);
  }

  sendJson(obj) {
    if (!this.isOpen()) return false;
    this.ws.send(JSON.stringify(obj));
    return true;
  }
}
