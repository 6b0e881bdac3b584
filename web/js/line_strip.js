// The line under the train (a line scenario only): GET /api/state's "line" (SI units: the
// sections as columns, the stations) drawn along its own km axis under the distance plot, as
// the snapshot's strip draws it: tunnels shaded, the elevation (the gradient integrated along
// the line), the speed limit as steps, the stations, and the train's head where the newest
// sample has it.

const TUNNEL = '#cdc8be';
const ELEVATION = '#6e5028';
const LIMIT = '#1f77b4';
const STATION = '#555';
const TRAIN = '#d62728';
const HEIGHT = 96; // css px
const PAD = { left: 56, right: 12, top: 6, bottom: 18 };

export class LineStrip {
  /** @param {HTMLElement} after the card the strip follows */
  constructor(after) {
    this.card = document.createElement('figure');
    this.card.className = 'line-card'; // not a chart: the charts are .plot-card
    this.card.id = 'line-strip';
    this.caption = document.createElement('figcaption');
    this.canvas = document.createElement('canvas');
    this.canvas.style.width = '100%';
    this.canvas.style.height = `${HEIGHT}px`;
    this.card.append(this.caption, this.canvas);
    this.card.hidden = true;
    after.after(this.card);
    this.line = null;
    this.trainX = NaN; // m
    new ResizeObserver(() => this.draw()).observe(this.card);
  }

  /** The line of the loaded scenario, or null (the strip hides). */
  setLine(line) {
    this.line = line || null;
    this.card.hidden = !this.line;
    if (this.line) {
      const s = this.line.sections;
      this.z = [0];
      for (let i = 0; i < s.from.length; i++) this.z.push(this.z[i] + s.gradient_permille[i] * 1e-3 * (s.to[i] - s.from[i]));
      this.x0 = s.from[0];
      this.x1 = s.to[s.to.length - 1];
      this.vmax = Math.ceil((Math.max(...s.speed_limit) * 3.6 * 1.15) / 50) * 50;
      const zlo = Math.min(...this.z), zhi = Math.max(...this.z);
      const m = Math.max(1, 0.15 * (zhi - zlo));
      this.zlo = zlo - m;
      this.zhi = zhi + m;
      this.caption.textContent = `Line ${this.line.name || ''}: speed limit (0–${this.vmax} km/h), elevation ` +
        `(${Math.round(zlo)} to +${Math.round(zhi)} m), tunnels shaded, train in red`;
    }
    this.draw();
  }

  /** The train's head, m along the line. */
  setTrain(x) {
    if (x === this.trainX || (Number.isNaN(x) && Number.isNaN(this.trainX))) return;
    this.trainX = x;
    this.draw();
  }

  /** Canvas pixel (device px) of a position along the line, m. */
  pxOf(x) {
    const w = this.canvas.width, dpr = devicePixelRatio;
    return PAD.left * dpr + ((x - this.x0) / (this.x1 - this.x0)) * (w - (PAD.left + PAD.right) * dpr);
  }

  draw() {
    if (!this.line || this.card.hidden) return;
    const dpr = devicePixelRatio;
    const w = Math.max(100, Math.round(this.canvas.clientWidth * dpr)), h = Math.round(HEIGHT * dpr);
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
    }
    const ctx = this.canvas.getContext('2d');
    ctx.clearRect(0, 0, w, h);
    const top = PAD.top * dpr, bottom = h - PAD.bottom * dpr;
    const yOfZ = (z) => bottom - ((z - this.zlo) / (this.zhi - this.zlo)) * (bottom - top);
    const yOfV = (v) => bottom - ((v * 3.6) / this.vmax) * (bottom - top);
    const s = this.line.sections;
    ctx.fillStyle = TUNNEL;
    for (let i = 0; i < s.from.length; i++) {
      if (s.tunnel[i]) ctx.fillRect(Math.floor(this.pxOf(s.from[i])), top, Math.ceil(this.pxOf(s.to[i]) - this.pxOf(s.from[i])), bottom - top);
    }
    ctx.fillStyle = STATION;
    ctx.font = `${Math.round(10 * dpr)}px system-ui, sans-serif`;
    ctx.textBaseline = 'bottom';
    for (const st of this.line.stations) {
      const x = Math.floor(this.pxOf(st.position));
      ctx.fillRect(x, top, Math.max(1, Math.round(dpr)), bottom - top);
      ctx.fillText(st.name, Math.min(x + 3 * dpr, w - ctx.measureText(st.name).width - 2), bottom - 2 * dpr);
    }
    ctx.lineWidth = 1.5 * dpr;
    ctx.strokeStyle = ELEVATION;
    ctx.beginPath();
    for (let i = 0; i <= s.from.length; i++) {
      const x = i < s.from.length ? s.from[i] : this.x1;
      const px = this.pxOf(x), py = yOfZ(this.z[i]);
      if (i === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
    }
    ctx.stroke();
    ctx.strokeStyle = LIMIT;
    ctx.beginPath();
    for (let i = 0; i < s.from.length; i++) {
      const y = yOfV(s.speed_limit[i]);
      if (i === 0) ctx.moveTo(this.pxOf(s.from[i]), y); else ctx.lineTo(this.pxOf(s.from[i]), y);
      ctx.lineTo(this.pxOf(s.to[i]), y);
    }
    ctx.stroke();
    ctx.strokeStyle = '#444';
    ctx.lineWidth = Math.max(1, Math.round(dpr));
    ctx.strokeRect(PAD.left * dpr, top, w - (PAD.left + PAD.right) * dpr, bottom - top);
    // The km axis: about one label per 80 css px, at a round step.
    ctx.fillStyle = '#444';
    ctx.textBaseline = 'top';
    const km = (this.x1 - this.x0) / 1e3;
    const raw = km / Math.max(1, (w / dpr - PAD.left - PAD.right) / 80);
    const p = 10 ** Math.floor(Math.log10(raw));
    const step = [1, 2, 5, 10].map((k) => k * p).find((v) => v >= raw);
    for (let k = Math.ceil(this.x0 / 1e3 / step) * step; k <= this.x1 / 1e3 + 1e-9; k += step) {
      const label = `${+k.toFixed(6)}`;
      ctx.fillText(label, this.pxOf(k * 1e3) - ctx.measureText(label).width / 2, bottom + 3 * dpr);
    }
    if (Number.isFinite(this.trainX)) {
      const x = this.pxOf(Math.min(Math.max(this.trainX, this.x0), this.x1));
      ctx.fillStyle = TRAIN;
      ctx.fillRect(Math.round(x - 1.5 * dpr), top, Math.max(2, Math.round(3 * dpr)), bottom - top);
    }
  }
}
