// End-to-end test of `sslplan view` in headless Chromium, driven over the DevTools protocol
// with Node's own WebSocket (no npm packages). Run by scripts/test-browser.sh:
//   node --experimental-websocket scripts/browser-test.mjs DEVTOOLS_PORT VIEW_URL TRACE SCREENSHOT
// Checks: the first frame arrives; after a seek, the frame shown is the trace's line of that
// index (robot positions to 1 mm); the canvas pixel at each robot's position (computed
// here from the page's view transform) has the robot's team colour; the obstacles layer
// draws the trace's obstacles in their colours. Measures the draw rate
// over 10 s of replay with 32 robots and the stream's bytes per second, and saves a
// screenshot.
import { readFileSync, writeFileSync } from "node:fs";

const [devtoolsPort, viewUrl, tracePath, shotPath] = process.argv.slice(2);
const fail = (msg) => { console.error(`browser test: FAIL: ${msg}`); process.exit(1); };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function pageSocketUrl() {
  for (let i = 0; i < 100; i++) {
    try {
      const list = await (await fetch(`http://127.0.0.1:${devtoolsPort}/json/list`)).json();
      const page = list.find((t) => t.type === "page");
      if (page) return page.webSocketDebuggerUrl;
    } catch { /* not up yet */ }
    await sleep(200);
  }
  fail("chromium's DevTools endpoint did not come up");
}

const ws = new WebSocket(await pageSocketUrl());
await new Promise((ok, err) => { ws.onopen = ok; ws.onerror = () => err(new Error("devtools socket")); });
let nextId = 1;
const pending = new Map();
ws.onmessage = (ev) => {
  const m = JSON.parse(ev.data);
  if (m.id && pending.has(m.id)) { pending.get(m.id)(m); pending.delete(m.id); }
};
const call = (method, params = {}) => new Promise((ok) => {
  const id = nextId++;
  pending.set(id, ok);
  ws.send(JSON.stringify({ id, method, params }));
});
async function evaluate(expr) {
  const r = await call("Runtime.evaluate", { expression: expr, awaitPromise: true, returnByValue: true });
  if (r.result.exceptionDetails) fail(`page error: ${JSON.stringify(r.result.exceptionDetails)}`);
  return r.result.result.value;
}
async function until(expr, what, ms = 20000) {
  for (let t = 0; t < ms; t += 100) {
    if (await evaluate(expr)) return;
    await sleep(100);
  }
  fail(`timed out waiting for ${what}`);
}

await call("Page.enable");
await call("Emulation.setDeviceMetricsOverride", { width: 1280, height: 860, deviceScaleFactor: 1, mobile: false });
await call("Page.navigate", { url: viewUrl });
await until("!!(window.sslplanView && sslplanView.state.frame && sslplanView.state.field)", "the first frame");

const trace = readFileSync(tracePath, "utf8").split("\n").filter((l) => l.trim()).map((l) => JSON.parse(l));
const robots = trace[0].robots.length;

// 1. Draw rate and stream size over 10 s of replay from the start, one trace line per frame
//    at 60 Hz (100 Hz trace at speed 0.6), with the obstacles layer on.
await evaluate(`document.getElementById("l-obst").checked = true; document.getElementById("l-obst").dispatchEvent(new Event("change", { bubbles: true })); sslplanView.send({cmd:"speed",x:0.6}); sslplanView.send({cmd:"seek",index:0}); sslplanView.send({cmd:"play"}); true`);
await sleep(300);
const m = await evaluate(`(async () => {
  const s = sslplanView.state, b0 = s.bytes, t0 = s.textBytes, f0 = s.frames, start = performance.now();
  const draw = await sslplanView.measure(10);
  const secs = (performance.now() - start) / 1000;
  return { ...draw, stream_fps: (s.frames - f0) / secs, bytes_per_s: (s.bytes - b0) / secs,
           json_bytes_per_s: (s.textBytes - t0) / secs };
})()`);

