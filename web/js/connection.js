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
    this.lastSeq = 0; // samples batch sequence
    this.missed = 0;  // batches lost to gaps in seq since the page loaded
    this.lastRunning = false;
    this.stopped = false;
    this.received = { text: 0, binary: 0, bytes: 0, textSamples: 0 }; // frames and bytes since the page loaded
    this.historyParts = new HistoryParts();
  }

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
    ws.onopen = () => {
      this.attempt = 0;
      this.lastSeq = 0; // a new session numbers its batches afresh
      this.lastRunning = false;
      this.historyParts = new HistoryParts();
      this.setState('open');
    };
    ws.onmessage = (ev) => {
      let msg;
      try {
        if (typeof ev.data === 'string') {
          this.received.text++;
          this.received.bytes += ev.data.length;
          msg = JSON.parse(ev.data);
          if (msg.type === 'samples') this.received.textSamples++;
        } else {
          this.received.binary++;
          this.received.bytes += ev.data.byteLength;
          msg = decodeColumnsFrame(ev.data);
          if (msg.type === 'history') {
            msg = this.historyParts.add(msg);
            if (!msg) return;
          }
        }
      } catch {
        return;
      }
      if (msg.type === 'samples' && typeof msg.seq === 'number') {
        // The server numbers every batch it takes, also the empty ones it does not send while
        // paused: only a gap between two batches of a running simulation is a loss.
        const running = !!(msg.state && msg.state.running && msg.state.status === 'ok');
        if (this.lastSeq && msg.seq > this.lastSeq + 1 && running && this.lastRunning) this.missed += msg.seq - this.lastSeq - 1;
        this.lastSeq = msg.seq;
        this.lastRunning = running;
      }
      this.dispatchEvent(new CustomEvent('message', { detail: msg }));
    };
    ws.onclose = () => {
      if (this.ws !== ws) return;
      this.ws = null;
      this.dispatchEvent(new CustomEvent('close'));
      if (!this.stopped) this.retry();
      else this.setState('closed');
    };
    ws.onerror = () => { /* onclose follows and schedules the retry */ };
  }

  retry() {
    this.attempt++;
    // 0.5, 1, 2, 4, 5, 5 ... s, with a little jitter so many tabs do not stampede a restart.
    const delay = Math.min(5000, 500 * 2 ** (this.attempt - 1)) * (0.9 + 0.2 * Math.random());
    this.setState('waiting', { delay });
    this.timer = setTimeout(() => this.open(), delay);
  }

  sendJson(obj) {
    if (!this.isOpen()) return false;
    this.ws.send(JSON.stringify(obj));
    return true;
  }
}
