// The timeline: a scrubbing slider with the run's events as clickable marks,
// and the reward curve (one point per iteration, a running mean) under it,
// sharing the slider's time axis.

import { EVENT_COLOURS, EVENT_DEFAULT } from './palette.js';

const MEAN_OF = 10; // iterations in the running mean

export class Timeline {
  constructor(root, run, onSeek) {
    this.run = run;
    this.slider = root.querySelector('#time');
    this.marks = root.querySelector('#marks');
    this.curve = root.querySelector('#reward');
    this.cursor = root.querySelector('#cursor');
    this.slider.max = String(run.duration);
    this.slider.step = 'any';
    this.slider.addEventListener('input', () => onSeek(Number(this.slider.value)));
    this.addMarks(onSeek);
    this.drawCurve();
    window.addEventListener('resize', () => this.drawCurve());
  }

  frac(t) { return Math.min(Math.max(t / this.run.duration, 0), 1); }

  addMarks(onSeek) {
    for (const e of this.run.meta.events) {
      if (e.kind === 'START') continue;
      const b = document.createElement('button');
      b.className = 'mark';
      b.dataset.kind = e.kind;
      b.dataset.t = String(e.t);
      b.style.left = `${100 * this.frac(e.t)}%`;
      b.style.background = EVENT_COLOURS[e.kind] || EVENT_DEFAULT;
      b.title = `${e.t.toFixed(1)} s ${e.kind} ${this.run.moduleName(e.module)}: ${e.detail}`;
      b.addEventListener('click', () => onSeek(e.t));
      this.marks.appendChild(b);
    }
  }

  drawCurve() {
    const c = this.curve;
    const dpr = window.devicePixelRatio || 1;
    c.width = Math.max(1, Math.round(c.clientWidth * dpr));
    c.height = Math.max(1, Math.round(c.clientHeight * dpr));
    const g = c.getContext('2d');
    const { reward_t: t, reward: r } = this.run.a;
    g.clearRect(0, 0, c.width, c.height);
    if (!r.length) return;
    let lo = 0; let hi = 0;
    for (const v of r) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    const pad = 4 * dpr;
    const y = (v) => c.height - pad - (v - lo) / (hi - lo || 1) * (c.height - 2 * pad);
    const x = (s) => this.frac(s) * c.width;
    g.strokeStyle = '#aab2bd'; g.beginPath(); g.moveTo(0, y(0)); g.lineTo(c.width, y(0)); g.stroke();
    g.fillStyle = 'rgba(78,121,167,0.6)';
    for (let i = 0; i < r.length; i++) g.fillRect(x(t[i]) - 1.5 * dpr, y(r[i]) - 1.5 * dpr, 3 * dpr, 3 * dpr);
    g.strokeStyle = '#1f4e79'; g.lineWidth = 1.5 * dpr; g.beginPath();
    let sum = 0;
    for (let i = 0; i < r.length; i++) {
      sum += r[i] - (i >= MEAN_OF ? r[i - MEAN_OF] : 0);
      const m = sum / Math.min(i + 1, MEAN_OF);
      if (i) g.lineTo(x(t[i]), y(m)); else g.moveTo(x(t[i]), y(m));
    }
    g.stroke();
    g.fillStyle = '#333'; g.font = `${11 * dpr}px sans-serif`;
    g.fillText(`reward ${(100 * hi).toFixed(2)} cm/s`, 4 * dpr, 12 * dpr);
    g.fillText(`${(100 * lo).toFixed(2)}`, 4 * dpr, c.height - 3 * dpr);
  }

  setTime(t) {
    this.slider.value = String(t);
    this.cursor.style.left = `${100 * this.frac(t)}%`;
  }
}
