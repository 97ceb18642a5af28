// The 3D view of one ppfc run (docs/view.md). The program writes the run's data into
// the page (#ppfc-data, apps/view/src/view_data.hpp says its layout); this script draws
// it with three.js. Scene units: mm, relative to the path's centroid; z up.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/OrbitControls.js';

const data = JSON.parse(document.getElementById('ppfc-data').textContent);
const frames = data.frames;
const count = frames.t.length;
const meta = data.meta;
const summary = data.summary;
performance.mark('ppfc-data-parsed');

// The errors the tool path can be coloured by. Signed ones use a diverging scale (blue
// below zero, red above), the axis misalignment (an angle, >= 0) a sequential one.
const ERRORS = {
  lateral: { label: 'lateral error', unit: 'mm', signed: true, values: frames.lateral,
    stat: 'lateral_error_mm' },
  axis: { label: 'axis misalignment', unit: 'deg', signed: false, values: frames.axis,
    stat: 'axis_misalignment_deg' },
  height: { label: 'layer height error', unit: 'mm', signed: true, values: frames.height,
    stat: 'layer_height_error_mm' },
};
const NO_VALUE = [0.6, 0.6, 0.6];  // no reading (e.g. the sensor off the surface)
const DIVERGING = [[0.13, 0.40, 0.67], [0.57, 0.77, 0.87], [0.90, 0.90, 0.90],
  [0.96, 0.65, 0.51], [0.70, 0.09, 0.17]];
const SEQUENTIAL = [[0.27, 0.00, 0.33], [0.23, 0.32, 0.55], [0.13, 0.57, 0.55],
  [0.37, 0.79, 0.38], [0.99, 0.91, 0.14]];

function ramp(stops, s) {
  const x = Math.min(Math.max(s, 0), 1) * (stops.length - 1);
  const i = Math.min(Math.floor(x), stops.length - 2);
  const f = x - i;
  return stops[i].map((a, k) => a + f * (stops[i + 1][k] - a));
}

// The colour scale's range: the 99th percentile of |e| after the settling time, so the
// steady state is resolved (the start transient saturates at the ends of the scale).
function scaleOf(error) {
  const settled = [];
  for (let i = 0; i < count; ++i) {
    const v = error.values[i];
    if (v !== null && frames.t[i] >= meta.settling_time) settled.push(Math.abs(v));
  }
  if (settled.length === 0) return 1;
  settled.sort((a, b) => a - b);
  return Math.max(settled[Math.floor(0.99 * (settled.length - 1))], 1e-6);
}
for (const e of Object.values(ERRORS)) e.scale = scaleOf(e);

// sRGB colour [0..1]^3 of value v on error e's scale.
function colourOf(e, v) {
  if (v === null) return NO_VALUE;
  return e.signed ? ramp(DIVERGING, 0.5 + 0.5 * v / e.scale) : ramp(SEQUENTIAL, v / e.scale);
}

const vec = (flat, i) => new THREE.Vector3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);

// ---- scene, camera, controls
const host = document.getElementById('scene');
const renderer = new THREE.WebGLRenderer({ ...window.ppfcEarlyGl, antialias: true });
renderer.setPixelRatio(window.devicePixelRatio);
host.appendChild(renderer.domElement);
performance.mark('ppfc-webgl-context');
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(300, -200, 600);
scene.add(sun);
const camera = new THREE.PerspectiveCamera(35, 1, 1, 20000);
camera.up.set(0, 0, 1);
const controls = new OrbitControls(camera, renderer.domElement);
controls.enableDamping = false;
// Drawn on demand (a change of camera, time or style), not every display frame: a page
// left open costs nothing, and software WebGL (headless) keeps up.
let dirty = true;
const requestRender = () => { dirty = true; };
controls.addEventListener('change', requestRender);

