// The 3D scene: the simulation's part shapes moved by the logged poses,
// coloured by module state, on a ground that follows the robot, with an
// orbit camera and click picking.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { LINK, STATUS_COLOURS, optionColour } from './palette.js';

const GROUND_CELL = 0.1; // m
const GROUND_SIZE = 40; // m, a whole number of cells
const TRAIL_POINTS = 4000;
const BACKGROUND = 0xf4f5f7;

// Polygons (part frame) -> a flat-shaded triangle geometry (fan per face).
function polygonGeometry(shapes) {
  const v = [];
  for (const shape of shapes) {
    for (const face of shape) {
      for (let i = 1; i + 1 < face.length; i++) v.push(...face[0], ...face[i], ...face[i + 1]);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(v, 3));
  g.computeVertexNormals();
  return g;
}

const LATCHED = new THREE.MeshBasicMaterial({ color: 0x16a34a }); // a closed latch
const LATCHED_SCALE = 1.8;

// Connector dots (black male, white female), by "module.connector".
function connectorMeshes(run, parts) {
  const geo = new THREE.SphereGeometry(0.004, 8, 6);
  const male = new THREE.MeshBasicMaterial({ color: 0x111111 });
  const female = new THREE.MeshBasicMaterial({ color: 0xffffff });
  const dots = new Map();
  for (const c of run.meta.shapes.connectors) {
    const dot = new THREE.Mesh(geo, c.male ? male : female);
    dot.position.fromArray(c.pos);
    dot.userData.plain = dot.material;
    parts[run.partBase[c.module] + c.part].add(dot);
    dots.set(`${c.module}.${c.index}`, dot);
  }
  return dots;
}

// The latched connector ends at time t: the robot file's connections, then
// the logged LATCH events up to t (older logs have neither: no change).
function latchedAt(latches, t) {
  const on = new Set();
  const key = (e, i) => `${e[i]}.${e[i + 1]}`;
  for (const e of latches.initial) { on.add(key(e, 0)); on.add(key(e, 2)); }
  for (const c of latches.changes) {
    if (c.t > t) break;
    for (const k of [key(c.ends, 0), key(c.ends, 2)]) { if (c.on) on.add(k); else on.delete(k); }
  }
  return on;
}

export class RobotScene {
  constructor(canvas, run) {
    this.run = run;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(BACKGROUND);
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 500);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = false;
    this.follow = true;
    this.selected = -1;
    this.lights();
    this.ground();
    this.parts = this.buildParts();
    this.trail = this.buildTrail();
    this.raycaster = new THREE.Raycaster();
    this.com = new THREE.Vector3();
    this.tmp = { qa: new THREE.Quaternion(), qb: new THREE.Quaternion(), prev: new THREE.Vector3() };
    this.setPose(0);
    this.resetCamera();
  }

  lights() {
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.8);
    sun.position.set(1, 2, 1.5);
    this.scene.add(sun);
  }

  // A plane with a 10 cm grid texture (not grid lines: software renderers
  // drop lines that pass behind the camera), moved along with the robot.
  ground() {
    const px = 64;
    const tile = document.createElement('canvas');
    tile.width = px; tile.height = px;
    const g = tile.getContext('2d');
    g.fillStyle = '#e4e7eb'; g.fillRect(0, 0, px, px);
    g.fillStyle = '#a9b0ba'; g.fillRect(0, 0, px, 2); g.fillRect(0, 0, 2, px);
    const tex = new THREE.CanvasTexture(tile);
    tex.wrapS = tex.wrapT = THREE.RepeatWrapping;
    tex.repeat.set(GROUND_SIZE / GROUND_CELL, GROUND_SIZE / GROUND_CELL);
    tex.anisotropy = 4; // sharp far cells without the cost of 16 in software renderers
    tex.colorSpace = THREE.SRGBColorSpace;
    this.grid = new THREE.Mesh(new THREE.PlaneGeometry(GROUND_SIZE, GROUND_SIZE),
      new THREE.MeshLambertMaterial({ map: tex }));
    this.grid.rotation.x = -Math.PI / 2;
    this.scene.add(this.grid);
  }

  buildParts() {
    const { kinds, module_parts: moduleParts } = this.run.meta.shapes;
    const geoms = kinds.map(polygonGeometry);
    const parts = [];
    moduleParts.forEach((kindOfPart, m) => kindOfPart.forEach((kind, p) => {
      const mat = new THREE.MeshStandardMaterial({ roughness: 0.65, metalness: 0.05, flatShading: true });
      const mesh = new THREE.Mesh(geoms[kind], mat);
      mesh.userData = { module: m, part: p };
      const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geoms[kind], 25),
        new THREE.LineBasicMaterial({ color: 0x222222, transparent: true, opacity: 0.35 }));
      mesh.add(edges);
      this.scene.add(mesh);
      parts.push(mesh);
    }));
    this.dots = connectorMeshes(this.run, parts);
    this.latchesShown = -1;
    return parts;
  }

  // The centre of mass path on the ground, the whole run, at most
  // TRAIL_POINTS points (a long run's path looks the same with fewer).
  buildTrail() {
    const com = this.run.a.com;
    const frames = com.length / 3;
    const step = Math.max(1, Math.ceil(frames / TRAIL_POINTS));
    const n = Math.ceil(frames / step);
    const pts = new Float32Array(n * 3);
    for (let k = 0; k < n; k++) {
      const i = Math.min(k * step, frames - 1);
      pts.set([com[3 * i], 0.0005, com[3 * i + 2]], 3 * k);
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pts, 3));
    const line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: 0x6b7785 }));
    this.scene.add(line);
    return line;
  }

  // Part poses and centre of mass at time t (blended between frames).
  setPose(t) {
    const { i0, i1, w } = this.run.frameAt(t);
    const { pose_pos: P, pose_quat: Q, com: C } = this.run.a;
    const n = this.run.nParts;
    const { qa, qb, prev } = this.tmp;
    this.parts.forEach((mesh, j) => {
      const a = (i0 * n + j) * 3; const b = (i1 * n + j) * 3;
      mesh.position.set(P[a] + (P[b] - P[a]) * w, P[a + 1] + (P[b + 1] - P[a + 1]) * w,
        P[a + 2] + (P[b + 2] - P[a + 2]) * w);
      const qi = (i0 * n + j) * 4; const qj = (i1 * n + j) * 4;
      qa.set(Q[qi + 1], Q[qi + 2], Q[qi + 3], Q[qi]); // logged w, x, y, z
      qb.set(Q[qj + 1], Q[qj + 2], Q[qj + 3], Q[qj]);
      mesh.quaternion.slerpQuaternions(qa, qb, w);
    });
    prev.copy(this.com);
    this.com.set(C[3 * i0] + (C[3 * i1] - C[3 * i0]) * w, C[3 * i0 + 1] + (C[3 * i1 + 1] - C[3 * i0 + 1]) * w,
      C[3 * i0 + 2] + (C[3 * i1 + 2] - C[3 * i0 + 2]) * w);
    if (this.follow && this.placed) {
      prev.subVectors(this.com, prev);
      this.camera.position.add(prev);
      this.controls.target.add(prev);
    }
    this.grid.position.set(Math.round(this.com.x / GROUND_CELL) * GROUND_CELL, 0,
      Math.round(this.com.z / GROUND_CELL) * GROUND_CELL);
  }

  // Closed latches in green, enlarged; redrawn only when the number of
  // latch changes up to t differs from what is shown.
  setLatches(t) {
    const latches = this.run.meta.latches || { initial: [], changes: [] };
    let n = 0;
    while (n < latches.changes.length && latches.changes[n].t <= t) n++;
    if (n === this.latchesShown) return;
    this.latchesShown = n;
    const on = latchedAt(latches, t);
    for (const [k, dot] of this.dots) {
      const latched = on.has(k);
      dot.material = latched ? LATCHED : dot.userData.plain;
      dot.scale.setScalar(latched ? LATCHED_SCALE : 1);
    }
  }

  // Colours from module states (moduleState()).
  setColours(states) {
    const layout = this.run.meta.controller;
    this.parts.forEach((mesh) => {
      const { module: m, part: p } = mesh.userData;
      const s = states[m];
      const option = s.partOption[p];
      let colour = option === null ? LINK : optionColour(layout, option);
      if (s.status !== 'live') colour = STATUS_COLOURS[s.status];
      mesh.material.color.set(colour);
      if (p === 0 && option !== null && s.status === 'live') mesh.material.color.multiplyScalar(0.8);
      mesh.material.emissive.set(m === this.selected ? 0x505050 : 0x000000);
    });
  }

  resetCamera() {
    const box = new THREE.Box3().setFromObject(this.parts[0]);
    this.parts.forEach((p) => box.expandByObject(p));
    const size = Math.max(box.getSize(new THREE.Vector3()).length(), 0.2);
    this.controls.target.copy(this.com);
    this.camera.position.copy(this.com).add(new THREE.Vector3(0.9, 0.75, 1.1).multiplyScalar(size * 0.75));
    this.controls.update();
    this.placed = true;
  }

  resize(width, height) {
    this.renderer.setSize(width, height, false);
    this.camera.aspect = width / Math.max(1, height);
    this.camera.updateProjectionMatrix();
  }

  render() { this.renderer.render(this.scene, this.camera); }

  // The module under canvas pixel (x, y), or -1.
  pick(x, y) {
    const el = this.renderer.domElement;
    const ndc = new THREE.Vector2((x / el.clientWidth) * 2 - 1, -(y / el.clientHeight) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    const hit = this.raycaster.intersectObjects(this.parts, false)[0];
    return hit ? hit.object.userData.module : -1;
  }

  // Canvas pixel of a part's centre (for tests and labels).
  screenPoint(partIndex) {
    const v = this.parts[partIndex].position.clone().project(this.camera);
    const el = this.renderer.domElement;
    return { x: (v.x + 1) / 2 * el.clientWidth, y: (1 - v.y) / 2 * el.clientHeight, inFront: v.z < 1 };
  }

  // Canvas-pixel box around every part's bounding box.
  screenBox() {
    const el = this.renderer.domElement;
    const box = { x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity };
    const corner = new THREE.Vector3();
    for (const mesh of this.parts) {
      const b = new THREE.Box3().setFromObject(mesh);
      for (let c = 0; c < 8; c++) {
        corner.set(c & 1 ? b.max.x : b.min.x, c & 2 ? b.max.y : b.min.y, c & 4 ? b.max.z : b.min.z);
        corner.project(this.camera);
        const x = (corner.x + 1) / 2 * el.clientWidth; const y = (1 - corner.y) / 2 * el.clientHeight;
        box.x0 = Math.min(box.x0, x); box.y0 = Math.min(box.y0, y);
        box.x1 = Math.max(box.x1, x); box.y1 = Math.max(box.y1, y);
      }
    }
    return box;
  }
}
