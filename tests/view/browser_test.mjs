// The 3D view in a real browser (ctest view.browser, docs/view.md): runs a short
// simulation, opens its view.html in headless Chromium over the DevTools protocol and
// checks what a user would see: the page rendered (the tool path's colours where the
// page says frames are drawn, not a blank canvas), the time slider moves the tool (a
// real mouse click on it), and the console stayed free of errors. Screenshots and the
// measured figures are left in --work.
//   node browser_test.mjs --ppfc PPFC --chromium CHROMIUM --web apps/view/web --work DIR
//     [--run RUN_DIR]   the page of an existing run instead (e.g. the default run's, to
//                       measure its load time); PPFC is then not run
const wallStart = Date.now();
const phase = (what) => console.log(`     ${((Date.now() - wallStart) / 1000).toFixed(1)} s: ${what}`);
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import { createRequire } from 'node:module';
import path from 'node:path';
import zlib from 'node:zlib';

const args = Object.fromEntries(process.argv.slice(2).reduce((pairs, a, i, all) =>
  (a.startsWith('--') ? [...pairs, [a.slice(2), all[i + 1]]] : pairs), []));
for (const key of ['chromium', 'web', 'work', ...(args.run ? [] : ['ppfc'])]) {
  if (!args[key]) throw new Error(`missing --${key}`);
}
if (!fs.existsSync(args.chromium)) {
  throw new Error(`${args.chromium} not found: the browser test needs Chromium ` +
    '(scripts/install-deps.sh installs Debian\'s chromium)');
}
// ws comes from the lock file in apps/view/web (npm ci), like three.js.
const WebSocket = createRequire(path.join(path.resolve(args.web), 'package.json'))('ws');

const failures = [];
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
};

// ---- a short run of the default scenario
fs.rmSync(args.work, { recursive: true, force: true });
fs.mkdirSync(args.work, { recursive: true });
let run = args.run;
if (!run) {
  run = path.join(args.work, 'run');
  const sim = spawnSync(args.ppfc, ['simulate', '--duration', '4', '--no-timing', '--quiet',
    '--out', run], { encoding: 'utf8' });
  // Exit status 3: the path was not completed, as expected of 4 s.
  if (sim.status !== 0 && sim.status !== 3) throw new Error(`ppfc simulate failed:\n${sim.stderr}`);
  phase('ppfc simulate --duration 4 done');
}
const page = path.join(run, 'view.html');
const pageBytes = fs.statSync(page).size;

// ---- PNG (8-bit RGB/RGBA, not interlaced: what Chromium writes) to RGBA pixels
function decodePng(buffer) {
  let at = 8;
  let width = 0;
  let height = 0;
  let channels = 0;
  const idat = [];
  while (at < buffer.length) {
    const length = buffer.readUInt32BE(at);
    const type = buffer.toString('ascii', at + 4, at + 8);
    const body = buffer.subarray(at + 8, at + 8 + length);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      if (body[8] !== 8 || body[12] !== 0) throw new Error('unsupported PNG');
      channels = { 2: 3, 6: 4 }[body[9]];
    } else if (type === 'IDAT') {
      idat.push(body);
    }
    at += 12 + length;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const out = Buffer.alloc(width * height * 4);
  let previous = Buffer.alloc(stride);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const line = Buffer.from(raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1)));
    for (let x = 0; x < stride; ++x) {
      const a = x >= channels ? line[x - channels] : 0;
      const b = previous[x];
      const c = x >= channels ? previous[x - channels] : 0;
      const p = a + b - c;
      const pa = Math.abs(p - a);
      const pb = Math.abs(p - b);
      const pc = Math.abs(p - c);
      const predictor = [0, a, b, (a + b) >> 1,
        pa <= pb && pa <= pc ? a : pb <= pc ? b : c][filter];
      line[x] = (line[x] + predictor) & 255;
    }
    for (let x = 0; x < width; ++x) {
      for (let k = 0; k < 4; ++k) {
        out[4 * (y * width + x) + k] = k < channels ? line[x * channels + k] : 255;
      }
    }
    previous = line;
  }
  return { width, height, pixel: (x, y) => [...out.subarray(4 * (y * width + x), 4 * (y * width + x) + 3)] };
}