// ---- surfaces: grids of ray-cast points; a cell is drawn when its 4 corners exist
function surfaceGeometry(grid) {
  const n = grid.samples;
  const pts = grid.points;
  const positions = new Float32Array(pts.map((v) => (v === null ? 0 : v)));
  const index = [];
  const ok = (i, j) => pts[3 * (j * n + i)] !== null;
  for (let j = 0; j + 1 < n; ++j) {
    for (let i = 0; i + 1 < n; ++i) {
      if (!(ok(i, j) && ok(i + 1, j) && ok(i, j + 1) && ok(i + 1, j + 1))) continue;
      const a = j * n + i;
      index.push(a, a + 1, a + n, a + 1, a + n + 1, a + n);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  g.setIndex(index);
  g.computeVertexNormals();
  return g;
}
// Lambert (diffuse) shading throughout: the surfaces are matte, and its shaders compile
// several times faster than the physically based ones in software WebGL.
const trueSurface = new THREE.Mesh(surfaceGeometry(data.surfaces.true),
  new THREE.MeshLambertMaterial({ color: 0xd9c7a3, side: THREE.DoubleSide,
    polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 }));
const nominalSurface = new THREE.Mesh(surfaceGeometry(data.surfaces.nominal),
  new THREE.MeshBasicMaterial({ color: 0x5577aa, wireframe: true, transparent: true,
    opacity: 0.35 }));
scene.add(trueSurface, nominalSurface);

// ---- desired path: a thin dark line
const pathGeometry = new THREE.BufferGeometry();
pathGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(data.path), 3));
const desiredPath = new THREE.Line(pathGeometry, new THREE.LineBasicMaterial({ color: 0x222222 }));
scene.add(desiredPath);

// ---- executed tool path: a tube (rings around each logged tool point), unlit so that
// its pixels are exactly the scale's colours
const RING = 8;
const TUBE_RADIUS = 0.45;  // mm
const tubePositions = new Float32Array(count * RING * 3);
const tubeColours = new Float32Array(count * RING * 3);
for (let i = 0; i < count; ++i) {
  const p = vec(frames.p, i);
  const tangent = vec(frames.p, Math.min(i + 1, count - 1)).sub(vec(frames.p, Math.max(i - 1, 0)));
  if (tangent.lengthSq() < 1e-12) tangent.set(1, 0, 0);
  tangent.normalize();
  const b1 = vec(frames.n, i).cross(tangent);
  if (b1.lengthSq() < 1e-12) b1.set(0, 0, 1).cross(tangent);
  b1.normalize();
  const b2 = new THREE.Vector3().crossVectors(tangent, b1);
  for (let k = 0; k < RING; ++k) {
    const a = (2 * Math.PI * k) / RING;
    const q = p.clone().addScaledVector(b1, TUBE_RADIUS * Math.cos(a))
      .addScaledVector(b2, TUBE_RADIUS * Math.sin(a));
    tubePositions.set([q.x, q.y, q.z], 3 * (i * RING + k));
  }
}
const tubeIndex = [];
for (let i = 0; i + 1 < count; ++i) {
  for (let k = 0; k < RING; ++k) {
    const a = i * RING + k;
    const b = i * RING + ((k + 1) % RING);
    tubeIndex.push(a, b, a + RING, b, b + RING, a + RING);
  }
}
const tubeGeometry = new THREE.BufferGeometry();
tubeGeometry.setAttribute('position', new THREE.BufferAttribute(tubePositions, 3));
tubeGeometry.setAttribute('color', new THREE.BufferAttribute(tubeColours, 3));
tubeGeometry.setIndex(tubeIndex);
const toolPath = new THREE.Mesh(tubeGeometry, new THREE.MeshBasicMaterial({ vertexColors: true }));
scene.add(toolPath);

// ---- tool-axis glyphs: the tool axis every GLYPH_SPACING of executed path
const GLYPH_LENGTH = 6;  // mm, drawn from the tool point back up the axis
const GLYPH_SPACING = 5;  // mm
const glyphPoints = [];
for (let i = 0, travelled = GLYPH_SPACING; i < count; ++i) {
  if (i > 0) travelled += vec(frames.p, i).distanceTo(vec(frames.p, i - 1));
  if (travelled < GLYPH_SPACING) continue;
  travelled = 0;
  const p = vec(frames.p, i);
  glyphPoints.push(p, p.clone().addScaledVector(vec(frames.n, i), -GLYPH_LENGTH));
}
const glyphs = new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(glyphPoints),
  new THREE.LineBasicMaterial({ color: 0x1b7a3a }));
