// pushbench's page: draws what the server streams, sends the pointer. The simulation runs
// in the server (one world per tab); nothing here simulates anything.
"use strict";
(() => {
  const $ = (id) => document.getElementById(id);
  // State the end-to-end test reads (window.__pb); the page itself uses it too.
  const pb = {
    ready: false, info: null, scene: null, settings: null, frame: null, end: null,
    record: null, errors: [], frames: [], target: null, seq: 0, targetSeq: 0,
    latency: { target: [], physics: [], view: [], stages: [] }, replay: null, views: 0,
  };
  window.__pb = pb;

  let ws = null;
  let tab = "play";
  let seq = 0;
  const sentAt = new Map(); // pointer seq -> event time (performance.now() clock)
  let ackSeq = 0, drawnPhysicsSeq = 0, drawScheduled = false;

  // ---------- drawing (gym_pusht's look) ----------
  const rgb = (c) => `rgb(${c[0]},${c[1]},${c[2]})`;
  function place(pose, p) {
    const s = Math.sin(pose[2]), c = Math.cos(pose[2]);
    return [c * p[0] - s * p[1] + pose[0], s * p[0] + c * p[1] + pose[1]];
  }
  function path(ctx, pts, close) {
    ctx.beginPath();
    pts.forEach((p, i) => (i ? ctx.lineTo(p[0], p[1]) : ctx.moveTo(p[0], p[1])));
    if (close) ctx.closePath();
  }
  function fitCanvas(canvas) {
    const r = canvas.getBoundingClientRect();
    const px = Math.max(64, Math.round(r.width * (window.devicePixelRatio || 1)));
    if (canvas.width !== px) { canvas.width = px; canvas.height = px; }
  }
  // Draws one planar state: obs = [ax, ay, bx, by, θ], action = [x, y] or null.
  function drawPlanar(canvas, scene, obs, action, opts) {
    fitCanvas(canvas);
    const ctx = canvas.getContext("2d");
    const k = canvas.width / (scene.arena[2] - scene.arena[0]);
    ctx.setTransform(k, 0, 0, k, -scene.arena[0] * k, -scene.arena[1] * k);
    const p = scene.palette;
    ctx.fillStyle = "#fff";
    ctx.fillRect(scene.arena[0], scene.arena[1], scene.arena[2], scene.arena[3]);
    ctx.fillStyle = rgb(p.goal);
    for (const piece of scene.goal_pieces) { path(ctx, piece, true); ctx.fill(); }
    const pose = [obs[2], obs[3], obs[4]];
    ctx.fillStyle = rgb(p.block_face);
    for (const piece of scene.block.pieces) { path(ctx, piece.map((v) => place(pose, v)), true); ctx.fill(); }
    ctx.strokeStyle = rgb(p.block); ctx.lineWidth = 4; ctx.lineJoin = "round"; ctx.lineCap = "round";
    for (const ring of scene.block.outlines) { path(ctx, ring.map((v) => place(pose, v)), true); ctx.stroke(); }
    const r = scene.pusher_radius;
    ctx.fillStyle = rgb(p.pusher);
    ctx.beginPath(); ctx.arc(obs[0], obs[1], r, 0, 2 * Math.PI); ctx.fill();
    ctx.fillStyle = rgb(p.pusher_face);
    ctx.beginPath(); ctx.arc(obs[0], obs[1], r - 4, 0, 2 * Math.PI); ctx.fill();
    if (opts && opts.grab) {
      ctx.strokeStyle = rgb(p.pusher); ctx.lineWidth = 1.5; ctx.setLineDash([5, 5]);
      ctx.beginPath(); ctx.arc(obs[0], obs[1], opts.grab, 0, 2 * Math.PI); ctx.stroke();
      ctx.setLineDash([]);
    }
    ctx.strokeStyle = rgb(p.wall); ctx.lineWidth = 2 * scene.wall_radius;
    for (const [a, b] of scene.walls) { path(ctx, [a, b], false); ctx.stroke(); }
    if (action) {
      // gym_pusht's cv2 cross: 8/96 of the frame, 1/96 thick.
      const h = (8 / 96) * 512 / 2;
      ctx.strokeStyle = rgb(p.marker); ctx.lineWidth = 512 / 96; ctx.lineCap = "butt";
      ctx.beginPath();
      ctx.moveTo(action[0] - h, action[1]); ctx.lineTo(action[0] + h, action[1]);
      ctx.moveTo(action[0], action[1] - h); ctx.lineTo(action[0], action[1] + h);
      ctx.stroke();
    }
  }
  // ---------- the arms: frames from the world's renderer ----------
  // An arm's scene carries its overview camera: H maps the planar arena (px, on the table)
  // to the view's image (px); its inverse maps the pointer on the picture back to the table.
  function applyH(h, p) {
    const x = h[0][0] * p[0] + h[0][1] * p[1] + h[0][2];
    const y = h[1][0] * p[0] + h[1][1] * p[1] + h[1][2];
    const w = h[2][0] * p[0] + h[2][1] * p[1] + h[2][2];
    return [x / w, y / w];
  }
  function invert3(m) {
    const [a, b, c] = m[0], [d, e, f] = m[1], [g, h, i] = m[2];
    const A = e * i - f * h, B = f * g - d * i, C = d * h - e * g;
    const det = a * A + b * B + c * C;
    return [[A / det, (c * h - b * i) / det, (b * f - c * e) / det],
            [B / det, (a * i - c * g) / det, (c * d - a * f) / det],
            [C / det, (b * g - a * h) / det, (a * e - b * d) / det]];
  }
  // The latest decoded arena view of the live episode, and the pointer seq it answered.
  let armView = null;
  // A view counts as shown (pb.views) once an animation frame has drawn it.
  let viewToCount = false;
  // `at`: when its message arrived and was parsed (performance.now()); `timing`: the
  // server's stages of it.
  function showView(url, seq, acted, at, timing) {
    const img = new Image();
    img.onload = () => {
      armView = img;
      viewToCount = true;
      // Pointer → drawn frame: the first view of a step that acted on this pointer message.
      if (acted && seq && seq !== drawnViewSeq && sentAt.has(seq)) {
        drawnViewSeq = seq;
        pendingView = { t0: sentAt.get(seq), at, loaded: performance.now(), timing };
      }
      scheduleDraw();
    };
    img.src = url;
  }
  let drawnViewSeq = 0, pendingView = null;
  // One arm frame's stages, ms: the server's, then the socket both ways (pointer in, frame
  // out, as the page's clock sees it less the server's share), JSON parsing, the image
  // decode and the wait for the animation frame that draws it.
  function viewStages(v, drawn) {
    const s = v.timing || {};
    const toArrival = v.at.recv - v.t0;
    return {
      total: drawn - v.t0, wait: s.wait_ms, step: s.step_ms, render_view: s.view_ms,
      render_camera: s.camera_ms, encode: s.encode_ms,
      socket: s.pointer_to_queued_ms == null ? null : toArrival - s.pointer_to_queued_ms,
      parse: v.at.parsed - v.at.recv, decode: v.loaded - v.at.parsed, draw: drawn - v.loaded,
    };
  }
  // Draws an arm: the view image, then the action target through H.
  function drawArm(canvas, scene, obs, action, opts) {
    fitCanvas(canvas);
    const ctx = canvas.getContext("2d");
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    const img = opts && opts.image;
    if (img) { ctx.imageSmoothingEnabled = true; ctx.drawImage(img, 0, 0, canvas.width, canvas.height); }
    else { ctx.fillStyle = "#eee"; ctx.fillRect(0, 0, canvas.width, canvas.height); }
    const k = canvas.width / scene.view.view_px;
    const h = scene.view.table_to_image;
    const p = scene.palette;
    if (opts && opts.grab) {
      ctx.strokeStyle = rgb(p.pusher); ctx.lineWidth = 1.5; ctx.setLineDash([5, 5]);
      ctx.beginPath();
      for (let i = 0; i <= 48; i++) {
        const a = (2 * Math.PI * i) / 48;
        const q = applyH(h, [obs[0] + opts.grab * Math.cos(a), obs[1] + opts.grab * Math.sin(a)]);
        i ? ctx.lineTo(k * q[0], k * q[1]) : ctx.moveTo(k * q[0], k * q[1]);
      }
      ctx.stroke(); ctx.setLineDash([]);
    }
    if (action) {
      const q = applyH(h, action), r = 0.02 * canvas.width;
      ctx.strokeStyle = rgb(p.marker); ctx.lineWidth = Math.max(2, 0.008 * canvas.width);
      ctx.beginPath();
      ctx.moveTo(k * q[0] - r, k * q[1]); ctx.lineTo(k * q[0] + r, k * q[1]);
      ctx.moveTo(k * q[0], k * q[1] - r); ctx.lineTo(k * q[0], k * q[1] + r);
      ctx.stroke();
    }
  }

  // One drawing per embodiment: the planar world from state, an arm from its frames.
  const drawers = { planar: drawPlanar, franka: drawArm, ur5e: drawArm };
  function draw(canvas, scene, obs, action, opts) {
    const f = drawers[scene.embodiment];
    if (f) f(canvas, scene, obs, action, opts);
  }

  // ---------- live (Play / Watch) ----------
  const pct = (c) => (100 * c).toFixed(1) + " %";
  function scheduleDraw() {
    if (drawScheduled) return;
    drawScheduled = true;
    requestAnimationFrame(() => {
      drawScheduled = false;
      if (!pb.scene || !pb.frame) return;
      const f = pb.frame;
      const waiting = f.status === "waiting";
      const action = tab === "play" && pb.target ? pb.target : f.action;
      draw($("arena"), pb.scene, f.obs, action, { grab: waiting && pb.info ? pb.info.grab_radius_px : 0, image: armView });
      if (viewToCount && armView) { pb.views += 1; viewToCount = false; }
      const now = performance.now();
      if (pendingView !== null) {
        pushBounded(pb.latency.view, now - pendingView.t0);
        pushBounded(pb.latency.stages, viewStages(pendingView, now));
        pendingView = null;
      }
      // Pointer → drawn: the target the server acknowledged, and the state that used it.
      if (ackSeq && sentAt.has(ackSeq)) {
        pushBounded(pb.latency.target, now - sentAt.get(ackSeq));
        ackSeq = 0;
      }
      if (f.seq && f.action && f.seq !== drawnPhysicsSeq && sentAt.has(f.seq)) {
        pushBounded(pb.latency.physics, now - sentAt.get(f.seq));
        drawnPhysicsSeq = f.seq;
      }
    });
  }
  function pushBounded(a, v) { a.push(v); if (a.length > 5000) a.shift(); }

  function showFrame(f, at) {
    pb.frame = f;
    pb.frames.push({ step: f.step, obs: f.obs, action: f.action, coverage: f.coverage, pushes: f.pushes, status: f.status });
    if (pb.frames.length > 4000) pb.frames.shift();
    $("coverage").textContent = pct(f.coverage);
    $("pushes").textContent = String(f.pushes);
    $("step").textContent = String(f.step);
    const st = { waiting: "waiting for you", running: tab === "play" ? "playing" : "running", paused: "paused" }[f.status] || f.status;
    $("status").textContent = st;
    $("hint").textContent = f.status === "waiting" ? "Move the pointer onto the blue pusher to start; it then follows the pointer at 10 Hz." : "";
    $("pause").textContent = f.status === "paused" ? "Resume" : "Pause";
    if (f.camera) { $("camera").src = f.camera; $("camera-box").hidden = false; }
    if (f.view) showView(f.view, f.seq, !!f.action, at, f.timing);
    scheduleDraw();
  }

  function showScene(msg) {
    pb.scene = msg.scene; pb.settings = msg.settings; pb.end = null; pb.frames = []; pb.target = null;
    // Latencies are the episode's own.
    for (const k of Object.keys(pb.latency)) pb.latency[k] = [];
    $("banner").hidden = true;
    const s = msg.scene;
    $("max-steps").textContent = String(s.max_steps);
    $("goal-text").textContent = `(success ${s.success_strict ? ">" : "≥"} ${Math.round(100 * s.success_coverage)} %)`;
    $("spec").textContent = JSON.stringify(s.spec, null, 1);
    $("seed").value = String(s.seed);
    const arm = !!s.view;
    if (!arm) armView = null;
    $("camera-box").hidden = !(arm || (msg.settings.mode === "watch" && msg.settings.obs === "vision"));
    $("camera-caption").textContent = arm ? "the arm's calibrated 96×96 camera (what vision controllers see)" : "the 96×96 frame the controller sees";
    $("speed-out").textContent = "×" + msg.settings.speed;
  }

  function showEnd(e) {
    pb.end = e;
    const b = $("banner");
    b.className = "banner " + (e.success ? "success" : "fail");
    const title = { success: "Success!", timeout: "Time's up", escaped: "The block escaped the arena" }[e.outcome] || e.outcome;
    b.replaceChildren(document.createTextNode(title));
    const small = document.createElement("small");
    small.textContent = `coverage ${pct(e.coverage)} · ${e.steps} steps · ${e.pushes} pushes` +
      (e.success ? "" : e.outcome === "timeout" || e.outcome === "escaped" ? "" : " · " + e.detail) +
      (e.recorded ? " · " + (e.recorded === "writing" ? "recording…" : e.recorded) : "") +
      " — R restart · N next seed";
    b.appendChild(small);
    b.hidden = false;
    if (e.recorded === "writing") $("rec-status").textContent = "writing episode…";
    if (tab === "watch" && $("auto").checked) setTimeout(() => { if (pb.end === e) send({ type: "next_seed" }); }, 1200);
  }

  function showRecord(r) {
    pb.record = r;
    const st = $("rec-status");
    if (!r.on) { st.textContent = "off"; $("rec-table").tBodies[0].replaceChildren(); return; }
    st.textContent = `${r.dataset} (${r.format}, keeps ${r.keep}): ${r.episodes} episodes, ${r.frames} frames` +
      (r.message ? " — " + r.message : "") + ` · ${r.path}`;
    const rows = r.entries.slice().reverse().slice(0, 12).map((e) => {
      const tr = document.createElement("tr");
      for (const v of [e.index, e.letter || e.task, e.seed, e.steps, pct(e.coverage) + (e.success ? "" : " ✗"), e.source]) {
        const td = document.createElement("td"); td.textContent = String(v); tr.appendChild(td);
      }
      return tr;
    });
    $("rec-table").tBodies[0].replaceChildren(...rows);
  }

  function onMessage(ev) {
    const recv = performance.now();
    let m;
    try { m = JSON.parse(ev.data); } catch (_) { return; }
    const at = { recv, parsed: performance.now() };
    switch (m.type) {
      case "hello": break;
      case "scene": showScene(m); break;
      case "frame": showFrame(m, at); break;
      case "target": pb.target = m.action; pb.targetSeq = m.seq; ackSeq = m.seq; scheduleDraw(); break;
      case "episode_end": showEnd(m); break;
      case "record": showRecord(m); break;
      case "error":
        pb.errors.push(m.message);
        if (m.message.startsWith("recording not started") || m.message.startsWith("recording failed")) {
          $("rec-on").checked = false; $("rec-status").textContent = m.message;
        } else {
          $("status").textContent = "⚠ " + m.message;
        }
        break;
      case "pong": break;
    }
  }

  function send(obj) {
    if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(obj));
  }

  function settings() {
    const task = $("task").value;
    const seed = Math.max(0, Math.min(4294967295, Math.floor(Number($("seed").value) || 0)));
    const s = {
      type: "configure", mode: tab === "watch" ? "watch" : "play", task, seed,
      visibility: $("visibility").value, world: $("world").value, embodiment: $("embodiment").value,
    };
    if (task === "alphabet") s.letter = $("letter").value;
    if (s.mode === "watch") {
      s.controller = $("controller").value; s.obs = $("obs").value; s.speed = Number($("speed").value);
    }
    return s;
  }
  const configure = () => send(settings());

  function recordRequest() {
    const on = $("rec-on").checked;
    send(on ? { type: "record", on, dataset: $("rec-name").value.trim(), format: $("rec-format").value, keep: $("rec-all").checked ? "all" : "successful" }
            : { type: "record", on: false });
  }

  function connect() {
    const proto = location.protocol === "https:" ? "wss:" : "ws:";
    ws = new WebSocket(`${proto}//${location.host}/ws`);
    ws.onopen = () => {
      $("conn").textContent = "connected"; $("conn").className = "conn ok";
      configure();
      if ($("rec-on").checked) recordRequest();
      pb.ready = true;
    };
    ws.onmessage = onMessage;
    ws.onclose = () => {
      pb.ready = false;
      $("conn").textContent = "disconnected — reload to reconnect"; $("conn").className = "conn bad";
    };
  }

  function worldPoint(canvas, e) {
    const r = canvas.getBoundingClientRect();
    if (pb.scene && pb.scene.view) {
      // The pointer on the arm's picture, through the inverse of the table's homography.
      const v = pb.scene.view;
      const q = [((e.clientX - r.left) / r.width) * v.view_px, ((e.clientY - r.top) / r.height) * v.view_px];
      return applyH(invert3(v.table_to_image), q);
    }
    const s = pb.scene ? pb.scene.arena : [0, 0, 512, 512];
    return [s[0] + ((e.clientX - r.left) / r.width) * (s[2] - s[0]), s[1] + ((e.clientY - r.top) / r.height) * (s[3] - s[1])];
  }
  function onPointer(e) {
    if (tab !== "play" || !pb.scene) return;
    e.preventDefault();
    const [x, y] = worldPoint($("arena"), e);
    seq += 1;
    pb.seq = seq;
    sentAt.set(seq, e.timeStamp || performance.now());
    if (sentAt.size > 2000) sentAt.delete(sentAt.keys().next().value);
    send({ type: "pointer", x, y, seq });
  }

  function setTab(t) {
    tab = t;
    for (const b of document.querySelectorAll("#tabs button")) b.classList.toggle("active", b.dataset.tab === t);
    $("live").hidden = t === "browse";
    $("browse").hidden = t !== "browse";
    document.body.className = "mode-" + (t === "watch" ? "watch" : "play");
    if (t === "browse") { send({ type: "pause", on: true }); loadRun(); return; }
    if (t === "play" && $("rec-name").value === "pusht_watch") $("rec-name").value = "pusht_human";
    configure();
  }

  function fillSelect(sel, items) {
    sel.replaceChildren(...items.map((it) => {
      const o = document.createElement("option");
      o.value = it.name; o.textContent = it.available ? it.name : `${it.name} (not yet)`;
      o.disabled = !it.available;
      return o;
    }));
  }

  async function init() {
    pb.info = await (await fetch("/api/info")).json();
    const letters = [];
    for (let c = 65; c <= 90; c++) letters.push({ name: String.fromCharCode(c), available: true });
    fillSelect($("letter"), letters);
    $("letter").value = "B";
    fillSelect($("world"), pb.info.worlds);
    fillSelect($("embodiment"), pb.info.embodiments);
    fillSelect($("controller"), pb.info.controllers.map((n) => ({ name: n, available: true })));
    $("task").onchange = () => { $("letter-box").hidden = $("task").value !== "alphabet"; configure(); };
    for (const id of ["letter", "visibility", "world", "embodiment", "controller", "obs"]) $(id).onchange = configure;
    $("seed").onchange = configure;
    $("speed").oninput = () => { $("speed-out").textContent = "×" + $("speed").value; send({ type: "speed", value: Number($("speed").value) }); };
    $("restart").onclick = () => send({ type: "restart" });
    $("next").onclick = () => send({ type: "next_seed" });
    $("pause").onclick = () => send({ type: "pause", on: !(pb.frame && pb.frame.status === "paused") });
    $("rec-on").onchange = recordRequest;
    $("replay-play").onclick = toggleReplay;
    $("rec-format").onchange = () => { if ($("rec-on").checked) recordRequest(); };
    $("rec-all").onchange = () => { if ($("rec-on").checked) recordRequest(); };
    for (const b of document.querySelectorAll("#tabs button")) b.onclick = () => setTab(b.dataset.tab);
    const arena = $("arena");
    arena.addEventListener("pointermove", onPointer);
    arena.addEventListener("pointerdown", (e) => { arena.setPointerCapture && arena.setPointerCapture(e.pointerId); onPointer(e); });
    document.addEventListener("keydown", (e) => {
      const t = e.target;
      if (e.ctrlKey || e.metaKey || e.altKey || (t && (t.tagName === "INPUT" && t.type !== "checkbox" && t.type !== "range") ) || (t && t.tagName === "SELECT")) return;
      const k = e.key.toLowerCase();
      if (tab === "browse") { if (k === " ") { e.preventDefault(); toggleReplay(); } return; }
      if (k === "r") send({ type: "restart" });
      else if (k === "n") send({ type: "next_seed" });
      else if (k === "p") $("pause").click();
      else if (k === "c") { $("rec-on").checked = !$("rec-on").checked; recordRequest(); }
    });
    window.addEventListener("resize", scheduleDraw);
    document.body.className = "mode-play";
    connect();
    if (!pb.info.run) $("tabs").querySelector('[data-tab="browse"]').title = "start with --run DIR";
  }

  // ---------- Browse ----------
  let runLoaded = false, replayTimer = null, replayImages = [];
  const fmt = (v, d) => (v === null || v === undefined ? "–" : typeof v === "number" ? v.toFixed(d) : String(v));
  function cell(tr, v, cls) { const td = document.createElement("td"); td.textContent = v; if (cls) td.className = cls; tr.appendChild(td); return td; }

  async function loadRun() {
    if (runLoaded) return;
    if (!pb.info || !pb.info.run) { $("browse-empty").hidden = false; $("browse-run").hidden = true; return; }
    const run = await (await fetch("/api/run")).json();
    runLoaded = true;
    pb.run = run;
    $("browse-empty").hidden = true; $("browse-run").hidden = false;
    $("run-folder").textContent = run.folder;
    const c = run.summary.config || {};
    $("run-config").textContent = `${run.summary.embodiment || "planar"} · ${c.task} · ${c.controller} · ${c.obs} · visibility ${c.visibility} · seeds ${c.seeds} · step limit ${c.max_steps}` +
      (run.replayable ? "" : " — this run's controller is not started here, so its episodes cannot be re-simulated");
    const t = $("summary-table");
    const head = document.createElement("tr");
    for (const h of ["", "episodes", "success", "mean steps", "mean pushes", "coverage", "steps (all)"]) { const th = document.createElement("th"); th.textContent = h; head.appendChild(th); }
    const rows = [head];
    const metricRow = (name, m) => {
      const tr = document.createElement("tr");
      cell(tr, name, "l"); cell(tr, String(m.episodes));
      cell(tr, m.success_rate === null ? "–" : (100 * m.success_rate).toFixed(1) + " %");
      cell(tr, fmt(m.mean_steps, 1)); cell(tr, fmt(m.mean_pushes, 2));
      cell(tr, m.mean_coverage === null ? "–" : (100 * m.mean_coverage).toFixed(1) + " %");
      cell(tr, fmt(m.mean_steps_all, 1));
      return tr;
    };
    rows.push(metricRow(c.controller || "run", run.summary));
    for (const [l, m] of Object.entries(run.summary.by_letter || {})) rows.push(metricRow(l, m));
    t.replaceChildren(...rows);
    const body = $("episodes-table").tBodies[0];
    body.replaceChildren(...run.episodes.map((e) => {
      const tr = document.createElement("tr");
      tr.className = e.success ? "" : "fail";
      tr.dataset.letter = e.letter || ""; tr.dataset.seed = String(e.seed);
      cell(tr, e.letter || "T", "l"); cell(tr, String(e.seed)); cell(tr, e.success ? "yes" : "no");
      cell(tr, String(e.steps)); cell(tr, String(e.pushes)); cell(tr, pct(e.final_coverage)); cell(tr, e.failure, "l");
      const g = cell(tr, "");
      if (e.video) { const a = document.createElement("a"); a.href = "/run/files/" + e.video; a.textContent = "GIF"; a.target = "_blank"; a.rel = "noopener"; g.appendChild(a); }
      tr.onclick = (ev) => { if (ev.target.tagName !== "A") openReplay(e, tr); };
      return tr;
    }));
    $("figures").replaceChildren(...run.figures.map((f) => { const img = document.createElement("img"); img.src = "/run/files/" + f; img.alt = f; return img; }));
  }

  async function openReplay(e, tr) {
    for (const r of document.querySelectorAll("#episodes-table tr.current")) r.classList.remove("current");
    tr.classList.add("current");
    stopReplay();
    $("replay-wait").hidden = false;
    const q = new URLSearchParams({ seed: String(e.seed) });
    if (e.letter) q.set("letter", e.letter);
    const resp = await fetch("/api/run/replay?" + q);
    const t = await resp.json();
    $("replay-wait").hidden = true;
    if (!resp.ok) { $("replay").hidden = true; $("replay-wait").hidden = false; $("replay-wait").textContent = t.error; return; }
    $("replay-wait").textContent = "re-simulating…";
    pb.replay = { episode: e, trajectory: t, index: 0 };
    replayImages = (t.frames || []).map((u) => { const im = new Image(); im.src = u; return im; });
    $("replay").hidden = false;
    $("replay-title").textContent = `${e.letter ? "letter " + e.letter : "Push-T"}, seed ${e.seed}: ${t.outcome}`;
    $("replay-note").textContent = t.matches_run ? "The re-simulation ends exactly as the run recorded." : "⚠ The re-simulation differs from the run: " + t.mismatch;
    const gif = $("replay-gif");
    gif.hidden = !t.video; if (t.video) gif.href = "/run/files/" + t.video;
    const s = $("scrub");
    s.max = String(t.states.length - 1); s.value = "0";
    s.oninput = () => showReplayStep(Number(s.value));
    showReplayStep(0);
    $("replay").scrollIntoView({ block: "nearest" });
  }

  function showReplayStep(i) {
    const r = pb.replay; if (!r) return;
    const t = r.trajectory;
    r.index = i;
    $("scrub").value = String(i);
    let image = null;
    if (t.frames && t.frames.length) {
      // An arm: the latest frame at or before this state.
      let j = 0;
      while (j + 1 < t.frame_states.length && t.frame_states[j + 1] <= i) j++;
      image = replayImages[j];
      if (!image.complete) image.onload = () => { if (pb.replay && pb.replay.index === i) showReplayStep(i); };
    }
    draw($("replay-canvas"), t.scene, t.states[i], i > 0 ? t.actions[i - 1] : null, { image });
    $("replay-readout").textContent = `step ${i} / ${t.states.length - 1} · coverage ${pct(t.coverage[i])} · pushes ${t.pushes[i]}`;
    drawTimeline(t, i);
  }

  function drawTimeline(t, i) {
    const c = $("timeline");
    const ctx = c.getContext("2d");
    const w = c.width, h = c.height, pad = 6;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, w, h);
    const n = Math.max(1, t.coverage.length - 1);
    const X = (k) => pad + ((w - 2 * pad) * k) / n;
    const Y = (v) => h - pad - (h - 2 * pad) * v;
    ctx.strokeStyle = "#ccc"; ctx.setLineDash([4, 4]);
    ctx.beginPath(); ctx.moveTo(pad, Y(t.scene.success_coverage)); ctx.lineTo(w - pad, Y(t.scene.success_coverage)); ctx.stroke();
    ctx.setLineDash([]);
    ctx.strokeStyle = "#2e8b57"; ctx.lineWidth = 2;
    path(ctx, t.coverage.map((v, k) => [X(k), Y(v)]), false); ctx.stroke();
    const maxP = Math.max(1, ...t.pushes);
    ctx.strokeStyle = "#4169e1"; ctx.lineWidth = 1.5;
    ctx.beginPath();
    t.pushes.forEach((p, k) => { const y = Y((0.9 * p) / maxP); if (k) { ctx.lineTo(X(k), Y((0.9 * t.pushes[k - 1]) / maxP)); ctx.lineTo(X(k), y); } else ctx.moveTo(X(k), y); });
    ctx.stroke();
    ctx.strokeStyle = "#888"; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(X(i), pad); ctx.lineTo(X(i), h - pad); ctx.stroke();
  }

  function stopReplay() { if (replayTimer) { clearInterval(replayTimer); replayTimer = null; } $("replay-play").textContent = "▶"; }
  function toggleReplay() {
    const r = pb.replay; if (!r) return;
    if (replayTimer) { stopReplay(); return; }
    if (r.index >= r.trajectory.states.length - 1) r.index = 0;
    $("replay-play").textContent = "❚❚";
    replayTimer = setInterval(() => {
      if (r.index >= r.trajectory.states.length - 1) { stopReplay(); return; }
      showReplayStep(r.index + 1);
    }, 100);
  }

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", init); else init();
})();