// 2. Seek to a frame in the middle and pause: the frame shown is that trace line.
const index = Math.min(trace.length - 1, 120);
await evaluate(`sslplanView.send({cmd:"pause"}); sslplanView.send({cmd:"seek",index:${index}}); true`);
await until(`sslplanView.state.frame.index === ${index} && !sslplanView.state.frame.playing`, "the seek");
await sleep(300);
const shown = await evaluate(`(() => {
  const s = sslplanView.state, c = document.getElementById("field");
  return { frame: s.frame, view: s.view, w: c.width, h: c.height,
           rect: c.getBoundingClientRect().toJSON() };
})()`);
const line = trace[index];
if (shown.frame.robots.length !== line.robots.length) fail("robot count differs from the trace");
const colour = { own: [0x2f, 0x6b, 0xff], opponent: [0xff, 0xd4, 0x00] };
const team = { own: "blue", opponent: "yellow" };
let checked = 0;
for (const [i, r] of line.robots.entries()) {
  const f = shown.frame.robots[i];
  if (f.team !== team[r.team] || f.id !== r.id) fail(`robot ${i} is ${f.team} ${f.id}, the trace has ${r.team} ${r.id}`);
  for (const k of [0, 1]) {
    if (Math.abs(f.pos[k] - r.pos[k]) > 0.0006) fail(`robot ${r.team} ${r.id} at ${f.pos}, the trace has ${r.pos}`);
  }
  // Skip robots touching another: their circles overlap and either may be on top.
  const near = line.robots.some((o, j) => j !== i && Math.hypot(o.pos[0] - r.pos[0], o.pos[1] - r.pos[1]) < 0.2);
  if (near) continue;
  // Screen position from the view transform (y up in the world, down on the canvas).
  const v = shown.view;
  const px = Math.round(shown.w / 2 + (r.pos[0] - v.cx) * v.scale);
  const py = Math.round(shown.h / 2 - (r.pos[1] - v.cy) * v.scale);
  const rgb = await evaluate(`Array.from(document.getElementById("field").getContext("2d").getImageData(${px}, ${py}, 1, 1).data)`);
  const want = colour[r.team];
  if (want.some((c, k) => Math.abs(c - rgb[k]) > 8)) {
    fail(`pixel at robot ${r.team} ${r.id} (${px}, ${py}) is ${rgb.slice(0, 3)}, want ${want}`);
  }
  checked++;
}
if (checked < 8) fail(`only ${checked} robots could be checked`);