scene.add(glyphs);

// ---- the robot: a cylinder between consecutive joint-frame origins, a sphere at each
const robot = new THREE.Group();
const perFrame = data.robot.points_per_frame;
const linkMaterial = new THREE.MeshLambertMaterial({ color: 0x8a8f99, transparent: true,
  opacity: 0.45, depthWrite: false });
const jointMaterial = new THREE.MeshLambertMaterial({ color: 0x3d4350, transparent: true,
  opacity: 0.6, depthWrite: false });
const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 20);  // along y, centred
const links = [];
const joints = [];
for (let k = 0; k + 1 < perFrame; ++k) {
  const link = new THREE.Mesh(unitCylinder, linkMaterial);
  links.push(link);
  robot.add(link);
}
for (let k = 0; k < perFrame; ++k) {
  const joint = new THREE.Mesh(new THREE.SphereGeometry(k + 1 === perFrame ? 4 : 18, 16, 12),
    jointMaterial);
  joints.push(joint);
  robot.add(joint);
}
scene.add(robot);
const LINK_RADIUS = 14;  // mm
const NOZZLE_RADIUS = 4;
const Y = new THREE.Vector3(0, 1, 0);

function placeRobot(i) {
  const pts = [];
  for (let k = 0; k < perFrame; ++k) pts.push(vec(data.robot.points, i * perFrame + k));
  for (let k = 0; k + 1 < perFrame; ++k) {
    const d = pts[k + 1].clone().sub(pts[k]);
    const length = d.length();
    const link = links[k];
    link.visible = length > 1e-3;  // joint frames that coincide (Panda joints 1-2)
    if (!link.visible) continue;
    const r = k + 2 === perFrame ? NOZZLE_RADIUS : LINK_RADIUS;  // the last: the tool
    link.scale.set(r, length, r);
    link.position.copy(pts[k]).addScaledVector(d, 0.5);
    link.quaternion.setFromUnitVectors(Y, d.divideScalar(length));
  }
  pts.forEach((p, k) => joints[k].position.copy(p));
}

// ---- the tool now: a marker at the tool point and its axis
const tool = new THREE.Group();
tool.add(new THREE.Mesh(new THREE.SphereGeometry(1.2, 16, 12),
  new THREE.MeshBasicMaterial({ color: 0x000000 })));
scene.add(tool);

// ---- colouring and legend
const legend = document.getElementById('legend');
let current = ERRORS.lateral;

function colourPath(e) {
  current = e;
  const c = new THREE.Color();
  for (let i = 0; i < count; ++i) {
    const [r, g, b] = colourOf(e, e.values[i]);
    c.setRGB(r, g, b, THREE.SRGBColorSpace);  // stored linear, drawn back as sRGB
    for (let k = 0; k < RING; ++k) tubeColours.set([c.r, c.g, c.b], 3 * (i * RING + k));
  }
  tubeGeometry.attributes.color.needsUpdate = true;
  drawLegend(e);
  requestRender();
}

function format(x, digits = 3) {
  if (x === null || x === undefined || Number.isNaN(x)) return '-';
  return Number(x).toPrecision(digits);
}

function drawLegend(e) {
  // Drawn by the CPU (willReadFrequently): an accelerated 2D canvas would add its own
  // rasterization to the GPU's queue ahead of the scene's first drawing.
  const ctx = legend.getContext('2d', { willReadFrequently: true });
  const w = legend.width;
  ctx.clearRect(0, 0, w, legend.height);
  for (let x = 0; x < w - 20; ++x) {
    const s = x / (w - 21);
    const [r, g, b] = e.signed ? ramp(DIVERGING, s) : ramp(SEQUENTIAL, s);
    ctx.fillStyle = `rgb(${255 * r},${255 * g},${255 * b})`;
    ctx.fillRect(x + 10, 4, 1, 22);
  }
  ctx.fillStyle = '#222';
  ctx.font = '12px system-ui, sans-serif';
  const lo = e.signed ? -e.scale : 0;
  ctx.textAlign = 'left';
  ctx.fillText(`${format(lo, 2)}`, 4, 42);
  ctx.textAlign = 'right';
  ctx.fillText(`${format(e.scale, 2)} ${e.unit}`, w - 4, 42);
  ctx.textAlign = 'center';
  ctx.fillText(`${e.label} [${e.unit}]`, w / 2, 58);
  if (e.signed) ctx.fillText('0', w / 2, 42);
  document.getElementById('legend-note').textContent =
    `Scale: the 99th percentile of |${e.label}| after the settling time ` +
    `(t >= ${meta.settling_time} s); larger values (the start transient) saturate. ` +
    'Grey: no reading.';
}