// CPU seconds (user + system) used so far by the browser's processes: the cost of the
// page, which the wall time on a loaded machine is not.
function browserCpuSeconds() {
  const tick = 100;  // USER_HZ on Linux
  let total = 0;
  const children = new Map();
  for (const pid of fs.readdirSync('/proc').filter((d) => /^\d+$/.test(d))) {
    try {
      const stat = fs.readFileSync(`/proc/${pid}/stat`, 'utf8');
      const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
      children.set(Number(pid), { parent: Number(fields[1]),
        cpu: (Number(fields[11]) + Number(fields[12])) / tick });
    } catch { /* the process ended meanwhile */ }
  }
  const inTree = (pid) => {
    for (let p = pid; p > 1; p = children.get(p)?.parent ?? 0) if (p === browser.pid) return true;
    return false;
  };
  for (const [pid, info] of children) if (inTree(pid)) total += info.cpu;
  return total;
}

// ---- Chromium and the DevTools protocol
const profile = path.join(args.work, 'profile');
const browser = spawn(args.chromium, ['--headless=new', '--no-sandbox', '--no-first-run',
  '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--remote-debugging-port=0',
  `--user-data-dir=${profile}`, '--window-size=900,620', 'about:blank'],
  { stdio: ['ignore', 'ignore', 'pipe'] });
const killer = setTimeout(() => { console.log('FAIL timed out'); browser.kill(); process.exit(1); },
  60000);
const endpoint = await new Promise((resolve, reject) => {
  let text = '';
  browser.stderr.on('data', (chunk) => {
    text += chunk;
    const m = text.match(/DevTools listening on (ws:\/\/\S+)/);
    if (m) resolve(m[1]);
  });
  browser.on('exit', (code) => reject(new Error(`chromium exited (${code}):\n${text}`)));
});
phase('chromium started');
const port = new URL(endpoint).port;
const targets = await (await fetch(`http://127.0.0.1:${port}/json/list`)).json();
const socket = new WebSocket(targets.find((t) => t.type === 'page').webSocketDebuggerUrl);
await new Promise((resolve) => socket.on('open', resolve));
let nextId = 1;
const pending = new Map();
const events = [];
const consoleErrors = [];
socket.on('message', (text) => {
  const m = JSON.parse(text);
  if (m.id && pending.has(m.id)) {
    const { resolve, reject } = pending.get(m.id);
    pending.delete(m.id);
    if (m.error) reject(new Error(JSON.stringify(m.error))); else resolve(m.result);
    return;
  }
  events.push(m);
  if (m.method === 'Runtime.exceptionThrown') {
    consoleErrors.push(m.params.exceptionDetails.exception?.description ?? m.params.exceptionDetails.text);
  } else if (m.method === 'Runtime.consoleAPICalled' && ['error', 'assert'].includes(m.params.type)) {
    consoleErrors.push(m.params.args.map((a) => a.value ?? a.description).join(' '));
  } else if (m.method === 'Log.entryAdded' && m.params.entry.level === 'error') {
    consoleErrors.push(m.params.entry.text);
  }
});
const send = (method, params = {}) => new Promise((resolve, reject) => {
  const id = nextId++;
  pending.set(id, { resolve, reject });
  socket.send(JSON.stringify({ id, method, params }));
});
const evaluate = async (expression) => {
  const r = await send('Runtime.evaluate', { expression, awaitPromise: true, returnByValue: true });
  if (r.exceptionDetails) throw new Error(`${expression}: ${r.exceptionDetails.text}`);
  return r.result.value;
};
const waitFor = async (method) => {
  for (let seen = 0; ; await new Promise((r) => setTimeout(r, 20))) {
    const hit = events.slice(seen).find((e) => e.method === method);
    if (hit) return hit;
    seen = events.length;
  }
};
const screenshot = async (name) => {
  const { data } = await send('Page.captureScreenshot', { format: 'png' });
  const bytes = Buffer.from(data, 'base64');
  fs.writeFileSync(path.join(args.work, name), bytes);
  return decodePng(bytes);
};

await send('Page.enable');
await send('Runtime.enable');
await send('Log.enable');
await send('Performance.enable');
await send('Emulation.setDeviceMetricsOverride',
  { width: 900, height: 620, deviceScaleFactor: 1, mobile: false });
