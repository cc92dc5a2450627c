// sslplan view: draws the frames the server streams (format: crates/view/src/frame.rs).
// World coordinates are metres, field centre at the origin, x along the length, y up.

const ROBOT_RADIUS = 0.09;
const BALL_RADIUS = 0.0215;
const TEAM_COLOUR = { blue: "#2f6bff", yellow: "#ffd400" };
const SAFETY_COLOUR = { free: null, reduce_speed: "#ff9f1a", emergency_brake: "#ff2d2d" };
// Obstacles by kind (frame.rs, TraceObstacleKind): red, green, blue, alpha.
const OBSTACLE_FILL = {
  border: [0, 0, 0, 0.35], defense_area: [255, 60, 170, 0.3], zone: [255, 60, 170, 0.3],
  own: [120, 190, 255, 0.3], opponent: [255, 70, 70, 0.35], ball: [255, 150, 0, 0.4], other: [255, 255, 255, 0.3],
};

const canvas = document.getElementById("field");
const ctx = canvas.getContext("2d", { alpha: false });
const $ = (id) => document.getElementById(id);

const state = {
  hello: null, field: null, frame: null, heatmap: null, events: [], eventsRun: -1,
  frames: 0, received: [], draws: [], selected: null, bytes: 0, textBytes: 0, drawMs: [],
  view: { scale: 50, cx: 0, cy: 0, fitted: false }, fieldCache: null, heatCache: null,
};

// ---- the stream --------------------------------------------------------------------
let socket = null;
let queue = Promise.resolve();

async function decode(data) {
  if (typeof data === "string") return data;
  const stream = new Blob([data]).stream().pipeThrough(new DecompressionStream("deflate-raw"));
  return await new Response(stream).text();
}

function connect() {
  socket = new WebSocket(`ws://${location.host}/ws?deflate=1`);
  socket.binaryType = "arraybuffer";
  socket.onmessage = (ev) => {
    state.bytes += typeof ev.data === "string" ? ev.data.length : ev.data.byteLength;
    queue = queue.then(() => decode(ev.data))
      .then((text) => { state.textBytes += text.length; receive(JSON.parse(text)); })
      .catch((e) => console.error("sslplan view: bad message", e));
  };
  socket.onopen = () => {
    // A layer named in the address (?heatmap=s_rgoal) is on from the start.
    const q = new URLSearchParams(location.search), heat = q.get("heatmap");
    if (q.get("obstacles") === "1") $("l-obst").checked = true;
    if (heat) { $("l-heat").value = heat; send({ cmd: "heatmap", score: heat }); }
  };
  socket.onclose = () => { setStatus("disconnected; retrying"); setTimeout(connect, 1000); };
}

function send(cmd) {
  if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(cmd));
}

function receive(msg) {
  dirty = true;
  switch (msg.type) {
    case "hello": state.hello = msg; setupTimeline(msg.timeline); break;
    case "field": state.field = msg; state.fieldCache = null; if (!state.view.fitted) fit(); break;
    case "heatmap": state.heatmap = msg; state.heatCache = null; break;
    case "frame": {
      if (msg.run !== state.eventsRun) { state.events = []; state.eventsRun = msg.run; }
      for (const e of msg.events) state.events.push({ ...e, t: msg.t });
      state.frame = msg;
      state.frames += 1;
      state.received.push(performance.now());
      syncControls(msg);
      break;
    }
  }
}

// ---- coordinates -------------------------------------------------------------------
function toScreen(x, y) {
  const v = state.view;
  return [canvas.width / 2 + (x - v.cx) * v.scale, canvas.height / 2 - (y - v.cy) * v.scale];
}
function toWorld(px, py) {
  const v = state.view;
  return [(px - canvas.width / 2) / v.scale + v.cx, -(py - canvas.height / 2) / v.scale + v.cy];
}
function fit() {
  const f = state.field;
  if (!f) return;
  const w = f.length + 2 * f.boundary_width, h = f.width + 2 * f.boundary_width;
  state.view = { scale: Math.min(canvas.width / w, canvas.height / h) * 0.98, cx: 0, cy: 0, fitted: true };
  state.fieldCache = null; state.heatCache = null;
}
function resize() {
  const r = canvas.getBoundingClientRect();
  const dpr = window.devicePixelRatio || 1;
  canvas.width = Math.max(1, Math.round(r.width * dpr));
  canvas.height = Math.max(1, Math.round(r.height * dpr));
  if (state.field) fit();
}

