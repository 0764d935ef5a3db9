// The picked module's card: id, name, type, status, iteration, its current
// action or gait-table entries and their Q values (chosen option marked), or
// its CPG oscillators.

import { STATUS_COLOURS, optionColour } from './palette.js';

const cms = (v) => (Number.isFinite(v) ? (100 * v).toFixed(2) : '-');

function esc(s) {
  return String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]));
}

function swatch(layout, option) {
  return `<span class="sw" style="background:${optionColour(layout, option)}"></span>`;
}

function actionRows(run, st) {
  const layout = run.meta.controller;
  const choice = run.choices(st.record)[0];
  const q = run.q(st.record);
  const rows = layout.options.map((name, a) => `<tr class="${a === choice ? 'chosen' : ''}">`
    + `<td>${swatch(layout, a)}${esc(name)}</td><td>${cms(q[a])}</td></tr>`).join('');
  return `<p>action: <b class="action">${esc(layout.options[choice] ?? choice)}</b></p>`
    + `<table><tr><th>action</th><th>Q (cm/s)</th></tr>${rows}</table>`;
}

function tableRows(run, st, joints) {
  const layout = run.meta.controller;
  const S = layout.options.length;
  const choice = run.choices(st.record);
  const q = run.q(st.record);
  let html = '<table><tr><th>row</th><th>actuator</th><th>entry</th>'
    + `${layout.options.map((_, s) => `<th>Q s${s + 1}</th>`).join('')}</tr>`;
  for (let r = 0; r < layout.rows; r++) {
    for (let k = 0; k < joints; k++) {
      const e = r * joints + k;
      const c = choice[e];
      html += `<tr class="${r === st.row ? 'current' : ''}"><td>${r + 1}</td><td>${k + 1}</td>`
        + `<td>${swatch(layout, c)}s${c + 1}</td>`;
      for (let s = 0; s < S; s++) html += `<td class="${s === c ? 'chosen' : ''}">${cms(q[e * S + s])}</td>`;
      html += '</tr>';
    }
  }
  return `<p>gait table, row ${st.row + 1} of ${layout.rows} in force</p>${html}</table>`;
}

// A CPG module: its oscillators as played (amplitude, offset, phase of each
// actuator; rad, or rad/s for a speed-driven joint) and the reference phase.
function cpgRows(run, st, joints) {
  const layout = run.meta.controller;
  const kept = run.choices(st.record)[0];
  const q = run.q(st.record);
  const num = (v) => (Number.isFinite(v) ? v.toFixed(3) : '-');
  let html = '<table><tr><th>actuator</th><th>amplitude</th><th>offset</th><th>phase (rad)</th></tr>';
  for (let k = 0; k < joints; k++) {
    html += `<tr><td>${k + 1}</td><td>${num(q[3 * k])}</td><td>${num(q[3 * k + 1])}</td>`
      + `<td>${num(q[3 * k + 2])}</td></tr>`;
  }
  return `<p>last decision: ${swatch(layout, kept)}<b>${esc(layout.options[kept] ?? 'none yet')}</b>`
    + ` · reference phase ${num(q[3 * joints])} rad</p>${html}</table>`;
}

function learnerRows(run, st, joints) {
  const kind = run.meta.controller.kind;
  if (kind === 'actions') return actionRows(run, st);
  return kind === 'cpg' ? cpgRows(run, st, joints) : tableRows(run, st, joints);
}

export function renderPanel(el, run, st) {
  if (!st) {
    el.innerHTML = '<p class="hint">Click a module to see its learner state.</p>';
    return;
  }
  const mod = run.modules[st.module];
  let html = `<h2>module <span class="id">${st.module}</span> · <span class="name">${esc(st.name)}</span></h2>`
    + `<p>${esc(st.type)} · status <b class="status">${st.status}</b>`
    + `${st.status !== 'live' ? ` since ${st.since.toFixed(1)} s` : ''}</p>`;
  if (st.record < 0) {
    el.innerHTML = `${html}<p>no learner state yet</p>`;
    return;
  }
  html += `<p>iteration <b>${st.iteration}</b> (from ${st.since_learned.toFixed(2)} s)</p>`;
  html += learnerRows(run, st, mod.joints);
  el.innerHTML = html;
}

// What the colours mean, for this run's controller.
export function renderLegend(el, run) {
  const layout = run.meta.controller;
  const what = { actions: 'action', cpg: 'last hill-climbing decision' }[layout.kind]
    || 'set-point of the gait-table row in force';
  const items = layout.options.map((name, o) => `<div>${swatch(layout, o)}${esc(name)}</div>`).join('');
  el.innerHTML = `<p>colour = ${what}</p>${items}`
    + `<div><span class="sw" style="background:${STATUS_COLOURS.fault}"></span>held (fault)</div>`
    + `<div><span class="sw" style="background:${STATUS_COLOURS.failed}"></span>failed FMU</div>`;
}
