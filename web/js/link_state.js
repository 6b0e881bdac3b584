// The /ws link's rules without the DOM (connection.js applies them): which batches were lost
// between the ones that arrived, and how long to wait before connecting again.

/**
 * The batches lost to gaps in their sequence numbers since the page loaded. The server numbers
 * every batch it takes, also the empty ones it does not send while paused: only a gap between two
 * batches of a running simulation is a loss. A new connection numbers its batches afresh.
 */
export class BatchGaps {
  constructor() {
    this.missed = 0;
    this.connected();
  }

  /** A new connection: its first batch follows no earlier one. */
  connected() {
    this.lastSeq = 0;
    this.lastRunning = false;
  }

  /** A message received; only a samples batch with a sequence number counts. */
  take(msg) {
    if (msg.type !== 'samples' || typeof msg.seq !== 'number') return;
    const running = !!(msg.state && msg.state.running && msg.state.status === 'ok');
    if (this.lastSeq && msg.seq > this.lastSeq + 1 && running && this.lastRunning) this.missed += msg.seq - this.lastSeq - 1;
    this.lastSeq = msg.seq;
    this.lastRunning = running;
  }
}

/**
 * The wait before connection attempt `attempt` (1, 2, ...), ms: 0.5, 1, 2, 4, 5, 5 ... s, with a
 * little jitter (`random()` in [0, 1)) so that many tabs do not stampede a restarted server.
 */
export function retryDelay(attempt, random = Math.random) {
  return Math.min(5000, 500 * 2 ** (attempt - 1)) * (0.9 + 0.2 * random());
}
