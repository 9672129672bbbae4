// The replay page of one traced trial (`surveil replay`): the maps that
// `maps.js` rebuilds (inlined before this file, whose "use strict" covers
// both) drawn one pixel a cell through ImageData, the timeline, controls.
(function () {
  const errors = [];
  window.addEventListener("error", (e) => errors.push(String(e.message)));
  window.addEventListener("unhandledrejection", (e) => errors.push(String(e.reason)));

  const H = JSON.parse(document.getElementById("header").textContent);
  const { A, truth, truthTo, belief, beliefTo, LUT, rampCss, SCALE } =
    replayData(H, document.getElementById("data").textContent.trim());

  const nx = H.grid.nx, ny = H.grid.ny, T = H.ticks, M = H.uavs;
  const $ = (id) => document.getElementById(id);

  // ---- canvases ----
  const beliefAgents = H.belief_maps;
  const twoPanels = beliefAgents.length > 0;
  if (!twoPanels) $("belief-panel").style.display = "none";
  const off = document.createElement("canvas");
  off.width = nx; off.height = ny;
  const offCtx = off.getContext("2d");
  const img = offCtx.createImageData(nx, ny);
  const px = new Uint32Array(img.data.buffer);
  const views = [{ canvas: $("truth") }, { canvas: $("belief") }];

  function layout() {
    const avail = Math.max(200, document.documentElement.clientWidth - 40);
    const per = twoPanels ? (avail - 12) / 2 : avail;
    const aspect = H.grid.height / H.grid.width;
    let w = Math.min(per, twoPanels ? 560 : 720, (window.innerHeight - 300) / aspect);
    w = Math.max(160, Math.floor(w));
    const h = Math.max(1, Math.round(w * aspect));
    const dpr = window.devicePixelRatio || 1;
    for (const v of views) {
      v.canvas.style.width = w + "px";
      v.canvas.style.height = h + "px";
      v.canvas.width = Math.round(w * dpr);
      v.canvas.height = Math.round(h * dpr);
      v.ctx = v.canvas.getContext("2d");
      v.w = w; v.h = h; v.dpr = dpr;
    }
    const tl = $("timeline");
    tl.width = Math.round(tl.clientWidth * dpr);
    tl.height = Math.round(140 * dpr);
    timelineStatic = null;
  }

  // Paints `seen` at tick t into the off-screen image; returns the max age.
  function paint(seen, t) {
    const k = 255 / SCALE;
    let oldest = 2147483647;
    for (let r = 0; r < ny; r++) {
      const row = (ny - 1 - r) * nx, out = r * nx;
      for (let x = 0; x < nx; x++) {
        const s = seen[row + x];
        if (s < oldest) oldest = s;
        const a = t - s;
        px[out + x] = LUT[a <= 0 ? 0 : a >= SCALE ? 255 : (a * k) | 0];
      }
    }
    offCtx.putImageData(img, 0, 0);
    return t - oldest;
  }

  function toView(v, x, y) {
    return [(x / H.grid.width) * v.w, (1 - y / H.grid.height) * v.h];
  }

  function drawUavs(v, t, ring) {
    const ctx = v.ctx, pos = A.pos, tgt = A.target, alive = A.alive;
    ctx.save();
    ctx.scale(v.dpr, v.dpr);
    if (state.trails) {
      const from = Math.max(0, t - TRAIL);
      ctx.lineWidth = 2;
      ctx.globalAlpha = 0.75;
      for (let u = 0; u < M; u++) {
        ctx.strokeStyle = H.colours[u];
        ctx.beginPath();
        for (let s = from; s <= t; s++) {
          const i = s * M + u;
          if (s > from && !alive[i]) break;
          const [X, Y] = toView(v, pos[2 * i], pos[2 * i + 1]);
          if (s === from) ctx.moveTo(X, Y); else ctx.lineTo(X, Y);
        }
        ctx.stroke();
      }
      ctx.globalAlpha = 1;
    }
    ctx.font = "bold 12px sans-serif";
    for (let u = 0; u < M; u++) {
      const i = t * M + u;
      const [X, Y] = toView(v, pos[2 * i], pos[2 * i + 1]);
      ctx.strokeStyle = H.colours[u];
      if (alive[i]) {
        const [TX, TY] = toView(v, tgt[2 * i], tgt[2 * i + 1]);
        ctx.setLineDash([3, 3]);
        ctx.lineWidth = 1;
        ctx.beginPath(); ctx.moveTo(X, Y); ctx.lineTo(TX, TY); ctx.stroke();
        ctx.setLineDash([]);
        ctx.beginPath(); ctx.arc(X, Y, MARKER + 2, 0, 2 * Math.PI);
        ctx.fillStyle = "#000"; ctx.fill();
        ctx.beginPath(); ctx.arc(X, Y, MARKER + 1, 0, 2 * Math.PI);
        ctx.fillStyle = "#fff"; ctx.fill();
        ctx.beginPath(); ctx.arc(X, Y, MARKER, 0, 2 * Math.PI);
        ctx.fillStyle = H.colours[u]; ctx.fill();
        if (u === ring) {
          ctx.lineWidth = 2; ctx.strokeStyle = "#000";
          ctx.beginPath(); ctx.arc(X, Y, MARKER + 5, 0, 2 * Math.PI); ctx.stroke();
        }
      } else {
        ctx.lineWidth = 3;
        ctx.beginPath();
        ctx.moveTo(X - 6, Y - 6); ctx.lineTo(X + 6, Y + 6);
        ctx.moveTo(X + 6, Y - 6); ctx.lineTo(X - 6, Y + 6);
        ctx.stroke();
      }
      if (M <= 30) {
        ctx.fillStyle = "#000";
        ctx.fillText(String(u), X + MARKER + 3, Y - MARKER);
      }
    }
    ctx.restore();
  }

  function drawMap(v, seen, t, ring) {
    const maxAge = paint(seen, t);
    v.ctx.imageSmoothingEnabled = false;
    v.ctx.drawImage(off, 0, 0, v.canvas.width, v.canvas.height);
    drawUavs(v, t, ring);
    return maxAge;
  }

  // ---- timeline ----
  const KIND_COLOUR = {
    crash: "#d62728", silent: "#7f7f7f", failed: "#8b0000", declared: "#ff7f0e",
    rejoined: "#2ca02c", partition: "#1f77b4", heal: "#1f77b4",
  };
  let timelineStatic = null;
  function tx(c, t) { return (t / Math.max(1, T - 1)) * (c.width - 1); }
  function timelineBase() {
    const c = $("timeline"), ctx = c.getContext("2d");
    const base = document.createElement("canvas");
    base.width = c.width; base.height = c.height;
    const b = base.getContext("2d"), W = c.width, Hh = c.height, dpr = window.devicePixelRatio || 1;
    b.fillStyle = "#fff"; b.fillRect(0, 0, W, Hh);
    b.fillStyle = "#eee"; b.fillRect(0, 0, tx(c, H.warmup), Hh);
    // Partitions: a band from each start to its heal.
    const open = [];
    for (const e of H.events) {
      if (e.kind === "partition") open.push(e.tick);
      if (e.kind === "heal" && open.length) {
        const s = open.shift();
        b.fillStyle = "rgba(31,119,180,0.15)";
        b.fillRect(tx(c, s), 0, tx(c, e.tick) - tx(c, s), Hh);
      }
    }
    for (const s of open) { b.fillStyle = "rgba(31,119,180,0.15)"; b.fillRect(tx(c, s), 0, W - tx(c, s), Hh); }
    const top = 14 * dpr, bottom = Hh - 22 * dpr;
    let ymax = Math.max(SCALE, H.lower_bound);
    if (A.belief_max_age) for (let i = 0; i < A.belief_max_age.length; i++) ymax = Math.max(ymax, A.belief_max_age[i]);
    const ty = (a) => bottom - (a / ymax) * (bottom - top);
    // Lost updates and disagreeing plans per tick.
    let lostMax = 1;
    for (let i = 0; i < A.lost.length; i++) lostMax = Math.max(lostMax, A.lost[i]);
    for (let t = 0; t < T; t++) {
      if (A.lost[t]) {
        b.fillStyle = "rgba(120,120,120,0.6)";
        const h = (A.lost[t] / lostMax) * 8 * dpr;
        b.fillRect(tx(c, t), Hh - h, Math.max(1, W / T), h);
      }
      if (A.disagree[t]) { b.fillStyle = "#9467bd"; b.fillRect(tx(c, t), 0, Math.max(1, W / T), 4 * dpr); }
    }
    b.setLineDash([6 * dpr, 4 * dpr]); b.strokeStyle = "#555"; b.lineWidth = dpr;
    b.beginPath(); b.moveTo(0, ty(H.lower_bound)); b.lineTo(W, ty(H.lower_bound)); b.stroke();
    b.setLineDash([]);
    const curve = (at, colour) => {
      b.strokeStyle = colour; b.lineWidth = 1.5 * dpr; b.beginPath();
      const step = Math.max(1, Math.floor(T / W));
      for (let t = 1; t < T; t += step) {
        const X = tx(c, t), Y = ty(at(t));
        if (t === 1) b.moveTo(X, Y); else b.lineTo(X, Y);
      }
      b.stroke();
    };
    curve((t) => A.max_age[t - 1], "#000");
    if (A.belief_max_age && state.agent >= 0) {
      const a = state.agent;
      curve((t) => A.belief_max_age[a * T + t], H.colours[a]);
    }
    for (const e of H.events) {
      const X = tx(c, e.tick);
      b.strokeStyle = KIND_COLOUR[e.kind] || "#000";
      if (e.kind === "declared" || e.kind === "rejoined") {
        b.lineWidth = 2 * dpr;
        const y0 = e.kind === "declared" ? Hh - 22 * dpr : Hh - 16 * dpr;
        b.beginPath(); b.moveTo(X, y0); b.lineTo(X, y0 + 6 * dpr); b.stroke();
      } else if (e.kind !== "partition" && e.kind !== "heal") {
        b.lineWidth = 2 * dpr;
        b.setLineDash(e.kind === "failed" ? [4 * dpr, 3 * dpr] : []);
        b.beginPath(); b.moveTo(X, top); b.lineTo(X, bottom); b.stroke();
        b.setLineDash([]);
      }
    }
    b.fillStyle = "#333"; b.font = 11 * dpr + "px sans-serif";
    b.fillText("max age: 0 to " + Math.round(ymax), 4 * dpr, 11 * dpr);
    b.fillText("tick 0", 2 * dpr, bottom + 10 * dpr);
    const end = "tick " + T;
    b.fillText(end, W - b.measureText(end).width - 2 * dpr, bottom + 10 * dpr);
    timelineStatic = base;
    ctx.drawImage(base, 0, 0);
  }
  function drawTimeline(t) {
    const c = $("timeline"), ctx = c.getContext("2d");
    if (!timelineStatic) timelineBase();
    ctx.drawImage(timelineStatic, 0, 0);
    ctx.strokeStyle = "#17becf"; ctx.lineWidth = 2 * (window.devicePixelRatio || 1);
    const X = tx(c, t);
    ctx.beginPath(); ctx.moveTo(X, 0); ctx.lineTo(X, c.height); ctx.stroke();
  }

  // ---- state, controls ----
  const SPEEDS = [1, 2, 5, 10, 25, 50, 100, 250, 500, 1000, 2500];
  const TRAIL = 40, MARKER = 6;
  const state = {
    tick: 0, playing: false, speed: 0, trails: true,
    agent: twoPanels ? beliefAgents[0] : -1, fps: 0,
    shown: { truth: 0, belief: null },
  };
  state.speed = SPEEDS.reduce((a, s) => (Math.abs(s - T / 60) < Math.abs(a - T / 60) ? s : a), SPEEDS[0]);

  function render() {
    const t = state.tick;
    truthTo(t);
    state.shown.truth = drawMap(views[0], truth.seen, t, state.agent);
    if (twoPanels && beliefTo(state.agent, t)) {
      state.shown.belief = drawMap(views[1], belief.seen, t, state.agent);
    }
    drawTimeline(t);
    for (const el of document.querySelectorAll(".now")) el.textContent = t;
    $("truth-max").textContent = state.shown.truth;
    $("belief-max").textContent = state.shown.belief === null ? "-" : state.shown.belief;
    $("scrub").value = t;
    frames++;
  }

  function snapshot() {
    const rect = (v) => {
      const r = v.canvas.getBoundingClientRect();
      return { left: r.left, top: r.top, width: r.width, height: r.height };
    };
    const t = state.tick;
    return {
      tick: t, ticks: T, uavs: M, playing: state.playing, speed: state.speed,
      agent: state.agent,
      truth_max_age: state.shown.truth,
      recorded_max_age: t >= 1 ? A.max_age[t - 1] : 0,
      belief_max_age: state.shown.belief,
      recorded_belief_max_age: A.belief_max_age && state.agent >= 0 ? A.belief_max_age[state.agent * T + t] : null,
      truth_rect: rect(views[0]),
      belief_rect: twoPanels ? rect(views[1]) : null,
      area: { width: H.grid.width, height: H.grid.height },
      colours: H.colours,
      errors: errors.slice(),
      fps: state.fps,
    };
  }
  function publish() { $("state").textContent = JSON.stringify(snapshot()); }

  function seek(t) {
    state.tick = Math.max(0, Math.min(T - 1, Math.round(t)));
    render();
    publish();
    markEvents();
  }

  let frames = 0, fpsFrom = performance.now(), carry = 0, last = 0;
  function loop(now) {
    if (state.playing) {
      const dt = last ? (now - last) / 1000 : 0;
      carry += dt * state.speed;
      const step = Math.floor(carry);
      if (step > 0) {
        carry -= step;
        if (state.tick + step >= T - 1) { state.tick = T - 1; setPlaying(false); } else state.tick += step;
        render();
      }
    }
    last = now;
    if (now - fpsFrom >= 1000) {
      state.fps = Math.round((frames * 1000) / (now - fpsFrom));
      $("fps").textContent = state.playing ? state.fps + " frames/s" : "";
      frames = 0; fpsFrom = now;
      if (state.playing) { publish(); markEvents(); }
    }
    requestAnimationFrame(loop);
  }

  function setPlaying(on) {
    state.playing = on;
    $("play").textContent = on ? "pause" : "play";
    carry = 0;
    if (!on) publish();
  }
  function setSpeed(s) { state.speed = s; $("speed").value = String(s); }
  function setAgent(a) {
    if (!twoPanels) return;
    state.agent = a; $("agent").value = String(a); timelineStatic = null; render(); publish();
  }

  // Plays `n` frames, one tick each, as fast as the browser paints, and
  // gives the frames per second measured here.
  function bench(n) {
    return new Promise((resolve) => {
      setPlaying(false);
      let k = 0, t0 = 0, renderMs = 0;
      const step = (now) => {
        if (k === 0) t0 = now;
        if (k >= n) {
          const ms = now - t0;
          resolve({ frames: n, ms: ms, fps: (n * 1000) / ms, render_ms: renderMs / n });
          publish();
          return;
        }
        state.tick = (state.tick + 1) % T;
        const r0 = performance.now();
        render();
        renderMs += performance.now() - r0;
        k++;
        requestAnimationFrame(step);
      };
      requestAnimationFrame(step);
    });
  }

  function markEvents() {
    const items = $("event-list").children;
    for (const li of items) li.className = Number(li.dataset.tick) <= state.tick ? "past" : "future";
  }

  function setup() {
    $("info").textContent = M + " UAVs, " + nx + " × " + ny + " cells, " + T + " ticks (warm-up " + H.warmup +
      "), seed " + H.seed + ", trial " + H.trial + " of " + H.trials + "; lower bound " + H.lower_bound.toFixed(1);
    $("ticks").textContent = T - 1;
    $("scrub").max = T - 1;
    $("scale-max").textContent = SCALE + " ticks and older";
    const ramp = $("ramp").getContext("2d");
    rampCss.forEach((c, i) => { ramp.fillStyle = c; ramp.fillRect(i, 0, 1, 12); });
    const key = $("uav-key");
    if (M <= 30) key.innerHTML = H.colours.map((c, u) => '<i style="background:' + c + '"></i>UAV ' + u).join("");
    for (const s of SPEEDS) {
      const o = document.createElement("option"); o.value = String(s); o.textContent = String(s); $("speed").appendChild(o);
    }
    setSpeed(state.speed);
    for (const a of beliefAgents) {
      const o = document.createElement("option"); o.value = String(a); o.textContent = "UAV " + a; $("agent").appendChild(o);
    }
    const list = $("event-list"), shown = H.events.slice(0, 2000);
    for (const e of shown) {
      const li = document.createElement("li");
      li.dataset.tick = e.tick;
      const who = e.kind === "declared" || e.kind === "rejoined" ? " by UAV " + e.by : "";
      li.textContent = "tick " + e.tick + ": " + e.kind + (e.uav !== null ? " UAV " + e.uav : "") + who +
        (e.detail ? " (" + e.detail + ")" : "");
      li.addEventListener("click", () => { setPlaying(false); seek(e.tick); });
      list.appendChild(li);
    }
    if (H.events.length > shown.length) {
      const li = document.createElement("li"); li.textContent = "… " + (H.events.length - shown.length) + " more"; list.appendChild(li);
    }
    $("play").onclick = () => setPlaying(!state.playing);
    $("first").onclick = () => seek(0);
    $("last").onclick = () => seek(T - 1);
    $("back").onclick = () => seek(state.tick - 1);
    $("fwd").onclick = () => seek(state.tick + 1);
    $("speed").onchange = (e) => setSpeed(Number(e.target.value));
    $("agent").onchange = (e) => setAgent(Number(e.target.value));
    $("trails").onchange = (e) => { state.trails = e.target.checked; render(); };
    $("scrub").oninput = (e) => { setPlaying(false); seek(Number(e.target.value)); };
    $("timeline").onclick = (e) => {
      const r = e.target.getBoundingClientRect();
      setPlaying(false);
      seek(((e.clientX - r.left) / r.width) * (T - 1));
    };
    document.addEventListener("keydown", key_);
    window.addEventListener("resize", () => { layout(); render(); publish(); });
    window.addEventListener("hashchange", fromHash);
  }

  function key_(e) {
    if (e.target.tagName === "SELECT" || e.target.tagName === "INPUT" && e.target.type !== "range") return;
    const big = e.shiftKey ? 100 : 1;
    const i = SPEEDS.indexOf(state.speed);
    switch (e.key) {
      case " ": setPlaying(!state.playing); break;
      case "ArrowRight": setPlaying(false); seek(state.tick + big); break;
      case "ArrowLeft": setPlaying(false); seek(state.tick - big); break;
      case "Home": seek(0); break;
      case "End": seek(T - 1); break;
      case "+": case "=": setSpeed(SPEEDS[Math.min(SPEEDS.length - 1, i + 1)]); break;
      case "-": setSpeed(SPEEDS[Math.max(0, i - 1)]); break;
      case "t": state.trails = !state.trails; $("trails").checked = state.trails; render(); break;
      case "b": case "B": {
        if (!twoPanels) break;
        const j = beliefAgents.indexOf(state.agent), n = beliefAgents.length;
        setAgent(beliefAgents[(j + (e.key === "b" ? 1 : n - 1)) % n]);
        break;
      }
      case "?": $("help").open = !$("help").open; break;
      default: return;
    }
    e.preventDefault();
  }

  function fromHash() {
    const p = new URLSearchParams(location.hash.slice(1));
    if (p.has("agent") && beliefAgents.includes(Number(p.get("agent")))) {
      state.agent = Number(p.get("agent")); $("agent").value = String(state.agent); timelineStatic = null;
    }
    if (p.has("speed")) setSpeed(Number(p.get("speed")) || state.speed);
    if (p.has("trails")) { state.trails = p.get("trails") !== "0"; $("trails").checked = state.trails; }
    seek(p.has("tick") ? Number(p.get("tick")) || 0 : state.tick);
    setPlaying(p.get("play") === "1");
  }

  setup();
  layout();
  fromHash();
  requestAnimationFrame(loop);
  window.replay = { seek: seek, state: snapshot, bench: bench, play: setPlaying };
})();
