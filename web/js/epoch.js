// Which load of the session a message is of (server/INTERFACES.md "Epochs"): every load
// publishes a new, larger epoch, and every state, batch and history answer carries the one it is
// of. The page shows one load at a time; what belongs to an older one (a batch still in flight
// when the next load was published, a history answer that took longer than the load) is
// dropped, and the first message of a newer one says the history must be read again.

export class EpochGate {
  constructor() { this.epoch = 0; } // 0: no load shown yet

  /** A new connection's hello: the load it shows is the one to follow, whatever came before. */
  reset(epoch) { this.epoch = Number.isFinite(epoch) ? epoch : 0; }

  /**
   * What a message of load `epoch` is to the page: 'old' (drop it), 'current', or 'new' (the page
   * follows it from now on, and reads that load's history).
   */
  see(epoch) {
    if (!Number.isFinite(epoch) || epoch === this.epoch) return 'current';
    if (epoch < this.epoch) return 'old';
    this.epoch = epoch;
    return 'new';
  }
}