// ---- drawing -----------------------------------------------------------------------
function drawFieldTo(g) {
  const f = state.field, L = f.length / 2, W = f.width / 2, b = f.boundary_width;
  g.fillStyle = "#0f6b2f";
  g.fillRect(0, 0, g.canvas.width, g.canvas.height);
  const rect = (x0, y0, x1, y1) => {
    const [a, c] = [toScreen(x0, y1), toScreen(x1, y0)];
    g.strokeRect(a[0], a[1], c[0] - a[0], c[1] - a[1]);
  };
  g.fillStyle = "#0c5a27";
  const [o0, o1] = [toScreen(-L - b, W + b), toScreen(L + b, -W - b)];
  g.fillRect(o0[0], o0[1], o1[0] - o0[0], o1[1] - o0[1]);
  g.fillStyle = "#0f6b2f";
  const [p0, p1] = [toScreen(-L, W), toScreen(L, -W)];
  g.fillRect(p0[0], p0[1], p1[0] - p0[0], p1[1] - p0[1]);
  g.strokeStyle = "#ffffff"; g.lineWidth = Math.max(1, 0.01 * state.view.scale);
  rect(-L, -W, L, W);
  g.beginPath(); const m0 = toScreen(0, W), m1 = toScreen(0, -W);
  g.moveTo(m0[0], m0[1]); g.lineTo(m1[0], m1[1]); g.moveTo(...toScreen(-L, 0)); g.lineTo(...toScreen(L, 0));
  g.stroke();
  g.beginPath(); const c = toScreen(0, 0);
  g.arc(c[0], c[1], f.center_circle_radius * state.view.scale, 0, 2 * Math.PI); g.stroke();
  const dd = f.defense_area_depth, dw = f.defense_area_width / 2;
  rect(-L, -dw, -L + dd, dw); rect(L - dd, -dw, L, dw);
  g.strokeStyle = "#000000"; g.lineWidth = Math.max(1, 0.02 * state.view.scale);
  const gw = f.goal_width / 2, gd = f.goal_depth;
  for (const s of [-1, 1]) {
    g.beginPath(); g.moveTo(...toScreen(s * L, gw)); g.lineTo(...toScreen(s * (L + gd), gw));
    g.lineTo(...toScreen(s * (L + gd), -gw)); g.lineTo(...toScreen(s * L, -gw)); g.stroke();
  }
}

function cached(key, draw) {
  if (state[key] && state[key].width === canvas.width && state[key].height === canvas.height) return state[key];
  const c = new OffscreenCanvas(canvas.width, canvas.height);
  draw(c.getContext("2d"));
  state[key] = c;
  return c;
}

function drawHeatmapTo(g) {
  const h = state.heatmap;
  const img = new ImageData(h.nx, h.ny);
  for (let iy = 0; iy < h.ny; iy++) for (let ix = 0; ix < h.nx; ix++) {
    const v = h.values[iy * h.nx + ix], k = 4 * ((h.ny - 1 - iy) * h.nx + ix);
    // 0 transparent, through red to yellow at 1.
    img.data[k] = 255; img.data[k + 1] = 230 * v; img.data[k + 2] = 40 * v; img.data[k + 3] = 30 + 190 * v;
  }
  const small = new OffscreenCanvas(h.nx, h.ny);
  small.getContext("2d").putImageData(img, 0, 0);
  const [a] = [toScreen(h.origin[0] - h.cell / 2, h.origin[1] + (h.ny - 0.5) * h.cell)];
  g.imageSmoothingEnabled = false;
  g.drawImage(small, a[0], a[1], h.nx * h.cell * state.view.scale, h.ny * h.cell * state.view.scale);
}

