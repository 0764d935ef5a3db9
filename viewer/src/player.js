// The playback clock (play, pause, speed) and the frame-time record that
// says whether playback is smooth.

const KEEP = 2000; // frames of timing kept

export class Player {
  constructor(duration) {
    this.duration = duration;
    this.t = 0;
    this.speed = 1;
    this.playing = false;
    this.last = null;
    this.pending = null;
    this.intervals = new Float64Array(KEEP);
    this.work = new Float64Array(KEEP);
    this.n = 0;
  }

  play() {
    if (this.t >= this.duration) this.t = 0;
    this.playing = true;
    this.last = null;
  }

  pause() { this.playing = false; }

  seek(t) { this.t = Math.min(Math.max(t, 0), this.duration); }

  // Advance to the animation frame at `now` (ms); returns the new time.
  tick(now) {
    if (this.playing && this.last !== null) {
      this.t += ((now - this.last) / 1000) * this.speed;
      if (this.t >= this.duration) { this.t = this.duration; this.playing = false; }
    }
    this.pending = this.playing && this.last !== null ? now - this.last : null;
    this.last = now;
    return this.t;
  }

  // The work of the frame just ticked (ms), kept with its interval while playing.
  recordWork(ms) {
    if (this.pending === null) return;
    this.intervals[this.n % KEEP] = this.pending;
    this.work[this.n % KEEP] = ms;
    this.n++;
  }

  resetStats() { this.n = 0; }

  // Mean, median, 95th percentile and maximum of the frames played so far
  // (ms): the interval between animation frames and the work in each.
  stats() {
    const n = Math.min(this.n, KEEP);
    const summary = (a) => {
      const v = Array.from(a.subarray(0, n)).sort((x, y) => x - y);
      const pick = (p) => v[Math.min(v.length - 1, Math.floor(p * v.length))];
      return { mean: v.reduce((s, x) => s + x, 0) / (v.length || 1), p50: pick(0.5), p95: pick(0.95), max: v[v.length - 1] };
    };
    return { frames: n, interval_ms: summary(this.intervals), work_ms: summary(this.work) };
  }
}