// The browser's own start first: headless Chromium starts its GPU process and SwiftShader
// at the first WebGL context of the session, about 1 s at idle whatever the page. A user
// opens view.html in a browser that is already running, so an empty page creates one
// WebGL context before the measured navigation (docs/view.md, load time).
const warmed = Date.now();
await send('Page.navigate', { url: 'data:text/html,<canvas id="c"></canvas>' });
await waitFor('Page.loadEventFired');
const firstContextMs = await evaluate(`(() => { const t = performance.now();
  const gl = document.getElementById('c').getContext('webgl2');
  gl.clearColor(1, 1, 1, 1); gl.clear(gl.COLOR_BUFFER_BIT); gl.finish();
  return Math.round(performance.now() - t); })()`);
const warmMs = Date.now() - warmed;
events.length = 0;  // waitFor below must not see the empty page's load event
phase(`browser warmed: first WebGL context ${firstContextMs} ms (GPU process start)`);

const startTime = 1.0;
const opened = Date.now();
await send('Page.navigate', { url: `file://${path.resolve(page)}#t=${startTime}&error=axis` });
await waitFor('Page.loadEventFired');
await evaluate('window.ppfcView.drawn()');
const loadMs = Date.now() - opened;
const loadCpu = browserCpuSeconds();
phase('page loaded and drawn');
// The page's own marks (view.js): data parsed, scene built, first drawing done.
// The main thread's busy time (CPU, not wall: the machine may be loaded) until then.
const metrics = Object.fromEntries((await send('Performance.getMetrics')).metrics
  .map((m) => [m.name, m.value]));
const marks = await evaluate(`Object.fromEntries(performance.getEntriesByType('mark')
  .map((m) => [m.name, Math.round(m.startTime)]))`);

// ---- the page rendered: the tool path's colours where its frames are drawn
const count = await evaluate('window.ppfcView.count');
const canvas = await evaluate(`(() => { const r = document.querySelector('#scene canvas')
  .getBoundingClientRect(); return { x: r.left, y: r.top, w: r.width, h: r.height }; })()`);
// Each probe point's expected colours: its own and those of the frames drawn within 3 px
// of it (consecutive periods lie less than a pixel apart and may differ in colour).
function pathColoursFound(shot, all, step) {
  let visible = 0;
  let found = 0;
  const colours = new Set();
  for (let i = 0; i < all.length; i += step) {
    const p = all[i];
    if (!p.visible || p.x < canvas.x + 3 || p.y < canvas.y + 3 || p.x > canvas.x + canvas.w - 4 ||
        p.y > canvas.y + canvas.h - 4) continue;
    ++visible;
    colours.add(p.rgb.map((c) => c >> 5).join());
    const expected = all.filter((q) => Math.hypot(q.x - p.x, q.y - p.y) <= 3).map((q) => q.rgb);
    let best = Infinity;
    for (let dy = -2; dy <= 2; ++dy) {
      for (let dx = -2; dx <= 2; ++dx) {
        const px = shot.pixel(Math.round(p.x) + dx, Math.round(p.y) + dy);
        for (const rgb of expected) best = Math.min(best, Math.hypot(...px.map((c, k) => c - rgb[k])));
      }
    }
    if (best <= 24) ++found;
  }
  return { visible, found, colours: colours.size };
}
const shotA = await screenshot('view_t1.png');
let nonWhite = 0;
let samples = 0;
for (let y = canvas.y; y < canvas.y + canvas.h; y += 7) {
  for (let x = canvas.x; x < canvas.x + canvas.w; x += 7) {
    ++samples;
    if (shotA.pixel(Math.round(x), Math.round(y)).some((c) => c < 235)) ++nonWhite;
  }
}
check(nonWhite > 0.3 * samples, `canvas not blank: ${(100 * nonWhite / samples).toFixed(0)} % ` +
  'of sampled pixels are not background (> 30 %)');
// The colours with the glyphs and the (translucent) robot switched off by their boxes,
// which cross the path in some views.
const toggle = (id) => evaluate(`document.getElementById('${id}').click()`);
await toggle('show-glyphs');
await toggle('show-robot');
await evaluate('window.ppfcView.drawn()');
const probes = await evaluate(`Array.from({ length: window.ppfcView.count },
  (_, i) => window.ppfcView.probe(i))`);
const step = Math.max(1, Math.floor(count / 60));  // about 60 probe points
const shotPath = await screenshot('view_t1_path.png');
const seen = pathColoursFound(shotPath, probes, step);
check(seen.visible >= 30 && seen.found >= 0.8 * seen.visible && seen.colours >= 3,
  `tool path drawn in its colours: ${seen.found} of ${seen.visible} visible probe points ` +
  `show their scale colour (>= 80 %), ${seen.colours} distinct colours (>= 3)`);
