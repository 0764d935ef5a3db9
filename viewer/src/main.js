// The viewer page: loads the converted run, wires the controls, runs the
// animation loop, and exposes `window.viewer` for scripts (tests, video
// export, measurements).

import { loadRun } from './run_data.js';
import { moduleState } from './module_state.js';
import { RobotScene } from './robot_scene.js';
import { Timeline } from './timeline.js';
import { Player } from './player.js';
import { renderLegend, renderPanel } from './module_panel.js';

const $ = (id) => document.getElementById(id);
const SPEEDS = [0.25, 0.5, 1, 2, 5, 10, 30, 100];

function fail(err) {
  $('loading').textContent = `Cannot show this run: ${err.message}`;
  $('loading').classList.add('error');
  window.viewer = { ready: false, error: err.message };
  console.error(err);
}

function hud(run, t, states, speed) {
  $('clock').textContent = `t = ${t.toFixed(2)} s of ${run.duration.toFixed(2)} s`;
  const k = run.rewardAt(t);
  $('iteration').textContent = k < 0 ? 'iteration 0'
    : `iteration ${run.a.reward_iteration[k] + 1} · last reward ${(100 * run.a.reward[k]).toFixed(2)} cm/s`;
  const e = run.recentEvent(t, Math.max(5, 2 * speed));
  $('event').textContent = e ? `${e.t.toFixed(1)} s ${e.kind} ${run.moduleName(e.module)}: ${e.detail}` : '';
  $('event').dataset.kind = e ? e.kind : '';
  const held = states.filter((s) => s.status !== 'live').map((s) => `${s.name} (${s.status})`);
  $('held').textContent = held.length ? `not live: ${held.join(', ')}` : '';
}

function controls(player, scene, markDirty) {
  const play = $('play');
  const sync = () => { play.textContent = player.playing ? 'Pause' : 'Play'; };
  play.addEventListener('click', () => { if (player.playing) player.pause(); else player.play(); sync(); markDirty(); });
  document.addEventListener('keydown', (ev) => {
    if (ev.code === 'Space' && ev.target.tagName !== 'INPUT' && ev.target.tagName !== 'SELECT') {
      ev.preventDefault(); play.click();
    }
  });
  const speed = $('speed');
  speed.innerHTML = SPEEDS.map((s) => `<option value="${s}">${s}x</option>`).join('');
  speed.value = String(player.speed);
  speed.addEventListener('change', () => { player.speed = Number(speed.value); });
  $('follow').addEventListener('change', (ev) => { scene.follow = ev.target.checked; });
  $('reset').addEventListener('click', () => { scene.resetCamera(); markDirty(); });
  return sync;
}

function picking(canvas, scene, select) {
  let down = null;
  canvas.addEventListener('pointerdown', (ev) => { down = [ev.offsetX, ev.offsetY]; });
  canvas.addEventListener('pointerup', (ev) => {
    if (down && Math.hypot(ev.offsetX - down[0], ev.offsetY - down[1]) < 5) select(scene.pick(ev.offsetX, ev.offsetY));
    down = null;
  });
}

const PIXEL = new Uint8Array(4);
function readPixel(scene) {
  const gl = scene.renderer.getContext();
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, PIXEL);
}

async function main() {
  const params = new URLSearchParams(window.location.search);
  if (params.has('video')) document.body.classList.add('video');
  const canvas = $('view');
  let run; let scene;
  try {
    run = await loadRun('.');
    scene = new RobotScene(canvas, run); // throws without WebGL
  } catch (err) {
    fail(err);
    return;
  }
  const player = new Player(run.duration);
  let dirty = true;
  const markDirty = () => { dirty = true; };
  // ?syncframes waits for each frame's pixels, so frame work includes the rasterising.
  const syncFrames = params.has('syncframes');
  let panelKey = '';
  let states = [];
  const timeline = new Timeline($('timeline'), run, (t) => { player.seek(t); markDirty(); });
  const syncPlay = controls(player, scene, markDirty);
  const select = (m) => { scene.selected = m; panelKey = ''; markDirty(); };
  picking(canvas, scene, select);
  scene.controls.addEventListener('change', markDirty);
  const fit = () => { scene.resize(canvas.clientWidth, canvas.clientHeight); markDirty(); };
  new ResizeObserver(fit).observe(canvas);
  fit();
  renderLegend($('legend'), run);
  $('title').textContent = `${run.meta.robot} · ${run.meta.fmu.split('/').pop()} · seed ${run.meta.seed}`
    + `${run.meta.complete ? '' : ' · incomplete log (the run did not finish)'}`;

  const draw = (t) => {
    states = run.modules.map((_, m) => moduleState(run, m, t));
    scene.setPose(t);
    scene.setColours(states);
    timeline.setTime(t);
    hud(run, t, states, player.speed);
    const st = scene.selected >= 0 ? states[scene.selected] : null;
    const key = st ? `${st.module}/${st.record}/${st.row}/${st.status}` : 'none';
    if (key !== panelKey) { renderPanel($('panel'), run, st); panelKey = key; }
    scene.render();
  };
  const frame = (now) => {
    const wasPlaying = player.playing;
    const t = player.tick(now);
    if (player.playing || wasPlaying || dirty) {
      const w0 = performance.now();
      draw(t);
      if (syncFrames) readPixel(scene);
      player.recordWork(performance.now() - w0);
      dirty = false;
      if (wasPlaying !== player.playing) syncPlay();
    }
    requestAnimationFrame(frame);
  };
  if (params.has('t')) player.seek(Number(params.get('t')));
  if (params.has('speed')) player.speed = Number(params.get('speed'));
  draw(player.t);
  readPixel(scene); // the first frame is really drawn before we say so
  $('loading').remove();
  window.viewer = {
    ready: true,
    openMs: performance.now(),
    duration: run.duration,
    modules: run.modules.map((m) => m.name),
    events: run.meta.events,
    get time() { return player.t; },
    get playing() { return player.playing; },
    play() { player.play(); syncPlay(); },
    pause() { player.pause(); syncPlay(); },
    seek(t) { player.seek(t); markDirty(); },
    setSpeed(s) { player.speed = s; $('speed').value = String(s); },
    renderNow() { draw(player.t); },
    stats: () => player.stats(),
    resetStats: () => player.resetStats(),
    select,
    robotBox: () => scene.screenBox(),
    modulePoint: (m) => scene.screenPoint(run.partBase[m]),
    moduleState: (m) => { const s = moduleState(run, m, player.t); return { ...s, partOption: [...s.partOption] }; },
  };
  requestAnimationFrame(frame);
}

main();