// The obstacles at the frame's time: circles, rounded rectangles, capsules and the
// outside of the field border, each filled once (overlaps show darker).
function drawObstacles(f) {
  const s = state.view.scale;
  for (const o of f.obstacles || []) {
    const c = OBSTACLE_FILL[o.kind] || OBSTACLE_FILL.other, rgba = `rgba(${c[0]},${c[1]},${c[2]},${c[3]})`;
    const sh = o.shape;
    ctx.beginPath();
    if (sh.circle) {
      const [x, y, r] = sh.circle, p = toScreen(x, y);
      ctx.arc(p[0], p[1], r * s, 0, 2 * Math.PI);
      ctx.fillStyle = rgba; ctx.fill();
    } else if (sh.rect) {
      const [x0, y0, x1, y1, m] = sh.rect, a = toScreen(x0 - m, y1 + m), b = toScreen(x1 + m, y0 - m);
      ctx.roundRect(a[0], a[1], b[0] - a[0], b[1] - a[1], m * s);
      ctx.fillStyle = rgba; ctx.fill();
    } else if (sh.capsule) {
      const [ax, ay, bx, by, r] = sh.capsule;
      ctx.moveTo(...toScreen(ax, ay)); ctx.lineTo(...toScreen(bx, by));
      ctx.lineCap = "round"; ctx.lineWidth = 2 * r * s; ctx.strokeStyle = rgba; ctx.stroke(); ctx.lineCap = "butt";
    } else if (sh.outside) {
      const [x0, y0, x1, y1] = sh.outside, a = toScreen(x0, y1), b = toScreen(x1, y0);
      ctx.rect(0, 0, canvas.width, canvas.height); ctx.rect(a[0], a[1], b[0] - a[0], b[1] - a[1]);
      ctx.fillStyle = rgba; ctx.fill("evenodd");
    }
  }
}

// Time along a trajectory as a colour: 0 s white-green, 2 s and later deep violet.
function timeColour(t) {
  const u = Math.min(1, t / 2);
  return `hsl(${Math.round(150 + 140 * u)},90%,${Math.round(70 - 25 * u)}%)`;
}

function drawPlans(f) {
  const s = state.view.scale;
  ctx.lineWidth = Math.max(1.5, 0.02 * s);
  for (const r of f.robots) {
    const p = r.plan;
    if (!p) continue;
    const tr = p.traj;
    for (let k = 3; k + 2 < tr.length; k += 3) {
      ctx.strokeStyle = timeColour(0.5 * (tr[k - 3] + tr[k]));
      ctx.beginPath(); ctx.moveTo(...toScreen(tr[k - 2], tr[k - 1])); ctx.lineTo(...toScreen(tr[k + 1], tr[k + 2]));
      ctx.stroke();
    }
    const d = toScreen(p.dest[0], p.dest[1]), q = 0.06 * s;
    ctx.strokeStyle = TEAM_COLOUR[r.team];
    ctx.beginPath(); ctx.moveTo(d[0] - q, d[1] - q); ctx.lineTo(d[0] + q, d[1] + q);
    ctx.moveTo(d[0] - q, d[1] + q); ctx.lineTo(d[0] + q, d[1] - q); ctx.stroke();
    if (p.idest) {
      const i = toScreen(p.idest[0], p.idest[1]);
      ctx.strokeStyle = "#ff66cc"; ctx.beginPath(); ctx.arc(i[0], i[1], 0.04 * s, 0, 2 * Math.PI); ctx.stroke();
    }
  }
}

function drawRobots(f) {
  const s = state.view.scale, r0 = ROBOT_RADIUS * s;
  ctx.font = `${Math.max(9, Math.round(0.12 * s))}px sans-serif`;
  for (const r of f.robots) {
    const [x, y] = toScreen(r.pos[0], r.pos[1]);
    ctx.fillStyle = TEAM_COLOUR[r.team];
    ctx.beginPath(); ctx.arc(x, y, r0, 0, 2 * Math.PI); ctx.fill();
    const warn = r.plan && SAFETY_COLOUR[r.plan.safety];
    ctx.lineWidth = Math.max(1.5, 0.015 * s);
    ctx.strokeStyle = warn || "#111"; ctx.stroke();
    // Orientation: a stroke from half the radius to the rim (the centre keeps the team colour).
    ctx.strokeStyle = "#111"; ctx.beginPath();
    ctx.moveTo(x + 0.5 * r0 * Math.cos(r.o), y - 0.5 * r0 * Math.sin(r.o));
    ctx.lineTo(x + r0 * Math.cos(r.o), y - r0 * Math.sin(r.o)); ctx.stroke();
    ctx.fillStyle = "#fff"; ctx.fillText(String(r.id), x + r0, y - r0);
    if (state.selected && state.selected.team === r.team && state.selected.id === r.id) {
      ctx.strokeStyle = "#fff"; ctx.beginPath(); ctx.arc(x, y, r0 * 1.5, 0, 2 * Math.PI); ctx.stroke();
    }
  }
  if (f.ball) {
    const [x, y] = toScreen(f.ball[0], f.ball[1]);
    ctx.fillStyle = "#ff7b00"; ctx.beginPath(); ctx.arc(x, y, Math.max(2, BALL_RADIUS * s), 0, 2 * Math.PI); ctx.fill();
  }
}

