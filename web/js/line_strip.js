// The line under the train (a line scenario only): GET /api/state's "line" (SI units: the
// sections as columns, the stations) drawn along its own km axis under the distance plot, as
// the snapshot's strip draws it: tunnels shaded, the elevation (the gradient integrated along
// the line), the speed limit as steps, the stations, and the train's head where the newest
// sample has it.

import { kmTicks, lineProfile } from './line_geometry.js';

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
      Object.assign(this, lineProfile(this.line));
      this.caption.textContent = `Line ${this.line.name || ''}: speed limit (0–${this.vmax} km/h), elevation ` +
        `(${Math.round(this.zmin)} to +${Math.round(this.zmax)} m), tunnels shaded, train in red`;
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
    const ctx = this.canvas.getContext('2d');
    const box = this.clear(ctx, dpr);
    this.drawTunnels(ctx, box);
    this.drawStations(ctx, box, dpr);
    this.drawElevation(ctx, box, dpr);
    this.drawLimit(ctx, box);
    this.drawAxes(ctx, box, dpr);
    this.drawTrain(ctx, box, dpr);
  }

  /** Sizes the canvas to its box in device px and clears it; the plotting band's rows and width. */
  clear(ctx, dpr) {
    const w = Math.max(100, Math.round(this.canvas.clientWidth * dpr)), h = Math.round(HEIGHT * dpr);
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
    }
    ctx.clearRect(0, 0, w, h);
    return { w, top: PAD.top * dpr, bottom: h - PAD.bottom * dpr };
  }

  drawTunnels(ctx, { top, bottom }) {
    const s = this.line.sections;
    ctx.fillStyle = TUNNEL;
    for (let i = 0; i < s.from.length; i++) {
      if (s.tunnel[i]) ctx.fillRect(Math.floor(this.pxOf(s.from[i])), top, Math.ceil(this.pxOf(s.to[i]) - this.pxOf(s.from[i])), bottom - top);
    }
  }

  drawStations(ctx, { w, top, bottom }, dpr) {
    ctx.fillStyle = STATION;
    ctx.font = `${Math.round(10 * dpr)}px system-ui, sans-serif`;
    ctx.textBaseline = 'bottom';
    for (const st of this.line.stations) {
      const x = Math.floor(this.pxOf(st.position));
      ctx.fillRect(x, top, Math.max(1, Math.round(dpr)), bottom - top);
      ctx.fillText(st.name, Math.min(x + 3 * dpr, w - ctx.measureText(st.name).width - 2), bottom - 2 * dpr);
    }
  }

  drawElevation(ctx, { top, bottom }, dpr) {
    const s = this.line.sections;
    const yOfZ = (z) => bottom - ((z - this.zlo) / (this.zhi - this.zlo)) * (bottom - top);
    ctx.lineWidth = 1.5 * dpr;
    ctx.strokeStyle = ELEVATION;
    ctx.beginPath();
    for (let i = 0; i <= s.from.length; i++) {
      const x = i < s.from.length ? s.from[i] : this.x1;
      const px = this.pxOf(x), py = yOfZ(this.z[i]);
      if (i === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
    }
    ctx.stroke();
  }

  /** The speed limit as steps (the line width the elevation's). */
  drawLimit(ctx, { top, bottom }) {
    const s = this.line.sections;
    const yOfV = (v) => bottom - ((v * 3.6) / this.vmax) * (bottom - top);
    ctx.strokeStyle = LIMIT;
    ctx.beginPath();
    for (let i = 0; i < s.from.length; i++) {
      const y = yOfV(s.speed_limit[i]);
      if (i === 0) ctx.moveTo(this.pxOf(s.from[i]), y); else ctx.lineTo(this.pxOf(s.from[i]), y);
      ctx.lineTo(this.pxOf(s.to[i]), y);
    }
    ctx.stroke();
  }

  /** The plotting band's frame and the km axis under it. */
  drawAxes(ctx, { w, top, bottom }, dpr) {
    ctx.strokeStyle = '#444';
    ctx.lineWidth = Math.max(1, Math.round(dpr));
    ctx.strokeRect(PAD.left * dpr, top, w - (PAD.left + PAD.right) * dpr, bottom - top);
    ctx.fillStyle = '#444';
    ctx.textBaseline = 'top';
    for (const { m, label } of kmTicks(this.x0, this.x1, w / dpr - PAD.left - PAD.right)) {
      ctx.fillText(label, this.pxOf(m) - ctx.measureText(label).width / 2, bottom + 3 * dpr);
    }
  }

  drawTrain(ctx, { top, bottom }, dpr) {
    if (!Number.isFinite(this.trainX)) return;
    const x = this.pxOf(Math.min(Math.max(this.trainX, this.x0), this.x1));
    ctx.fillStyle = TRAIN;
    ctx.fillRect(Math.round(x - 1.5 * dpr), top, Math.max(2, Math.round(3 * dpr)), bottom - top);
  }
}