// A wrong colour must not be found everywhere (the check can fail): the same points
// with the colours mirrored.
const mirrored = probes.map((p) => ({ ...p, rgb: p.rgb.map((c) => 255 - c) }));
const control = pathColoursFound(shotPath, mirrored, step);
check(control.found < 0.2 * control.visible,
  `control: mirrored colours found at only ${control.found} of ${control.visible} points`);
await toggle('show-glyphs');
await toggle('show-robot');

// ---- the slider moves the tool: a mouse click at 80 % of the slider's track
const frameA = await evaluate('window.ppfcView.frame()');
const toolA = await evaluate('window.ppfcView.tool()');
const slider = await evaluate(`(() => { const r = document.getElementById('time')
  .getBoundingClientRect(); return { x: r.left, y: r.top, w: r.width, h: r.height }; })()`);
const click = { x: slider.x + 0.8 * slider.w, y: slider.y + slider.h / 2 };
for (const type of ['mousePressed', 'mouseReleased']) {
  await send('Input.dispatchMouseEvent', { type, ...click, button: 'left', clickCount: 1 });
}
await evaluate('window.ppfcView.drawn()');
const frameB = await evaluate('window.ppfcView.frame()');
const toolB = await evaluate('window.ppfcView.tool()');
const shotB = await screenshot('view_slider.png');
check(frameA === await evaluate(`window.ppfcView.frameAt(${startTime})`) &&
  Math.abs(frameB - 0.8 * (count - 1)) <= 0.03 * count,
  `slider: frame ${frameA} (t = ${startTime} s from the URL) -> ${frameB} after the click ` +
  `(expected ${Math.round(0.8 * (count - 1))} +- 3 %)`);
const moved = Math.hypot(toolB.x - toolA.x, toolB.y - toolA.y);
check(moved > 15, `the tool moved ${moved.toFixed(0)} px on the page (> 15)`);
// The pixels around the tool changed (the marker and the arm are drawn anew there).
let changed = 0;
let compared = 0;
for (const t of [toolA, toolB]) {
  for (let dy = -12; dy <= 12; dy += 2) {
    for (let dx = -12; dx <= 12; dx += 2) {
      const x = Math.round(t.x) + dx;
      const y = Math.round(t.y) + dy;
      ++compared;
      const a = shotA.pixel(x, y);
      const b = shotB.pixel(x, y);
      if (Math.hypot(...a.map((c, k) => c - b[k])) > 30) ++changed;
    }
  }
}
check(changed > 0.1 * compared,
  `pixels around the tool changed between the screenshots: ${changed} of ${compared} (> 10 %)`);

phase('checks done');
// ---- the load time is reported: the page's own mark of its first drawing, relative to
// navigation. Only a generous bound (a hung page, not a slow machine): the CI machine is
// shared, and its load decides the wall time (docs/view.md, load time).
const firstDrawingMs = marks['ppfc-first-drawing'];
check(Number.isFinite(firstDrawingMs) && firstDrawingMs > 0 && firstDrawingMs < 45000,
  `navigation to first drawing reported: ${firstDrawingMs} ms (page mark ppfc-first-drawing; ` +
  'bound 45 s, not a speed test)');

// ---- the console
check(consoleErrors.length === 0, `console errors: ${consoleErrors.length}` +
  (consoleErrors.length ? `\n  ${consoleErrors.join('\n  ')}` : ''));

console.log(`view.html ${(pageBytes / 1e6).toFixed(2)} MB, ${count} frames; loaded and drawn in ` +
  `${loadMs} ms (navigation to first drawing, software WebGL, browser warmed in ${warmMs} ms), ` +
  `browser CPU ${loadCpu.toFixed(2)} s to then; page marks [ms]: ` +
  JSON.stringify(marks) + `; main-thread task time ${(1e3 * metrics.TaskDuration).toFixed(0)} ms ` +
  `(script ${(1e3 * metrics.ScriptDuration).toFixed(0)} ms); load average ` +
  os.loadavg().map((x) => x.toFixed(2)).join(', '));
clearTimeout(killer);
socket.close();
browser.kill();
process.exit(failures.length === 0 ? 0 : 1);
