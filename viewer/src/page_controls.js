// The page's controls and read-outs: play/pause, speed, follow, camera
// reset, click picking, and the text over the 3D view.

const $ = (id) => document.getElementById(id);
const SPEEDS = [0.25, 0.5, 1, 2, 5, 10, 30, 100];

export function hud(run, t, states, speed) {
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

export function controls(player, scene, markDirty) {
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

export function picking(canvas, scene, select) {
  let down = null;
  canvas.addEventListener('pointerdown', (ev) => { down = [ev.offsetX, ev.offsetY]; });
  canvas.addEventListener('pointerup', (ev) => {
    if (down && Math.hypot(ev.offsetX - down[0], ev.offsetY - down[1]) < 5) select(scene.pick(ev.offsetX, ev.offsetY));
    down = null;
  });
}

