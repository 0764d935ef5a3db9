// The viewer page's entry point: loads the converted run (run.json and
// data.bin beside the page) and starts the viewer, or says why it cannot.

import { loadRun } from './run_data.js';
import { RobotScene } from './robot_scene.js';
import { ViewerApp } from './app.js';

function fail(err) {
  const box = document.getElementById('loading');
  box.textContent = `Cannot show this run: ${err.message}`;
  box.classList.add('error');
  window.viewer = { ready: false, error: err.message };
  console.error(err);
}

async function main() {
  const params = new URLSearchParams(window.location.search);
  if (params.has('video')) document.body.classList.add('video');
  let app;
  try {
    const run = await loadRun('.');
    const scene = new RobotScene(document.getElementById('view'), run); // throws without WebGL
    app = new ViewerApp(run, scene, params);
  } catch (err) {
    fail(err);
    return;
  }
  window.viewer = app.start();
}

main();
