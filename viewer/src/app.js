// The running viewer: the player clock, the scene, timeline and panel kept
// in step, the animation loop, and the scripting interface `window.viewer`
// (tests, video export, measurements).

import { moduleState } from './module_state.js';
import { Timeline } from './timeline.js';
import { Player } from './player.js';
import { renderLegend, renderPanel } from './module_panel.js';
import { controls, hud, picking } from './page_controls.js';

const $ = (id) => document.getElementById(id);
const PIXEL = new Uint8Array(4);

// Waits until the frame's pixels exist (readPixels blocks on the GPU).
function readPixel(scene) {
  const gl = scene.renderer.getContext();
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, PIXEL);
}

export class ViewerApp {
  constructor(run, scene, params) {
    this.run = run;
    this.scene = scene;
    this.player = new Player(run.duration);
    this.dirty = true;
    this.panelKey = '';
    // ?syncframes waits for each frame's pixels, so frame work includes the rasterising.
    this.syncFrames = params.has('syncframes');
    const markDirty = () => { this.dirty = true; };
    this.timeline = new Timeline($('timeline'), run, (t) => { this.player.seek(t); markDirty(); });
    this.syncPlay = controls(this.player, scene, markDirty);
    picking(scene.renderer.domElement, scene, (m) => this.select(m));
    scene.controls.addEventListener('change', markDirty);
    const canvas = scene.renderer.domElement;
    const fit = () => { scene.resize(canvas.clientWidth, canvas.clientHeight); markDirty(); };
    new ResizeObserver(fit).observe(canvas);
    fit();
    renderLegend($('legend'), run);
    $('title').textContent = `${run.meta.robot} · ${run.meta.fmu.split('/').pop()} · seed ${run.meta.seed}`
      + `${run.meta.complete ? '' : ' · incomplete log (the run did not finish)'}`;
    if (params.has('t')) this.player.seek(Number(params.get('t')));
    if (params.has('speed')) this.player.speed = Number(params.get('speed'));
  }

  select(m) { this.scene.selected = m; this.panelKey = ''; this.dirty = true; }

  draw(t) {
    const { run, scene } = this;
    const states = run.modules.map((_, m) => moduleState(run, m, t));
    scene.setPose(t);
    scene.setLatches(t);
    scene.setColours(states);
    this.timeline.setTime(t);
    hud(run, t, states, this.player.speed);
    const st = scene.selected >= 0 ? states[scene.selected] : null;
    const key = st ? `${st.module}/${st.record}/${st.row}/${st.status}` : 'none';
    if (key !== this.panelKey) { renderPanel($('panel'), run, st); this.panelKey = key; }
    scene.render();
  }

  frame(now) {
    const { player } = this;
    const wasPlaying = player.playing;
    const t = player.tick(now);
    if (player.playing || wasPlaying || this.dirty) {
      const w0 = performance.now();
      this.draw(t);
      if (this.syncFrames) readPixel(this.scene);
      player.recordWork(performance.now() - w0);
      this.dirty = false;
      if (wasPlaying !== player.playing) this.syncPlay();
    }
    requestAnimationFrame((n) => this.frame(n));
  }

  // Draws the first frame, then runs; returns the scripting interface.
  start() {
    this.draw(this.player.t);
    readPixel(this.scene); // the first frame is really drawn before we say so
    $('loading').remove();
    requestAnimationFrame((n) => this.frame(n));
    return this.api();
  }

  api() {
    const { run, scene, player } = this;
    return {
      ready: true,
      openMs: performance.now(),
      duration: run.duration,
      modules: run.modules.map((m) => m.name),
      events: run.meta.events,
      get time() { return player.t; },
      get playing() { return player.playing; },
      play: () => { player.play(); this.syncPlay(); },
      pause: () => { player.pause(); this.syncPlay(); },
      seek: (t) => { player.seek(t); this.dirty = true; },
      setSpeed: (s) => { player.speed = s; $('speed').value = String(s); },
      renderNow: () => this.draw(player.t),
      stats: () => player.stats(),
      resetStats: () => player.resetStats(),
      select: (m) => this.select(m),
      robotBox: () => scene.screenBox(),
      modulePoint: (m) => scene.screenPoint(run.partBase[m]),
      moduleState: (m) => { const s = moduleState(run, m, player.t); return { ...s, partOption: [...s.partOption] }; },
    };
  }
}