function drawEvents() {
  const s = state.view.scale;
  ctx.lineWidth = 2;
  for (const e of state.events) {
    const [x, y] = toScreen(e.pos[0], e.pos[1]);
    ctx.strokeStyle = e.crash ? "#ff2d2d" : "#ffffff";
    ctx.beginPath(); ctx.arc(x, y, (e.crash ? 0.2 : 0.14) * s, 0, 2 * Math.PI); ctx.stroke();
  }
}

// The canvas is drawn again only when something changed: a message arrived, or the user
// did something (pan, zoom, click, a layer switched, a resize). A browser on the same
// machine as a control loop then takes no more of the cores than the frames need.
let dirty = true, drawCount = 0;
const markDirty = () => { dirty = true; };
for (const e of ["pointerdown", "pointermove", "pointerup", "wheel", "input", "change", "keydown", "click"])
  window.addEventListener(e, markDirty, { capture: true, passive: true });
window.addEventListener("resize", markDirty);

function draw(now) {
  if (dirty) {
    dirty = false;
    drawCount += 1;
    const t0 = performance.now();
    drawOnce(now);
    state.drawMs.push(performance.now() - t0);
    if (state.drawMs.length > 600) state.drawMs.shift();
  }
  requestAnimationFrame(draw);
}

function drawOnce(now) {
  state.draws.push(now);
  while (state.draws.length && now - state.draws[0] > 1000) state.draws.shift();
  while (state.received.length && now - state.received[0] > 1000) state.received.shift();
  if (!state.field) { ctx.fillStyle = "#1b1b1b"; ctx.fillRect(0, 0, canvas.width, canvas.height); }
  else ctx.drawImage(cached("fieldCache", drawFieldTo), 0, 0);
  const f = state.frame;
  if (state.heatmap && $("l-heat").value) {
    ctx.drawImage(cached("heatCache", drawHeatmapTo), 0, 0);
    if (state.heatmap.best) {
      const [x, y] = toScreen(...state.heatmap.best);
      ctx.strokeStyle = "#fff"; ctx.lineWidth = 2; ctx.strokeRect(x - 6, y - 6, 12, 12);
    }
  }
  if (f) {
    if ($("l-obst").checked) drawObstacles(f);
    if ($("l-traj").checked) drawPlans(f);
    drawRobots(f);
    if ($("l-events").checked) drawEvents();
    status(f);
  }
}

// ---- status, details, controls -----------------------------------------------------
function setStatus(text) { $("status").textContent = text; }

function status(f) {
  const ms = f.robots.filter((r) => r.plan).map((r) => r.plan.ms);
  const avg = ms.length ? ms.reduce((a, b) => a + b, 0) / ms.length : 0;
  const slow = f.robots.filter((r) => r.plan && r.plan.safety === "reduce_speed").length;
  const brake = f.robots.filter((r) => r.plan && r.plan.safety === "emergency_brake").length;
  const crashes = state.events.filter((e) => e.crash).length;
  setStatus(`run ${f.run}  t ${f.t.toFixed(2)} s  draw ${state.draws.length} fps  stream ${state.received.length} fps  ` +
    `planning avg ${avg.toFixed(3)} max ${(ms.length ? Math.max(...ms) : 0).toFixed(3)} ms  ` +
    `safety: ${slow} slow, ${brake} brake  contacts ${state.events.length - crashes}, crashes ${crashes}`);
  if (state.selected) details(f);
}

function details(f) {
  const r = f.robots.find((q) => q.team === state.selected.team && q.id === state.selected.id);
  const box = $("details");
  if (!r) { box.hidden = true; return; }
  const fmt = (p) => (p ? `[${p[0].toFixed(3)}, ${p[1].toFixed(3)}]` : "-");
  const p = r.plan;
  box.hidden = false;
  box.textContent = `${r.team} ${r.id}\npos ${fmt(r.pos)} m\nvel ${fmt(r.vel)} m/s\norientation ${r.o.toFixed(2)} rad` +
    (p ? `\ndest ${fmt(p.dest)}\nintermediate ${fmt(p.idest)}\ntrajectory ${p.traj.length ? p.traj[p.traj.length - 3].toFixed(2) : 0} s\n` +
      `safety ${p.safety}\nplanning ${p.ms.toFixed(3)} ms` : "\n(not planned)");
}

function setupTimeline(tl) {
  const replay = !!tl;
  for (const id of ["play", "back", "fwd", "timeline"]) $(id).hidden = !replay;
  $("speed").parentElement.hidden = !replay;
  $("realtime").parentElement.hidden = state.hello.source !== "evaluate";
  if (replay) $("timeline").max = String(Math.max(0, tl.frames - 1));
}

