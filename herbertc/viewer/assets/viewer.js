// herbertc view: replays a run from the data inlined in this page (no network).
// Every wire is run-length encoded: {v: distinct values, s: run starts, i: value index per run}.
"use strict";
(function () {
  const D = JSON.parse(document.getElementById("data").textContent);
  const N = D.ticks, HZ = D.clock_hz;
  const $ = (id) => document.getElementById(id);
  const cols = new Map(D.columns.map((c) => [c.name, c]));

  // ---- run-length lookups
  function runAt(r, t) { // index of the run holding tick t (binary search)
    let lo = 0, hi = r.s.length - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (r.s[mid] <= t) lo = mid; else hi = mid - 1; }
    return lo;
  }
  function valueAt(name, t) { const r = D.runs[name]; return r.v[r.i[runAt(r, t)]]; }
  function changedAt(name, t) { const r = D.runs[name]; return t > 0 && r.s[runAt(r, t)] === t; }

  // ---- the diagram
  $("diagram").innerHTML = D.svg || "<p class='hint'>no diagram: graphviz (`dot`) was not installed when this page was built</p>";
  const svg = $("diagram").querySelector("svg");
  const byId = (id) => (svg ? svg.getElementById(id) : null);
  const lit = new Set();
  function mark(id, cls) { const g = byId(id); if (g) { g.classList.add(cls); lit.add(g); } }

  // ---- tables
  // one table row: data-KEY=name, cells of the given classes, the first ones filled with `texts`
  function row(table, key, name, classes, texts) {
    const tr = document.createElement("tr");
    tr.dataset[key] = name;
    for (const [k, cls] of classes.entries()) {
      const td = tr.insertCell(); td.className = cls; if (k < texts.length) td.textContent = texts[k];
    }
    $(table).querySelector("tbody").appendChild(tr);
    return tr;
  }
  const actRows = D.actuators.map((a) => row("winners", "actuator", a.name, ["name", "cmd", "winner"], [a.name]));
  const modRows = D.modules.map((m) => row("modules", "module", m.name, ["name", "level", "out", "mode"], [m.name, m.level || ""]));
  const valRows = D.columns.map((c) => row("values", "wire", c.name, ["group", "name", "val"], [c.group, c.name]));
  const names = $("names");
  for (const n of [...D.modules.map((m) => m.name), ...D.columns.map((c) => c.name)]) {
    const o = document.createElement("option"); o.value = n; names.appendChild(o);
  }

  function winnersAt(a, t) { return a.winner ? valueAt(a.winner, t) : null; }

  // ---- state
  let tick = 0, playing = false, speed = 1, lastFrame = 0, carry = 0, pending = false;
  const slider = $("scrub"), tickBox = $("tick");
  slider.max = String(N - 1); tickBox.max = String(N - 1);
  $("title").textContent = D.title + " — " + N + " ticks at " + HZ + " Hz (" + (N / HZ).toFixed(1) + " s)";

  function seek(t) {
    tick = Math.max(0, Math.min(N - 1, Math.round(t)));
    if (!pending) { pending = true; requestAnimationFrame(() => { pending = false; draw(); }); }
    return tick;
  }

  function drawDiagram(t) {
    for (const g of lit) g.classList.remove("win", "dom", "packet", "mode-on");
    lit.clear();
    for (const m of D.modules) {
      if (!m.v) continue;
      if (m.outs.some((o) => valueAt(o, t) !== "")) mark(m.v, "packet");
      if (m.mode && valueAt(m.mode, t) === "1") mark(m.v, "mode-on");
    }
    for (const a of D.actuators) {
      const w = winnersAt(a, t);
      if (!w) continue;
      for (const name of w.split("+")) {
        const r = a.routes[name];
        if (!r) continue;
        for (const v of r.v) mark(v, "win");
        for (const e of r.e) mark(e, "win");
        for (const v of r.d) mark(v, "dom");
      }
    }
  }

  function drawTables(t) {
    D.actuators.forEach((a, k) => {
      const tr = actRows[k], w = winnersAt(a, t);
      tr.cells[1].textContent = valueAt(a.name, t);
      const cell = tr.cells[2];
      cell.className = "winner " + (w === null ? "unknown" : "known");
      cell.textContent = w === null ? "winner unknown" : (w || "none (idle)");
    });
    D.modules.forEach((m, k) => {
      const tr = modRows[k];
      const outs = m.outs.map((o) => valueAt(o, t)).filter((v) => v !== "");
      tr.cells[2].textContent = outs.join(", ");
      tr.classList.toggle("packet", outs.length > 0);
      const mode = m.mode ? valueAt(m.mode, t) : "";
      tr.cells[3].textContent = m.mode ? (mode === "1" ? "set" : "-") : "";
      tr.classList.toggle("mode-on", mode === "1");
    });
    D.columns.forEach((c, k) => {
      const tr = valRows[k];
      tr.cells[2].textContent = valueAt(c.name, t);
      tr.classList.toggle("changed", changedAt(c.name, t));
    });
  }

  // ---- waveforms
  const waves = $("waves"), wctx = waves.getContext("2d");
  const ROW = 22;
  let LABEL = 170, drawnLabels = {};  // the value labels drawn on each row (what a reader sees; tests read it)
  let chosen = [];
  for (const a of D.actuators) { chosen.push(a.name); if (a.winner) chosen.push(a.winner); }
  for (const g of ["module", "mono"]) for (const c of D.columns) if (c.group === g && chosen.length < 14) chosen.push(c.name);
  function drawWaves(t) {
    const h = ROW * chosen.length + 18, cw = Math.max(400, Math.round(waves.clientWidth || 1100));
    if (waves.height !== h) waves.height = h;
    if (waves.width !== cw) waves.width = cw;
    wctx.font = "11px system-ui, sans-serif";
    LABEL = Math.min(170, 12 + Math.max(40, ...chosen.map((n) => wctx.measureText(n).width)));
    const W = waves.width, span = +$("zoom").value || N;
    let t0 = Math.max(0, Math.min(t - Math.floor(span / 2), N - span)), t1 = Math.min(N, t0 + span);
    t0 = Math.max(0, t0);
    const px = (W - LABEL - 4) / (t1 - t0), X = (tt) => LABEL + (tt - t0) * px;
    wctx.clearRect(0, 0, W, h);
    drawnLabels = {};
    wctx.textBaseline = "middle";
    chosen.forEach((name, k) => {
      const y = 4 + k * ROW, c = cols.get(name), r = D.runs[name];
      wctx.fillStyle = "#333"; wctx.fillText(name, 4, y + ROW / 2 - 2);
      let j = runAt(r, t0);
      for (; j < r.s.length && r.s[j] < t1; j++) {
        const a = Math.max(r.s[j], t0), b = Math.min(j + 1 < r.s.length ? r.s[j + 1] : N, t1);
        const v = r.v[r.i[j]], x0 = X(a), x1 = X(b);
        if (c.kind === "bit" && c.group !== "module" && c.group !== "node") {
          const yy = v === "1" ? y + 3 : y + ROW - 6;
          wctx.strokeStyle = "#1f5fa8"; wctx.beginPath(); wctx.moveTo(x0, yy); wctx.lineTo(x1, yy);
          if (j > 0 && r.s[j] >= t0) { wctx.moveTo(x0, y + 3); wctx.lineTo(x0, y + ROW - 6); }
          wctx.stroke();
        } else if (v === "") {
          wctx.strokeStyle = "#ccc"; wctx.beginPath(); wctx.moveTo(x0, y + ROW / 2 - 1); wctx.lineTo(x1, y + ROW / 2 - 1); wctx.stroke();
        } else {
          wctx.fillStyle = c.group === "winner" ? "#fbe3e0" : "#e8eef8"; wctx.strokeStyle = "#7890b0";
          wctx.fillRect(x0, y + 2, Math.max(1, x1 - x0), ROW - 7);
          if (x1 - x0 > 2) wctx.strokeRect(x0 + 0.5, y + 2.5, x1 - x0 - 1, ROW - 8);
          const tw = wctx.measureText(v).width;
          if (x1 - x0 > tw + 6) {
            wctx.fillStyle = "#123"; wctx.fillText(v, x0 + 3, y + ROW / 2 - 2);
            (drawnLabels[name] = drawnLabels[name] || []).push(v);
          }
        }
      }
    });
    const xc = X(t + 0.5);
    wctx.strokeStyle = "#c0392b"; wctx.beginPath(); wctx.moveTo(xc, 0); wctx.lineTo(xc, h - 14); wctx.stroke();
    wctx.fillStyle = "#777"; wctx.fillText("tick " + t0, LABEL, h - 7);
    const end = "tick " + (t1 - 1); wctx.fillText(end, W - wctx.measureText(end).width - 4, h - 7);
  }
  waves.addEventListener("click", (ev) => {
    const rect = waves.getBoundingClientRect(), sx = waves.width / rect.width;
    const x = (ev.clientX - rect.left) * sx, y = (ev.clientY - rect.top) * (waves.height / rect.height);
    const k = Math.floor((y - 4) / ROW);
    if (x < LABEL && k >= 0 && k < chosen.length) { chosen.splice(k, 1); draw(); }
  });
  function addWire() {
    const n = $("addwire").value.trim();
    if (!cols.has(n)) { status("no wire '" + n + "'"); return; }
    if (!chosen.includes(n)) chosen.push(n);
    $("addwire").value = ""; draw();
  }
  $("add").addEventListener("click", addWire);
  $("addwire").addEventListener("keydown", (ev) => { if (ev.key === "Enter") addWire(); });
  $("zoom").addEventListener("change", () => draw());

  // ---- the map (world runs)
  const W = D.world;
  let drawMap = () => {};
  if (W) {
    $("map-box").hidden = false;
    document.body.classList.add("world");
    const cv = $("map"), ctx = cv.getContext("2d");
    const [bx0, by0, bx1, by1] = W.bounds;
    const sc = Math.min(cv.width / (bx1 - bx0), cv.height / (by1 - by0));
    const P = (x, y) => [(x - bx0) * sc, cv.height - (y - by0) * sc];
    const base = document.createElement("canvas"); base.width = cv.width; base.height = cv.height;
    const b = base.getContext("2d");
    b.fillStyle = "#fff"; b.fillRect(0, 0, cv.width, cv.height);
    const disc = (x, y, r) => { const [u, v] = P(x, y); b.beginPath(); b.arc(u, v, Math.max(1, r * sc), 0, 2 * Math.PI); };
    for (const [x, y, r] of W.lights) { disc(x, y, r); b.fillStyle = "rgba(255,245,204,0.8)"; b.fill(); }
    for (const [x, y, r] of W.iron) { disc(x, y, r); b.setLineDash([1, 2]); b.strokeStyle = "#888"; b.stroke(); }
    for (const path of W.people) {
      b.beginPath(); path.forEach(([x, y], k) => { const [u, v] = P(x, y); if (k) b.lineTo(u, v); else b.moveTo(u, v); });
      b.setLineDash([2, 3]); b.strokeStyle = "#2e86c1"; b.stroke();
    }
    b.setLineDash([]);
    for (const s of W.solids) {
      b.beginPath();
      if (s.f) { s.f.forEach(([x, y], k) => { const [u, v] = P(x, y); if (k) b.lineTo(u, v); else b.moveTo(u, v); }); b.closePath(); }
      else { const [u, v] = P(s.c[0], s.c[1]); b.arc(u, v, Math.max(1, s.r * sc), 0, 2 * Math.PI); }
      if (s.fc !== "none") { b.fillStyle = s.fc; b.fill(); }
      b.setLineDash(s.dash ? [3, 2] : []); b.strokeStyle = s.ec; b.lineWidth = 0.8; b.stroke();
    }
    b.setLineDash([]);
    for (const [pt, col, label] of [[W.start, "green", "start"], [W.home, "purple", "home"]]) {
      const [u, v] = P(pt[0], pt[1]); b.fillStyle = col; b.beginPath(); b.arc(u, v, 3, 0, 2 * Math.PI); b.fill();
      b.font = "10px system-ui"; b.fillText(label, u + 4, v - 4);
    }
    drawMap = (t) => {
      ctx.drawImage(base, 0, 0);
      ctx.strokeStyle = "#666"; ctx.lineWidth = 1; ctx.beginPath();
      const step = Math.max(1, Math.floor(t / 20000));
      for (let k = 0; k <= t; k += step) { const [u, v] = P(W.x[k], W.y[k]); if (k) ctx.lineTo(u, v); else ctx.moveTo(u, v); }
      const [ue, ve] = P(W.x[t], W.y[t]); ctx.lineTo(ue, ve); ctx.stroke();
      const x = W.x[t], y = W.y[t], h = W.h[t] * Math.PI / 180, R = W.radius;
      for (const ring of W.rings) {
        const bits = parseInt(ring.lit.v[ring.lit.i[runAt(ring.lit, t)]] || "0", 16);
        ring.beams.forEach(([mount, dir, len], j) => {
          const on = (bits >> j) & 1, ox = x + R * Math.cos(h + mount), oy = y + R * Math.sin(h + mount);
          const [u0, v0] = P(ox, oy), [u1, v1] = P(ox + len * Math.cos(h + dir), oy + len * Math.sin(h + dir));
          ctx.strokeStyle = on ? ring.colour : "rgba(150,150,150,0.45)"; ctx.lineWidth = on ? 1.8 : 0.8;
          ctx.beginPath(); ctx.moveTo(u0, v0); ctx.lineTo(u1, v1); ctx.stroke();
        });
      }
      const [u, v] = P(x, y);
      ctx.fillStyle = "#f4d03f"; ctx.strokeStyle = "#000"; ctx.lineWidth = 1;
      ctx.beginPath(); ctx.arc(u, v, Math.max(3, R * sc), 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
      const [un, vn] = P(x + R * Math.cos(h), y + R * Math.sin(h));
      ctx.lineWidth = 2; ctx.beginPath(); ctx.moveTo(u, v); ctx.lineTo(un, vn); ctx.stroke();
      const contacts = W.contacts.v[W.contacts.i[runAt(W.contacts, t)]];
      const stalled = W.stalled.v[W.stalled.i[runAt(W.stalled, t)]] === "1";
      $("pose").textContent = "x " + x.toFixed(3) + " m, y " + y.toFixed(3) + " m, heading " + W.h[t].toFixed(1) +
        "°, contacts " + contacts + (stalled ? ", STALLED" : "");
    };
  }

  // ---- the arm's side view (world runs with the arm): u forward of the body's front, z up
  const A = W && W.arm;
  let drawArm = () => {};
  if (W && (W.arm || W.striper)) document.body.classList.add("body");
  if (A) {
    $("arm-box").hidden = false;
    const cv = $("arm"), ctx = cv.getContext("2d");
    const U0 = -0.3, U1 = 1.0, Z0 = -0.02, Z1 = 1.85;  // room for the elbow above the shoulder
    const sc = Math.min(cv.width / (U1 - U0), cv.height / (Z1 - Z0));
    const P = (u, z) => [(u - U0) * sc, cv.height - (z - Z0) * sc];
    const at = (r, t) => r.v[r.i[runAt(r, t)]];
    const pt = (s) => s.split(",").map(Number);
    const rect = (u0, u1, z0, z1) => { const [a, b] = P(u0, z1), [c, d] = P(u1, z0); return [a, b, c - a, d - b]; };
    const parsed = new Map();
    const boxes = (s) => { if (!parsed.has(s)) parsed.set(s, JSON.parse(s)); return parsed.get(s); };
    function elbow(h) { // the arm's inverse kinematics, elbow-up (world/arm.py ArmGeometry.ik)
      const wu = h[0] - A.wrist_to_hand[0], wz = h[1] - A.wrist_to_hand[1];
      const du = wu - A.shoulder[0], dz = wz - A.shoulder[1], d2 = du * du + dz * dz;
      const c2 = (d2 - A.l1 * A.l1 - A.l2 * A.l2) / (2 * A.l1 * A.l2);
      if (c2 > 1 + 1e-9 || c2 < -1) return null;
      const q2 = -Math.acos(Math.min(1, c2)), q1 = Math.atan2(dz, du) - Math.atan2(A.l2 * Math.sin(q2), A.l1 + A.l2 * Math.cos(q2));
      return [[A.shoulder[0] + A.l1 * Math.cos(q1), A.shoulder[1] + A.l1 * Math.sin(q1)], [wu, wz]];
    }
    drawArm = (t) => {
      ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, cv.width, cv.height);
      const [w0, w1, z0, z1] = A.workspace;
      ctx.setLineDash([4, 3]); ctx.strokeStyle = "#999"; ctx.lineWidth = 1; ctx.strokeRect(...rect(w0, w1, z0, z1)); ctx.setLineDash([]);
      ctx.fillStyle = "#d5d8dc"; ctx.fillRect(...rect(U0, 0, 0, 1.12));  // the body, its front at u = 0
      ctx.strokeStyle = "#000"; ctx.beginPath(); ctx.moveTo(...P(U0, 0)); ctx.lineTo(...P(U1, 0)); ctx.stroke();
      for (const [u0, u1, b0, b1] of boxes(at(A.sections, t))) { ctx.fillStyle = "#a6744a"; ctx.fillRect(...rect(u0, u1, b0, b1)); }
      const near = at(A.near, t), holding = at(A.holding, t), h = pt(at(A.hand, t));
      if (near) {
        const [, cu, cw] = near.split(","), u = +cu, [dia, ht] = A.can;
        let cz = 0; // the can stands on the highest surface under it
        for (const [u0, u1, , b1] of boxes(at(A.sections, t))) if (u >= u0 && u <= u1 && b1 > cz) cz = b1;
        if (near.split(",")[0] === holding) cz = h[1] + A.finger[1] / 2 - ht / 2;  // held between the fingers
        ctx.fillStyle = Math.abs(+cw) < 0.02 ? "#c0392b" : "rgba(192,57,43,0.45)"; ctx.fillRect(...rect(u - dia / 2, u + dia / 2, cz, cz + ht));
      }
      const path = A.hand; // the fingertip's path so far
      ctx.strokeStyle = "rgba(52,152,219,0.7)"; ctx.lineWidth = 1; ctx.beginPath();
      const last = runAt(path, t);
      for (let j = 0; j <= last; j++) { const [x, y] = P(...pt(path.v[path.i[j]])); if (j) ctx.lineTo(x, y); else ctx.moveTo(x, y); }
      ctx.stroke();
      const e = elbow(h);
      if (e) {
        ctx.strokeStyle = "#34495e"; ctx.lineWidth = 3; ctx.beginPath(); ctx.moveTo(...P(...A.shoulder));
        ctx.lineTo(...P(...e[0])); ctx.lineTo(...P(...e[1])); ctx.lineTo(...P(h[0], h[1] + A.finger[1])); ctx.stroke();
      }
      const [fd, fl, ph] = A.finger;
      ctx.fillStyle = "#2c3e50"; ctx.fillRect(...rect(h[0] - fd / 2, h[0] + fd / 2, h[1] + fl, h[1] + fl + ph));
      ctx.strokeStyle = "#2c3e50"; ctx.lineWidth = 1.5; ctx.strokeRect(...rect(h[0] - fd / 2, h[0] + fd / 2, h[1], h[1] + fl));
      const sep = at(A.sep, t);
      $("armtext").textContent = "hand " + (h[0] / 0.0254).toFixed(1) + " in out, " + (h[1] / 0.0254).toFixed(1) +
        " in up; fingers " + (+sep).toFixed(2) + " in apart" + (holding !== "-" ? "; holding " + holding : "") +
        (near ? "; nearest can " + near.split(",")[0] + " " + (+near.split(",")[2] / 0.0254).toFixed(1) + " in off the plane" : "");
    };
  }

  // ---- the striper's latest sweep, with the LOVP chain's verdict (figure 4-16)
  const S = W && W.striper;
  let drawStriper = () => {};
  if (S) {
    $("striper-box").hidden = false;
    const cv = $("striper"), ctx = cv.getContext("2d");
    const kx = cv.width / S.cols, ky = kx * S.stretch / 2;
    cv.height = Math.round(S.rows * ky) + 12;
    const times = S.scans.map((s) => s.t);
    const imgs = S.scans.map((s) => { const im = new Image(); im.onload = () => seek(tick); im.src = s.img; return im; });
    drawStriper = (t) => {
      let lo = -1, hi = times.length - 1; // the last sweep at or before t
      while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (times[mid] <= t) lo = mid; else hi = mid - 1; }
      ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, cv.width, cv.height);
      if (lo < 0) { $("stripertext").textContent = "no sweep yet"; return; }
      const s = S.scans[lo], im = imgs[lo];
      ctx.imageSmoothingEnabled = false;
      if (im.complete && im.naturalWidth) ctx.drawImage(im, 0, 0, S.cols * kx, S.rows * ky);
      const bar = (c, colour, w) => {
        const y = Math.min(cv.height - 3, (c[2] + 1) * ky + 3);
        ctx.strokeStyle = colour; ctx.lineWidth = w; ctx.beginPath(); ctx.moveTo(c[0] * kx, y); ctx.lineTo(c[1] * kx, y); ctx.stroke();
      };
      for (const c of s.rejected) bar(c, "#000", 1.5);
      if (s.best) bar(s.best, "#e74c3c", 4);
      const [seen, x, y, disp] = s.report;
      $("stripertext").textContent = "sweep " + (lo + 1) + " of " + S.scans.length + " at tick " + s.t + ": " +
        (seen ? "can at x " + x + ", y " + y + ", disparity " + disp : "no can") +
        (s.rejected.length ? "; " + s.rejected.length + " candidate(s) rejected" : "");
    };
  }

  function draw() {
    const t = tick;
    slider.value = String(t);
    if (document.activeElement !== tickBox) tickBox.value = String(t);
    $("clock").textContent = "t = " + (t / HZ).toFixed(2) + " s";
    drawDiagram(t); drawTables(t); drawWaves(t); drawMap(t); drawArm(t); drawStriper(t);
    document.body.dataset.tick = String(t);
  }

  // ---- controls
  function status(s) { $("status").textContent = s; }
  function setPlaying(p) {
    playing = p; $("play").textContent = p ? "❚❚" : "▶";
    if (p) { if (tick >= N - 1) seek(0); lastFrame = performance.now(); carry = 0; requestAnimationFrame(frame); }
  }
  function frame(now) {
    if (!playing) return;
    carry += (now - lastFrame) / 1000 * HZ * speed; lastFrame = now;
    const adv = Math.floor(carry);
    if (adv > 0) { carry -= adv; seek(tick + adv); }
    if (tick >= N - 1) { setPlaying(false); return; }
    requestAnimationFrame(frame);
  }
  $("play").addEventListener("click", () => setPlaying(!playing));
  $("speed").addEventListener("change", (ev) => { speed = +ev.target.value; });
  slider.addEventListener("input", () => seek(+slider.value));
  tickBox.addEventListener("change", () => seek(+tickBox.value));
  document.addEventListener("keydown", (ev) => {
    const tag = ev.target && ev.target.tagName;
    if ((tag === "INPUT" && ev.target.type !== "range") || tag === "SELECT") return;
    const step = ev.shiftKey ? Math.max(1, Math.round(HZ)) : 1;
    if (ev.key === "ArrowRight") { seek(tick + step); ev.preventDefault(); }
    else if (ev.key === "ArrowLeft") { seek(tick - step); ev.preventDefault(); }
    else if (ev.key === " ") { setPlaying(!playing); ev.preventDefault(); }
    else if (ev.key === "Home") { seek(0); ev.preventDefault(); }
    else if (ev.key === "End") { seek(N - 1); ev.preventDefault(); }
  });

  // ---- search: the next tick where a module starts winning, or a wire changes (to a value)
  function firstRun(name, pred) { // the first run starting after `tick` whose value satisfies pred(value, previous value)
    const r = D.runs[name];
    for (let j = runAt(r, tick) + 1; j < r.s.length; j++) if (pred(r.v[r.i[j]], r.v[r.i[j - 1]])) return r.s[j];
    return -1;
  }
  function find(q) {
    q = q.trim();
    if (!q) return { tick: -1, msg: "type a module or a wire (NAME or NAME=VALUE)" };
    if (D.modules.some((m) => m.name === q)) {
      const wc = D.actuators.filter((a) => a.winner).map((a) => a.winner);
      if (!wc.length) return { tick: -1, msg: "winner unknown: this trace has no <actuator>.winner columns" };
      const has = (v) => v.split("+").includes(q);
      const hits = wc.map((c) => firstRun(c, (v, p) => has(v) && !has(p))).filter((x) => x >= 0);
      return hits.length ? { tick: Math.min(...hits), msg: q + " wins" } : { tick: -1, msg: "no later tick where " + q + " starts winning" };
    }
    const eq = q.indexOf("=");
    const name = eq >= 0 ? q.slice(0, eq).trim() : q, want = eq >= 0 ? q.slice(eq + 1).trim() : null;
    if (!cols.has(name)) return { tick: -1, msg: "no module or wire '" + name + "'" };
    const hit = firstRun(name, (v) => want === null || v === want);
    return hit >= 0 ? { tick: hit, msg: name + (want === null ? " changes" : " = " + want) }
      : { tick: -1, msg: "no later tick where " + name + (want === null ? " changes" : " becomes " + want) };
  }
  function next() {
    const r = find($("search").value);
    status(r.tick >= 0 ? r.msg + " at tick " + r.tick : r.msg);
    if (r.tick >= 0) seek(r.tick);
  }
  $("next").addEventListener("click", next);
  $("search").addEventListener("keydown", (ev) => { if (ev.key === "Enter") next(); });

  window.herbertcView = { seek, next: (q) => { $("search").value = q; next(); return tick; }, get tick() { return tick; },
    value: valueAt, data: D, get waveLabels() { return drawnLabels; }, get wires() { return chosen.slice(); }, drawNow: () => { pending = false; draw(); return tick; } };
  draw();
})();
