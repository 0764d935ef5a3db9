// What one module is doing at time t: its status, learner state, the gait
// table row in force, and the option each part shows (action, set-point, or
// a CPG module's last hill-climbing decision).

import { PART_ACTUATOR } from './palette.js';

export function moduleState(run, m, t) {
  const mod = run.modules[m];
  const layout = run.meta.controller;
  const { status, since } = run.statusAt(m, t);
  const k = run.learnerAt(m, t);
  const st = { module: m, name: mod.name, type: mod.type, status, since, record: k };
  if (k < 0) return { ...st, iteration: null, row: null, partOption: new Array(mod.parts).fill(-1) };
  const choice = run.choices(k);
  const start = run.a.learner_t[k];
  const rows = Math.max(1, layout.rows);
  const phase = Math.min(Math.max((t - start) / run.meta.period_s, 0), 0.999999);
  const row = layout.kind === 'gait_table' ? Math.floor(phase * rows) : 0;
  const actuatorOf = PART_ACTUATOR[mod.parts] || new Array(mod.parts).fill(0);
  const partOption = actuatorOf.map((a) => {
    if (a === null) return null;
    return layout.kind === 'gait_table' ? choice[row * mod.joints + a] : choice[0];
  });
  return { ...st, iteration: run.a.learner_iteration[k], since_learned: start, row, partOption };
}