let scrubbing = false;
function syncControls(f) {
  $("play").innerHTML = f.playing ? "&#10074;&#10074;" : "&#9654;";
  if (!scrubbing) $("timeline").value = String(f.index);
  const sp = $("speed");
  if (Number(sp.value) !== f.speed && document.activeElement !== sp) {
    if (![...sp.options].some((o) => Number(o.value) === f.speed)) sp.add(new Option(String(f.speed)));
    sp.value = [...sp.options].find((o) => Number(o.value) === f.speed).value;
  }
}

function wire() {
  $("play").onclick = () => send({ cmd: state.frame && state.frame.playing ? "pause" : "play" });
  $("back").onclick = () => send({ cmd: "step", n: -1 });
  $("fwd").onclick = () => send({ cmd: "step", n: 1 });
  $("speed").onchange = (e) => send({ cmd: "speed", x: Number(e.target.value) });
  const tl = $("timeline");
  tl.oninput = () => { scrubbing = true; send({ cmd: "seek", index: Number(tl.value) }); };
  tl.onchange = () => { scrubbing = false; };
  $("realtime").onchange = (e) => send({ cmd: "realtime", on: e.target.checked });
  $("l-heat").onchange = (e) => { state.heatmap = null; send({ cmd: "heatmap", score: e.target.value || null }); };
  $("fit").onclick = fit;
  window.addEventListener("keydown", (e) => {
    if (e.key === " ") $("play").click();
    else if (e.key === "ArrowLeft") $("back").click();
    else if (e.key === "ArrowRight") $("fwd").click();
    else if (e.key === "f") fit();
  });
  window.addEventListener("resize", resize);
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    const [wx, wy] = toWorld(e.offsetX, e.offsetY);
    const k = Math.exp(-e.deltaY * 0.0015), v = state.view;
    v.scale *= k; v.cx = wx - (wx - v.cx) / k; v.cy = wy - (wy - v.cy) / k;
    state.fieldCache = null; state.heatCache = null;
  }, { passive: false });
  let drag = null;
  canvas.addEventListener("mousedown", (e) => { drag = { x: e.offsetX, y: e.offsetY, moved: false }; });
  window.addEventListener("mouseup", (e) => { if (drag && !drag.moved) pick(e.offsetX, e.offsetY); drag = null; });
  canvas.addEventListener("mousemove", (e) => {
    if (!drag) return;
    const dx = e.offsetX - drag.x, dy = e.offsetY - drag.y;
    if (Math.abs(dx) + Math.abs(dy) > 2) drag.moved = true;
    state.view.cx -= dx / state.view.scale; state.view.cy += dy / state.view.scale;
    drag.x = e.offsetX; drag.y = e.offsetY;
    state.fieldCache = null; state.heatCache = null;
  });
}

function pick(px, py) {
  const f = state.frame;
  if (!f) return;
  const [x, y] = toWorld(px, py);
  const hit = f.robots.find((r) => Math.hypot(r.pos[0] - x, r.pos[1] - y) < ROBOT_RADIUS * 1.5);
  state.selected = hit ? { team: hit.team, id: hit.id } : null;
  if (!hit) $("details").hidden = true;
}

// ---- the hook for tests and measurements -------------------------------------------
window.sslplanView = {
  state,
  toScreen,
  send,
  obstacleFill: OBSTACLE_FILL,
  // Draw rate over `seconds`: frames drawn and the median interval (ms).
  measure(seconds) {
    return new Promise((done) => {
      const times = [], count0 = drawCount;
      const step = (t) => {
        times.push(t);
        if (t - times[0] < seconds * 1000) requestAnimationFrame(step);
        else {
          const d = times.slice(1).map((v, i) => v - times[i]).sort((a, b) => a - b);
          const ms = [...state.drawMs].sort((a, b) => a - b);
          done({ draw_ms_median: ms[Math.floor(ms.length / 2)], draw_ms_p99: ms[Math.floor(ms.length * 0.99)],
            frames: times.length - 1, seconds: (t - times[0]) / 1000, drawn: drawCount - count0,
            fps: (times.length - 1) / ((t - times[0]) / 1000), median_ms: d[Math.floor(d.length / 2)] });
        }
      };
      requestAnimationFrame(step);
    });
  },
};

resize();
wire();
connect();
requestAnimationFrame(draw);