// ---- the summary figures
function stat(name, field) {
  const s = summary[name];
  return s ? s[field] : null;
}
function fillSummary() {
  const rows = [
    ['outcome', summary.outcome ?? (summary.completed ? 'completed' : 'not completed')],
    ['completion', `${format(100 * summary.progress_m / summary.path_length_m, 4)} %`],
    ['simulated', `${format(summary.duration_s, 4)} s, ${summary.periods} periods`],
    ['lateral error RMS', `${format(stat('lateral_error_mm', 'rms'))} mm`],
    ['lateral error max', `${format(stat('lateral_error_mm', 'max'))} mm`],
    ['axis misalignment RMS', `${format(stat('axis_misalignment_deg', 'rms'))} deg`],
    ['layer height error RMS', `${format(stat('layer_height_error_mm', 'rms'))} mm`],
    ['layer height error max', `${format(stat('layer_height_error_mm', 'max'))} mm`],
    ['solve time mean / p99', `${format(stat('solve_time_ms', 'mean'))} / ` +
      `${format(stat('solve_time_ms', 'p99'))} ms`],
    ['control period', `${format(1e3 * meta.dt)} ms`],
  ];
  const table = document.getElementById('summary');
  for (const [name, value] of rows) {
    const tr = table.insertRow();
    tr.insertCell().textContent = name;
    tr.insertCell().textContent = value;
  }
  const fig = document.createElement('caption');
  fig.textContent = `statistics after t = ${meta.settling_time} s`;
  fig.className = 'note';
  table.prepend(fig);
}

// ---- time
const slider = document.getElementById('time');
const clock = document.getElementById('clock');
const now = document.getElementById('now');
slider.max = String(count - 1);
let frame = 0;

function showFrame(i) {
  frame = Math.min(Math.max(Math.round(i), 0), count - 1);
  slider.value = String(frame);
  placeRobot(frame);
  tool.position.copy(vec(frames.p, frame));
  clock.textContent = `t = ${frames.t[frame].toFixed(2)} s of ${frames.t[count - 1].toFixed(2)} s`;
  const v = (e) => format(e.values[frame], 3);
  requestRender();
  now.textContent = `at t = ${frames.t[frame].toFixed(2)} s: lateral ${v(ERRORS.lateral)} mm, ` +
    `axis ${v(ERRORS.axis)} deg, height ${v(ERRORS.height)} mm`;
}

function frameAt(seconds) {
  let lo = 0;
  let hi = count - 1;
  while (lo < hi) {  // the first frame at or after `seconds`
    const mid = (lo + hi) >> 1;
    if (frames.t[mid] < seconds) lo = mid + 1; else hi = mid;
  }
  return lo;
}

let playing = false;
let lastTick = 0;
const playButton = document.getElementById('play');
const speed = document.getElementById('speed');
playButton.addEventListener('click', () => {
  playing = !playing;
  playButton.textContent = playing ? 'pause' : 'play';
  if (playing && frame === count - 1) showFrame(0);
  lastTick = performance.now();
});
slider.addEventListener('input', () => showFrame(Number(slider.value)));

function tick(ms) {
  if (playing) {
    const seconds = frames.t[frame] + ((ms - lastTick) / 1000) * Number(speed.value);
    lastTick = ms;
    showFrame(frameAt(seconds));
    if (frame === count - 1) playButton.click();
  }
  if (dirty) {
    dirty = false;
    renderer.render(scene, camera);
    if (performance.getEntriesByName('ppfc-first-drawing').length === 0) {
      performance.mark('ppfc-first-drawing');
    }
  }
}