// 3. The obstacles layer: the frame carries the trace line's obstacles, and at points inside
//    exactly one obstacle (away from robots, plans off) the pixel with the layer on is the
//    obstacle's colour blended over the pixel with the layer off.
if (JSON.stringify(shown.frame.obstacles || []) !== JSON.stringify(line.obstacles || [])) fail("obstacles differ from the trace");
if (!(line.obstacles || []).length) fail("the trace line has no obstacles");
const fill = await evaluate("sslplanView.obstacleFill");
const v = shown.view, eps = 3 / v.scale;
const segDist = (p, a, b) => {
  const d = [b[0] - a[0], b[1] - a[1]], l2 = d[0] * d[0] + d[1] * d[1];
  const u = l2 > 0 ? Math.max(0, Math.min(1, ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2)) : 0;
  return Math.hypot(p[0] - a[0] - u * d[0], p[1] - a[1] - u * d[1]);
};
// Signed distance to each obstacle's region (negative inside), written here from the format.
const inside = (o, p) => {
  const s = o.shape;
  if (s.circle) return Math.hypot(p[0] - s.circle[0], p[1] - s.circle[1]) - s.circle[2];
  if (s.capsule) { const [ax, ay, bx, by, r] = s.capsule; return segDist(p, [ax, ay], [bx, by]) - r; }
  const [x0, y0, x1, y1] = s.rect || s.outside;
  const dx = Math.max(x0 - p[0], 0, p[0] - x1), dy = Math.max(y0 - p[1], 0, p[1] - y1);
  const inRect = dx === 0 && dy === 0;
  if (s.outside) return inRect ? Math.min(p[0] - x0, x1 - p[0], p[1] - y0, y1 - p[1]) : -Math.hypot(dx, dy);
  return (inRect ? 0 : Math.hypot(dx, dy)) - s.rect[4];
};
const candidates = [];
for (const o of line.obstacles) {
  const s = o.shape;
  if (s.circle) for (let k = 0; k < 12; k++) {
    const a = (k * Math.PI) / 6;
    candidates.push([s.circle[0] + 0.8 * s.circle[2] * Math.cos(a), s.circle[1] + 0.8 * s.circle[2] * Math.sin(a)]);
  }
  if (s.rect) candidates.push([(s.rect[0] + s.rect[2]) / 2 + 0.05, (s.rect[1] + s.rect[3]) / 2 + 0.05]);
  if (s.capsule) candidates.push([(s.capsule[0] + s.capsule[2]) / 2, (s.capsule[1] + s.capsule[3]) / 2 + 0.5 * s.capsule[4]]);
}
const usable = candidates.filter((p) => {
  const d = line.obstacles.map((o) => inside(o, p));
  const hits = d.filter((x) => x < -eps).length, edges = d.filter((x) => Math.abs(x) <= eps).length;
  // Off the robots' bodies and their id labels (drawn up and right of the body).
  const nearRobot = line.robots.some((r) => {
    const dx = p[0] - r.pos[0], dy = p[1] - r.pos[1];
    return Math.hypot(dx, dy) < 0.12 || (dx > 0.03 && dx < 0.45 && dy > 0.03 && dy < 0.3);
  });
  const nearBall = line.ball && Math.hypot(line.ball.pos[0] - p[0], line.ball.pos[1] - p[1]) < 0.1;
  return hits === 1 && edges === 0 && !nearRobot && !nearBall;
}).slice(0, 12);
if (usable.length < 3) fail(`only ${usable.length} obstacle points could be checked`);
const pixels = async (layer) => {
  await evaluate(`(() => { const $ = (i) => document.getElementById(i);
    $("l-traj").checked = false; $("l-events").checked = false; $("l-obst").checked = ${layer};
    // As a click would: the page draws again only when something changed.
    $("l-obst").dispatchEvent(new Event("change", { bubbles: true })); return true; })()`);
  await sleep(200);
  const pts = usable.map((p) => [Math.round(shown.w / 2 + (p[0] - v.cx) * v.scale), Math.round(shown.h / 2 - (p[1] - v.cy) * v.scale)]);
  return await evaluate(`(() => { const g = document.getElementById("field").getContext("2d");
    return ${JSON.stringify(pts)}.map(([x, y]) => Array.from(g.getImageData(x, y, 1, 1).data)); })()`);
};
const off = await pixels(false), on = await pixels(true);
for (const [i, p] of usable.entries()) {
  const o = line.obstacles.find((q) => inside(q, p) < -eps);
  const [r, g, b, a] = fill[o.kind] || fill.other;
  const want = [r, g, b].map((c, k) => a * c + (1 - a) * off[i][k]);
  if (want.some((c, k) => Math.abs(c - on[i][k]) > 4)) {
    fail(`obstacle ${o.kind} at ${p.map((x) => x.toFixed(3))}: pixel ${on[i].slice(0, 3)}, want ${want.map(Math.round)} over ${off[i].slice(0, 3)}`);
  }
}
const obstacles_checked = usable.length;
await evaluate(`document.getElementById("l-traj").checked = true; document.getElementById("l-events").checked = true;
  document.getElementById("l-traj").dispatchEvent(new Event("change", { bubbles: true })); true`);
await sleep(200);

// 4. The screenshot for the README (obstacles layer on).
const shot = await call("Page.captureScreenshot", { format: "png" });
writeFileSync(shotPath, Buffer.from(shot.result.data, "base64"));

console.log(JSON.stringify({ robots, pixels_checked: checked, obstacles_checked, draw_fps: +m.fps.toFixed(1),
  draw_median_interval_ms: +m.median_ms.toFixed(2), draw_seconds: +m.seconds.toFixed(1), drawn_per_s: +(m.drawn / m.seconds).toFixed(1),
  draw_js_ms_median: +m.draw_ms_median.toFixed(2), draw_js_ms_p99: +m.draw_ms_p99.toFixed(2),
  stream_fps: +m.stream_fps.toFixed(1), stream_bytes_per_s: Math.round(m.bytes_per_s),
  stream_json_bytes_per_s: Math.round(m.json_bytes_per_s) }));
ws.close();
process.exit(0);
