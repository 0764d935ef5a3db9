// The converted run (run.json + data.bin, made by viewer/convert_log.py) and
// the lookups the page needs at a time t: pose frames, learner state, module
// status, reward.

const ARRAY_TYPES = {
  float32: Float32Array, float64: Float64Array, int32: Int32Array, int16: Int16Array,
};
const FORMAT = 1;

async function fetchOk(url, how) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: HTTP ${r.status} (fix: convert the log again, make view LOG=...)`);
  return how(r);
}

export async function loadRun(base = '.') {
  const meta = await fetchOk(`${base}/run.json`, (r) => r.json());
  if (meta.format !== FORMAT) {
    throw new Error(`run.json has format ${meta.format}, this page reads ${FORMAT} (fix: make view LOG=... again)`);
  }
  const buf = await fetchOk(`${base}/data.bin`, (r) => r.arrayBuffer());
  if (buf.byteLength !== meta.data_bytes) {
    throw new Error(`data.bin has ${buf.byteLength} bytes, run.json expects ${meta.data_bytes} (fix: convert again)`);
  }
  const arrays = {};
  for (const [name, s] of Object.entries(meta.sections)) {
    const n = s.shape.reduce((a, b) => a * b, 1);
    arrays[name] = new ARRAY_TYPES[s.dtype](buf, s.offset, n);
  }
  return new Run(meta, arrays);
}

// Index of the last element of sorted a[lo, hi) that is <= x, or lo - 1.
function lastAtOrBefore(a, x, lo, hi) {
  let l = lo; let h = hi;
  while (l < h) {
    const mid = (l + h) >> 1;
    if (a[mid] <= x) l = mid + 1; else h = mid;
  }
  return l - 1;
}

export class Run {
  constructor(meta, arrays) {
    this.meta = meta;
    this.a = arrays;
    this.duration = meta.duration_s;
    this.modules = meta.modules;
    this.partBase = [];
    this.jointBase = [];
    let p = 0; let j = 0;
    for (const m of meta.modules) {
      this.partBase.push(p); this.jointBase.push(j);
      p += m.parts; j += m.joints;
    }
    this.nParts = p;
    this.nJoints = j;
    this.cuts = new Set(meta.frames.cuts);
    this.nChoice = meta.sections.learner_choice.shape[1] || 0;
    this.nQ = meta.sections.learner_q.shape[1] || 0;
  }

  // The two frames around t and the blend weight (none across a cut).
  frameAt(t) {
    const f = this.meta.frames;
    const x = Math.min(Math.max((t - f.t0) * f.rate, 0), f.frames - 1);
    const i0 = Math.floor(x);
    const i1 = Math.min(i0 + 1, f.frames - 1);
    const w = this.cuts.has(i1) ? 0 : x - i0;
    return { i0, i1, w };
  }

  // Record index of module m's learner state in force at t, or -1.
  learnerAt(m, t) {
    const { first, count } = this.meta.learner_index[m];
    const k = lastAtOrBefore(this.a.learner_t, t + 1e-9, first, first + count);
    return k >= first ? k : -1;
  }

  choices(k) { return this.a.learner_choice.subarray(k * this.nChoice, (k + 1) * this.nChoice); }

  q(k) { return this.a.learner_q.subarray(k * this.nQ, (k + 1) * this.nQ); }

  // 'live', 'fault' or 'failed', with the time it started.
  statusAt(m, t) {
    let s = { status: 'live', since: 0 };
    for (const c of this.meta.status_changes) {
      if (c.t > t + 1e-9) break;
      if (c.module === m) s = { status: c.status, since: c.t };
    }
    return s;
  }

  // Index of the last reward broadcast at or before t, or -1.
  rewardAt(t) { return lastAtOrBefore(this.a.reward_t, t + 1e-9, 0, this.a.reward_t.length); }

  // The latest event at or before t within `window` seconds, or null.
  recentEvent(t, window) {
    let best = null;
    for (const e of this.meta.events) {
      if (e.t > t + 1e-9) break;
      if (e.kind !== 'START' && t - e.t <= window) best = e;
    }
    return best;
  }

  moduleName(m) { return m >= 0 && m < this.modules.length ? this.modules[m].name : 'robot'; }
}