// ---- layout and start
function resize() {
  const w = host.clientWidth;
  const h = host.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  requestRender();
}

function frameCamera() {
  const box = new THREE.Box3().setFromBufferAttribute(pathGeometry.attributes.position);
  const centre = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3()).length();
  // From above the surface and from the side of the arm's reach (base to path), so
  // that the arm comes in from one side rather than covering the path.
  const normal = trueSurface.geometry.attributes.normal;
  const up = new THREE.Vector3(0, 0, 0);
  for (let i = 0; i < normal.count; i += 7) up.add(vec(normal.array, i));
  if (up.z < 0) up.negate();
  up.normalize();
  const away = centre.clone().sub(vec(data.robot.points, 0)).setZ(0).normalize();
  const side = new THREE.Vector3().crossVectors(up, away).normalize();
  const eye = centre.clone().addScaledVector(up, 1.0 * size).addScaledVector(side, -1.2 * size)
    .addScaledVector(away, 0.5 * size);
  camera.position.copy(eye);
  controls.target.copy(centre);
  controls.update();
}

function bindToggle(id, object) {
  const box = document.getElementById(id);
  box.addEventListener('change', () => {
    object.visible = box.checked;
    requestRender();
  });
}

function start() {
  document.getElementById('title').textContent = `${meta.scenario}: ${meta.robot}`;
  document.getElementById('subtitle').textContent =
    `${meta.controller} controller, solver ${meta.solver}`;
  const note = document.getElementById('note');
  note.textContent = `${meta.periods} control periods logged; ` +
    (meta.stride > 1 ? `every ${meta.stride}th shown (${count} frames). ` : 'all shown. ') +
    `Drawn with three.js ${meta.three}. Drag: orbit, right-drag: pan, wheel: zoom.`;
  fillSummary();
  const select = document.getElementById('error');
  select.addEventListener('change', () => colourPath(ERRORS[select.value]));
  bindToggle('show-true', trueSurface);
  bindToggle('show-nominal', nominalSurface);
  bindToggle('show-path', desiredPath);
  bindToggle('show-glyphs', glyphs);
  bindToggle('show-robot', robot);
  // #t=SECONDS&error=NAME (a link to a moment, and the browser test's screenshots)
  const hash = new URLSearchParams(window.location.hash.slice(1));
  if (ERRORS[hash.get('error')]) select.value = hash.get('error');
  colourPath(ERRORS[select.value]);
  resize();
  frameCamera();
  showFrame(hash.has('t') ? frameAt(Number(hash.get('t'))) : 0);
  window.addEventListener('resize', resize);
  performance.mark('ppfc-scene-built');
  renderer.setAnimationLoop(tick);
}

performance.mark('ppfc-geometry-built');

// For tests and the console: where (CSS pixels of the page) and in which sRGB colour
// (0..255) frame i of the tool path is drawn, and where the tool is now.
function onPage(p) {
  const v = p.clone().project(camera);
  const r = renderer.domElement.getBoundingClientRect();
  return { x: r.left + (0.5 + 0.5 * v.x) * r.width, y: r.top + (0.5 - 0.5 * v.y) * r.height,
    visible: Math.abs(v.x) < 1 && Math.abs(v.y) < 1 && v.z < 1 };
}
window.ppfcView = {
  count,
  frameAt,
  showFrame,
  frame: () => frame,
  colourPath: (name) => colourPath(ERRORS[name]),
  probe(i) {
    return { ...onPage(vec(frames.p, i)),
      rgb: colourOf(current, current.values[i]).map((c) => Math.round(255 * c)) };
  },
  tool: () => onPage(tool.position),
  // Resolves once the current state has been drawn (a test waits for it).
  drawn: () => new Promise((resolve) => {
    requestRender();
    requestAnimationFrame(() => requestAnimationFrame(() => resolve(!dirty)));
  }),
};

start();
