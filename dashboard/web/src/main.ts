// The Talus safety dashboard page. One WebSocket (/ws) to talus-dashboard: JSON frames in
// (hello, snapshot, status, plot, health, event, ack, drops), JSON requests out (estop, login,
// arm, ...). Plots are uPlot over the server's min/max columns. Review mode uses /api/trial/*.
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import "./app.css";

type Json = any;

const $ = <T extends HTMLElement = HTMLElement>(id: string) => document.getElementById(id) as T;
const fmt = (v: number | null | undefined, digits = 3) =>
  v === null || v === undefined || !isFinite(v) ? "-" : Number(v).toPrecision(digits);
const timeText = (ns: number) => (ns ? new Date(ns / 1e6).toISOString().replace("T", " ").replace("Z", "") : "-");
const esc = (s: string) => String(s ?? "").replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);

// ------------------------------------------------------------------ state
let ws: WebSocket | null = null;
let connected = false;
let token = sessionStorage.getItem("talus.token") || "";
let user = sessionStorage.getItem("talus.user") || "";
let nextId = 1;
const pending = new Map<number, { op: string; t0: number; onAnswer?: (m: Json) => void }>();
let status: Json = null;
let statusRx = 0;
let windowS = 10;
let staleMs = 500;
let mode: "live" | "review" = "live";
const stats = { frames: 0, draws: 0, lastFps: 0, lastDraw: 0, t0: performance.now() };
(window as any).talus = { stats, pending, get status() { return status; }, get connected() { return connected; } };

// ------------------------------------------------------------------ plots
// The series of one device, as the server names them.
const SERIES = ["reference", "measured", "error", "gait_phase", "sublaw", "current_command_a",
  "motor_current_a", "applied_current_a", "spring_deflection_m", "cable_tension_n", "ankle_angle_rad"];

interface PlotDef {
  key: string;
  title: (dev: DevInfo) => string;
  series: { name: string; label: string; color: string; scale?: number }[];
  limits: (l: Json, dev: DevInfo) => { y: number; label: string }[];
}
interface DevInfo { kind: string; tracked: string; }

const unitOf = (tracked: string) =>
  tracked === "heel_position_m" ? { scale: 1000, unit: "mm", name: "heel position" }
  : tracked === "ankle_angle_rad" ? { scale: 180 / Math.PI, unit: "deg", name: "ankle angle" }
  : { scale: 1, unit: "N", name: "cable tension" };

const PLOTS: PlotDef[] = [
  {
    key: "tracking",
    title: (d) => `reference vs measured ${unitOf(d.tracked).name} [${unitOf(d.tracked).unit}]`,
    series: [
      { name: "reference", label: "reference", color: "#2563eb" },
      { name: "measured", label: "measured", color: "#dc2626" },
    ],
    limits: (l, d) => d.tracked === "ankle_angle_rad"
      ? [{ y: l.ankle_angle_min_rad * 180 / Math.PI, label: "ankle min" }, { y: l.ankle_angle_max_rad * 180 / Math.PI, label: "ankle max" }]
      : [],
  },
  {
    key: "current",
    title: () => "motor current [A]",
    series: [
      { name: "motor_current_a", label: "measured", color: "#dc2626" },
      { name: "applied_current_a", label: "applied by the bridge", color: "#111827" },
      { name: "current_command_a", label: "commanded", color: "#2563eb" },
    ],
    limits: (l) => [
      { y: l.motor_current_peak_a, label: "peak" }, { y: -l.motor_current_peak_a, label: "-peak" },
      { y: l.motor_current_continuous_a, label: "continuous" }, { y: -l.motor_current_continuous_a, label: "-continuous" },
      { y: l.commanded_current_max_a, label: "commanded max" }, { y: -l.commanded_current_max_a, label: "-commanded max" },
    ],
  },
  {
    key: "elastic",
    title: (d) => d.kind === "cable" ? "cable tension [N]" : "spring deflection [mm]",
    series: [
      { name: "spring_deflection_m", label: "spring deflection", color: "#7c3aed", scale: 1000 },
      { name: "cable_tension_n", label: "cable tension", color: "#7c3aed" },
    ],
    limits: (l, d) => d.kind === "cable"
      ? [{ y: l.cable_tension_max_n, label: "tension max" }]
      : [{ y: l.spring_deflection_max_m * 1000, label: "max" }, { y: -l.spring_deflection_max_m * 1000, label: "-max" }],
  },
  {
    key: "gait",
    title: () => "gait phase [0-1] and active sub-law (0 none, 1 perturbation, 2 tensioning, 3 swing)",
    series: [
      { name: "gait_phase", label: "gait phase", color: "#059669" },
      { name: "sublaw", label: "sub-law", color: "#d97706" },
    ],
    limits: () => [],
  },
];

// Min/max columns on a fixed grid (column start times are multiples of the column width on
// the server, so every series of a device shares the grid).
class ColumnRing {
  n: number; colS: number; kMax = -Infinity;
  slotK: Float64Array; vals = new Map<string, [Float64Array, Float64Array]>();
  constructor(n: number, colS: number) { this.n = n; this.colS = colS; this.slotK = new Float64Array(n).fill(NaN); }
  series(name: string) {
    let v = this.vals.get(name);
    if (!v) { v = [new Float64Array(this.n).fill(NaN), new Float64Array(this.n).fill(NaN)]; this.vals.set(name, v); }
    return v;
  }
  add(name: string, cols: [number, number | null, number | null][]) {
    const s = this.series(name);
    for (const [t, mn, mx] of cols) {
      const k = Math.round(t / this.colS);
      if (k > this.kMax) {
        const from = Math.max(this.kMax + 1, k - this.n + 1);
        for (let j = from; j <= k; j++) {
          const slot = ((j % this.n) + this.n) % this.n;
          this.slotK[slot] = j;
          for (const [a, b] of this.vals.values()) { a[slot] = NaN; b[slot] = NaN; }
        }
        this.kMax = k;
      }
      if (k <= this.kMax - this.n) continue;
      const slot = ((k % this.n) + this.n) % this.n;
      if (this.slotK[slot] !== k) continue;
      s[0][slot] = mn ?? NaN; s[1][slot] = mx ?? NaN;
    }
  }
  data(names: { name: string; scale?: number }[]): (number | null)[][] {
    const xs: number[] = [];
    const out: (number | null)[][] = names.flatMap(() => [[], []]);
    if (!isFinite(this.kMax)) return [xs, ...out];
    for (let i = 0; i < this.n; i++) {
      const k = this.kMax - this.n + 1 + i;
      const slot = ((k % this.n) + this.n) % this.n;
      xs.push(k * this.colS);
      const ok = this.slotK[slot] === k;
      names.forEach((s, j) => {
        const v = this.vals.get(s.name);
        const sc = s.scale ?? 1;
        const mn = ok && v ? v[0][slot] : NaN, mx = ok && v ? v[1][slot] : NaN;
        out[2 * j].push(isFinite(mx) ? mx * sc : null);
        out[2 * j + 1].push(isFinite(mn) ? mn * sc : null);
      });
    }
    return [xs, ...out];
  }
}

function limitPlugin(get: () => { y: number; label: string }[]) {
  return {
    hooks: {
      draw: [(u: uPlot) => {
        const ctx = u.ctx;
        ctx.save();
        get().forEach((l, i) => {
          if (!isFinite(l.y)) return;
          const y = u.valToPos(l.y, "y", true);
          if (y < u.bbox.top || y > u.bbox.top + u.bbox.height) return;
          ctx.strokeStyle = "#ea580c"; ctx.setLineDash([8, 5]); ctx.lineWidth = 1.5 * devicePixelRatio;
          ctx.beginPath(); ctx.moveTo(u.bbox.left, y); ctx.lineTo(u.bbox.left + u.bbox.width, y); ctx.stroke();
          ctx.fillStyle = "#ea580c"; ctx.font = `${11 * devicePixelRatio}px sans-serif`;
          // Labels side by side, so limits close together stay readable.
          ctx.fillText(`${l.label} ${fmt(l.y)}`, u.bbox.left + (4 + (i % 6) * 120) * devicePixelRatio, y - 3);
        });
        ctx.restore();
      }],
    },
  };
}

interface PlotInst { def: PlotDef; dev: string; u: uPlot; el: HTMLElement; limits: { y: number; label: string }[]; names: { name: string; scale?: number }[] }
const plots: PlotInst[] = [];
const rings = new Map<string, ColumnRing>();
let plotsFor = "";
let dirty = false;

function devInfo(dev: string): DevInfo {
  const d = status?.devices?.[dev];
  return { kind: d?.kind ?? "series_elastic", tracked: d?.tracked ?? "heel_position_m" };
}

function buildPlots(devices: string[]) {
  const key = devices.map((d) => d + ":" + JSON.stringify(devInfo(d))).join(",");
  if (key === plotsFor) return;
  plotsFor = key;
  const host = $("plots");
  for (const p of plots) p.u.destroy();
  plots.length = 0;
  host.innerHTML = "";
  const width = Math.max(400, host.clientWidth - 10);
  for (const dev of devices) {
    const info = devInfo(dev);
    for (const def of PLOTS) {
      const el = document.createElement("div");
      el.className = "plot";
      el.dataset.plot = `${dev}-${def.key}`;
      const h = document.createElement("h3");
      h.textContent = `${dev}: ${def.title(info)}`;
      const png = document.createElement("button");
      png.className = "png"; png.textContent = "PNG"; png.dataset.png = `${dev}-${def.key}`;
      el.append(h, png);
      host.append(el);
      let defs = def.series;
      if (def.key === "elastic") defs = defs.filter((s) => (info.kind === "cable") === (s.name === "cable_tension_n"));
      const legend = document.createElement("span");
      legend.className = "legend";
      legend.innerHTML = defs.map((s) => `<span><i style="background:${s.color}"></i>${esc(s.label)} (min/max band)</span>`).join("") +
        (def.key === "gait" ? "" : `<span><i class="limit"></i>limits</span>`);
      h.append(legend);
      const tr = unitOf(info.tracked);
      const names = defs.map((s) => ({ name: s.name, scale: def.key === "tracking" ? tr.scale : s.scale }));
      const series: uPlot.Series[] = [{}];
      const bands: uPlot.Band[] = [];
      defs.forEach((s, j) => {
        series.push({ label: `${s.label} max`, stroke: s.color, width: 1, points: { show: false }, spanGaps: false });
        series.push({ label: `${s.label} min`, stroke: s.color, width: 1, points: { show: false }, spanGaps: false });
        bands.push({ series: [2 * j + 1, 2 * j + 2], fill: s.color + "55" });
      });
      const inst: PlotInst = { def, dev, el, limits: [], names, u: null as any };
      const opts: uPlot.Options = {
        width, height: 170, series, bands,
        scales: {
          x: { time: true },
          // The limits stay in view: a trace is always seen against its limit lines.
          y: { range: (_u, lo, hi) => {
            for (const l of inst.limits) { if (isFinite(l.y)) { lo = Math.min(lo, l.y); hi = Math.max(hi, l.y); } }
            if (!isFinite(lo) || !isFinite(hi)) return [0, 1];
            const pad = (hi - lo) * 0.05 || 1;
            return [lo - pad, hi + pad];
          } },
        },
        legend: { show: false },
        cursor: { drag: { x: true, y: false } },
        plugins: [limitPlugin(() => inst.limits)],
        hooks: { setSelect: [(u) => { if (mode === "review" && u.select.width > 5) zoomTo(u.posToVal(u.select.left, "x"), u.posToVal(u.select.left + u.select.width, "x")); }] },
      };
      inst.u = new uPlot(opts, [[], ...names.flatMap(() => [[], []])] as any, el);
      plots.push(inst);
      png.onclick = () => exportPng(inst);
    }
  }
  updateLimits();
  dirty = true;
}

function updateLimits() {
  if (!status?.limits) return;
  for (const p of plots) p.limits = p.def.limits(status.limits, devInfo(p.dev));
}

// Drawing takes at most half of the page's time and happens at most 20 times a second: on a
// starved machine (the browser beside the 1 kHz processes on a 2-core rig PC) the plots slow
// down, the E-STOP acknowledgement, the banner and the clicks do not wait behind them. Each draw
// also costs the browser a raster and composite of every plot, which the JS time below does
// not see.
const MIN_DRAW_INTERVAL_MS = 50;
let nextDrawAt = 0;
function draw() {
  requestAnimationFrame(draw);
  if (!dirty || performance.now() < nextDrawAt) return;
  dirty = false;
  const now = performance.now();
  for (const p of plots) {
    const ring = rings.get((mode === "review" ? "review:" : "") + p.dev);
    if (!ring) continue;
    p.u.setData(ring.data(p.names) as any, true);
  }
  stats.draws++;
  stats.lastDraw = performance.now() - now;
  nextDrawAt = now + Math.max(MIN_DRAW_INTERVAL_MS, 2 * stats.lastDraw);
}
requestAnimationFrame(draw);

function exportPng(p: PlotInst) {
  const src = p.u.ctx.canvas;
  const c = document.createElement("canvas");
  c.width = src.width; c.height = src.height + 28 * devicePixelRatio;
  const ctx = c.getContext("2d")!;
  ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, c.width, c.height);
  ctx.fillStyle = "#111"; ctx.font = `bold ${14 * devicePixelRatio}px sans-serif`;
  const title = `${p.dev}: ${p.def.title(devInfo(p.dev))}` + (mode === "review" ? ` - ${reviewName}` : " - live");
  ctx.fillText(title, 8, 19 * devicePixelRatio);
  ctx.drawImage(src, 0, 28 * devicePixelRatio);
  const a = document.createElement("a");
  a.href = c.toDataURL("image/png");
  a.download = `talus-${p.dev}-${p.def.key}${mode === "review" ? "-" + reviewName.replace(/[^A-Za-z0-9_.-]/g, "_") : ""}.png`;
  document.body.append(a); a.click(); a.remove();
}

// ------------------------------------------------------------------ socket
function send(op: string, fields: Json = {}, onAnswer?: (m: Json) => void) {
  const id = nextId++;
  pending.set(id, { op, t0: performance.now(), onAnswer });
  if (!ws || ws.readyState !== WebSocket.OPEN) {
    setTimeout(() => answer({ t: "ack", id, ok: false, text: "not connected to the dashboard" }), 0);
    return id;
  }
  ws.send(JSON.stringify({ op, id, ...fields }));
  return id;
}

function answer(m: Json) {
  const p = pending.get(m.id);
  if (!p) return;
  const ms = performance.now() - p.t0;
  if (m.stage !== "sent") pending.delete(m.id);
  p.onAnswer?.({ ...m, page_ms: ms });
}

function connect() {
  const url = (location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/ws";
  ws = new WebSocket(url);
  ws.onopen = () => { connected = true; setLink(); };
  ws.onclose = () => {
    connected = false; setLink();
    for (const [id] of pending) answer({ t: "ack", id, ok: false, text: "connection to the dashboard lost" });
    setTimeout(connect, 500);
  };
  ws.onmessage = (ev) => {
    let m: Json;
    try { m = JSON.parse(ev.data); } catch { return; }
    switch (m.t) {
      case "hello": windowS = m.window_s; staleMs = m.stale_ms; break;
      case "snapshot": onSnapshot(m); break;
      case "status": onStatus(m); break;
      case "plot": onPlot(m); break;
      case "health": onHealth(m); break;
      case "event": addEvent(m, true); break;
      case "ack": answer(m); break;
      case "drops": $("fps").dataset.drops = String(m.frames); break;
    }
  };
}

function setLink() {
  const l = $("link");
  l.className = connected ? "ok" : "bad";
  l.textContent = connected ? "live" : "DISCONNECTED from the dashboard: this page cannot e-stop";
  if (!connected) setBanner("STALE", "no connection to talus-dashboard");
}

function onSnapshot(m: Json) {
  windowS = m.window_s;
  for (const [dev, series] of Object.entries<Json>(m.plots || {})) {
    const ring = new ColumnRing(Math.round(m.window_s / m.column_s), m.column_s);
    for (const [name, cols] of Object.entries<Json>(series)) ring.add(name, cols);
    rings.set(dev, ring);
  }
  $("events").querySelector("tbody")!.innerHTML = "";
  for (const e of m.events || []) addEvent(e, false);
  dirty = true;
}

function onPlot(m: Json) {
  stats.frames++;
  for (const [dev, series] of Object.entries<Json>(m.d)) {
    let ring = rings.get(dev);
    if (!ring) { const col = windowS / 1000; ring = new ColumnRing(1000, col); rings.set(dev, ring); }
    for (const [name, cols] of Object.entries<Json>(series)) {
      if (SERIES.includes(name)) ring.add(name, cols);
    }
  }
  if (mode === "live") { buildPlots([...rings.keys()].filter((k) => !k.startsWith("review:"))); dirty = true; }
}

function setBanner(state: string, detail: string) {
  const b = $("banner");
  b.className = "state-" + state;
  b.dataset.state = state;
  $("banner-state").textContent = state === "STALE" ? "NO DATA" : state;
  $("banner-detail").textContent = detail;
}

function onStatus(m: Json) {
  status = m;
  statusRx = performance.now();
  const first = m.latched?.[0];
  let detail = m.reason || "";
  if (m.state === "ARMED") detail = `motion permitted${m.armed_by ? ", armed by " + m.armed_by : ""}`;
  else if (m.state === "DISARMED") detail = m.prearm_ok ? "motor at zero; ready to arm" : `motor at zero; not ready: ${m.active?.[0]?.detail || m.reason}`;
  else if (first) detail = `${first.reason} on ${first.device}: ${first.detail}`;
  setBanner(m.state, detail);
  const lat = $("latched");
  lat.innerHTML = (m.latched || []).length === 0 ? `<span class="muted">nothing latched</span>` :
    m.latched.map((t: Json) => `<div class="trip"><b>${esc(t.reason)}</b> (${esc(t.device)})<br>value <b>${fmt(t.value, 4)}</b> limit <b>${fmt(t.limit, 4)}</b><br>${esc(t.detail)}<br><span class="muted">${timeText(t.time_ns)}, sample ${t.sample}</span></div>`).join("");
  const rows: [string, string][] = Object.entries<number>(m.limits || {}).map(([k, v]) => [k, fmt(v, 4)]);
  $("limits").querySelector("tbody")!.innerHTML = rows.map(([k, v]) => `<tr><td>${esc(k)}</td><td>${v}</td></tr>`).join("");
  $("limits-source").textContent = "from " + (m.limits_source || "the supervisor");
  const devs = Object.entries<Json>(m.devices || {}).map(([d, i]) => `${d}: ${i.kind}, law ${i.law} (${i.mode}), bridge gate ${i.gate}, applied ${fmt(i.applied_a, 3)} A`);
  $("device-info").textContent = devs.join(" | ");
  (window as any).talus.applied = Object.fromEntries(Object.entries<Json>(m.devices || {}).map(([d, i]) => [d, i.applied_a]));
  updateLimits();
  $("arm").toggleAttribute("disabled", false);
}

setInterval(() => {
  if (connected && status && performance.now() - statusRx > 1000) setBanner("STALE", "no SafetyStatus from the supervisor for " + ((performance.now() - statusRx) / 1000).toFixed(1) + " s");
  const dt = (performance.now() - stats.t0) / 1000;
  if (dt >= 1) {
    stats.lastFps = stats.frames / dt;
    $("fps").textContent = `plots ${stats.lastFps.toFixed(0)} frames/s` + ($("fps").dataset.drops ? `, ${$("fps").dataset.drops} dropped` : "");
    stats.frames = 0; stats.t0 = performance.now();
  }
  ageHealth();
}, 250);

let healthRows: Json[] = [];
let healthRx = 0;
function onHealth(m: Json) { healthRows = m.rows; healthRx = performance.now(); staleMs = m.stale_ms; renderHealth(); }
function ageHealth() { if (healthRows.length && performance.now() - healthRx > 400) renderHealth(); }
function renderHealth() {
  const extra = performance.now() - healthRx;
  const us = (v: number) => (v >= 1000 ? (v / 1000).toFixed(2) + " ms" : v.toFixed(0) + " µs");
  $("health").querySelector("tbody")!.innerHTML = healthRows.map((r) => {
    const age = r.age_ms + extra;
    const alive = age <= staleMs;
    const cls = !alive ? "dead" : r.healthy ? "" : "unhealthy";
    const what = r.role === "recorder" ? `${r.overruns} dropped` : `${r.overruns}`;
    const lat = (v: number) => (v > 0 ? us(v) : "-");
    const clock = r.clock_offset_ms == null ? "" : r.clock_offset_exceeded
      ? ` <span class="clock-off" data-clock="off">clock ${r.clock_offset_ms.toFixed(1)} ms off</span>`
      : ` <span class="muted">clock ${r.clock_offset_ms.toFixed(1)} ms</span>`;
    return `<tr class="${cls}" data-role="${esc(r.role)}" data-alive="${alive}" title="${esc(r.status)}"><td>${esc(r.role)} ${esc(r.instance)}<br><span class="muted">${esc(r.host)} pid ${r.pid}</span>${clock}</td><td>${alive ? age.toFixed(0) + " ms" : "LOST " + (age / 1000).toFixed(1) + " s"}</td><td>${r.heartbeat_hz.toFixed(1)}</td><td>${r.tick_hz.toFixed(0)}</td><td>${lat(r.latency_p50_us)}</td><td>${lat(r.latency_p99_us)}</td><td>${what}</td></tr>`;
  }).join("");
  const rec = healthRows.find((r) => r.role === "recorder");
  const t = [["trial folder", trialDir || "-"], ["recorder", rec ? rec.status : "not running"]];
  if (mode === "live") $("trial").querySelector("tbody")!.innerHTML = t.map(([k, v]) => `<tr><td>${esc(k)}</td><td>${esc(v)}</td></tr>`).join("");
}

function addEvent(e: Json, fresh: boolean) {
  const tb = $("events").querySelector("tbody")!;
  const tr = document.createElement("tr");
  let what: string;
  if (e.kind === "response") what = `${e.command} ${e.accepted ? "accepted" : "REFUSED"} → ${e.state}`;
  else what = `${e.from} → ${e.to}${e.cause ? ` (${e.cause.reason} ${fmt(e.cause.value, 4)} / ${fmt(e.cause.limit, 4)})` : ""}`;
  tr.innerHTML = `<td>${timeText(e.time_ns)}</td><td>${esc(what)}</td><td>${esc(e.operator || "")}${e.origin ? `<br><span class="muted">${esc(e.origin)}</span>` : ""}</td><td>${esc(e.reason || "")}</td>`;
  tb.prepend(tr);
  while (tb.children.length > 200) tb.lastElementChild!.remove();
  void fresh;
}

// ------------------------------------------------------------------ controls
function ackText(m: Json) {
  return m.stage === "sent" ? `sent to the supervisor (${m.supervisors ?? "?"} matched)…` : `${m.text} (${m.page_ms.toFixed(0)} ms)`;
}

function estop() {
  // Wall clock: the test compares it with the host's CLOCK_REALTIME.
  (window as any).talus.lastEstop = { t_click_ms: Date.now(), state_at_click: status?.state, gate_at_click: status?.devices?.left?.gate, applied_at_click: (window as any).talus.applied };
  const a = $("ack");
  a.className = ""; a.textContent = "E-STOP sending…";
  send("estop", token ? { token, reason: "dashboard E-STOP button" } : { reason: "dashboard E-STOP button" }, (m) => {
    a.className = m.ok ? "ok" : "bad";
    a.textContent = m.ok ? `E-STOP ${ackText(m)}` : `E-STOP FAILED: ${m.text}`;
    if (m.stage !== "sent") (window as any).talus.lastEstop.ack = m;
  });
}
$("estop").addEventListener("click", estop);
document.addEventListener("keydown", (ev) => {
  const inField = (ev.target as HTMLElement)?.tagName === "INPUT" || (ev.target as HTMLElement)?.tagName === "SELECT";
  if (ev.key === "Escape" || (ev.code === "Space" && !inField)) { ev.preventDefault(); estop(); }
});

function opResult(m: Json) {
  const r = $("op-result");
  if (m.stage === "sent") { r.className = ""; r.textContent = ackText(m); return; }
  r.className = m.ok ? "ok" : "bad";
  r.textContent = m.text + (m.page_ms !== undefined ? ` (${m.page_ms.toFixed(0)} ms)` : "");
  if (m.login) showSession();
}

function command(op: string, extra: Json = {}) {
  if (!token) { opResult({ ok: false, text: `${op} needs an operator login` }); (window as any).talus.lastLocalRefusal = op; }
  send(op, { token, ...extra }, opResult);
}
$("arm").addEventListener("click", () => {
  const dlg = $<HTMLDialogElement>("confirm");
  $("confirm-text").textContent = `Arm the orthosis${user ? " as " + user : ""}? Motion will be permitted.`;
  dlg.returnValue = "";
  dlg.showModal();
  dlg.onclose = () => { if (dlg.returnValue === "ok") command("arm", { confirm: true }); };
});
$("disarm").addEventListener("click", () => command("disarm"));
$("reset").addEventListener("click", () => command("reset"));
$("law").addEventListener("click", () => command("law", { law: $<HTMLSelectElement>("law-name").value, device: $<HTMLSelectElement>("law-device").value }));

function showSession() {
  $("login-form").hidden = !!token;
  $("session").hidden = !token;
  $("session-user").textContent = user;
}
$("login-form").addEventListener("submit", (ev) => {
  ev.preventDefault();
  const u = $<HTMLInputElement>("login-user").value.trim();
  const p = $<HTMLInputElement>("login-password").value;
  send("login", { user: u, password: p }, (m) => {
    if (m.ok) { token = m.token; user = m.user; sessionStorage.setItem("talus.token", token); sessionStorage.setItem("talus.user", user); }
    $<HTMLInputElement>("login-password").value = "";
    showSession();
    opResult(m);
  });
});
$("logout").addEventListener("click", () => {
  send("logout", { token });
  token = ""; user = ""; sessionStorage.removeItem("talus.token"); sessionStorage.removeItem("talus.user");
  showSession();
});
showSession();

// ------------------------------------------------------------------ review
let reviewName = "";
let reviewInfo: Json = null;
let trialDir = "";
document.querySelectorAll<HTMLButtonElement>("#tabs button").forEach((b) => b.addEventListener("click", () => setMode(b.dataset.tab as any)));

function setMode(m: "live" | "review") {
  mode = m;
  document.querySelectorAll<HTMLButtonElement>("#tabs button").forEach((b) => b.classList.toggle("active", b.dataset.tab === m));
  $("review-bar").hidden = m !== "review";
  plotsFor = "";
  if (m === "review") { loadTrials(); if (reviewInfo) buildPlots(reviewInfo.devices); }
  else buildPlots([...rings.keys()].filter((k) => !k.startsWith("review:")));
  dirty = true;
}

async function loadTrials() {
  const r = await fetch("/api/trials").then((r) => r.json());
  const sel = $<HTMLSelectElement>("trial-list");
  const cur = sel.value;
  sel.innerHTML = r.trials.map((t: Json) => `<option value="${esc(t.path)}">${esc(t.path)} (${(t.bytes / 1e6).toFixed(1)} MB)</option>`).join("");
  if (cur) sel.value = cur;
}

$("trial-open").addEventListener("click", async () => {
  const path = $<HTMLSelectElement>("trial-list").value;
  if (!path) return;
  const r = await fetch("/api/trial/open?path=" + encodeURIComponent(path));
  const info = await r.json();
  if (!r.ok) { opResult({ ok: false, text: info.error }); return; }
  reviewInfo = info; reviewName = path;
  const meta = Object.entries<Json>(info.metadata?.trial || {}).map(([k, v]) => [k, String(v)]);
  $("trial").querySelector("tbody")!.innerHTML = [["file", path], ...meta].map(([k, v]) => `<tr><td>${esc(k)}</td><td>${esc(v)}</td></tr>`).join("");
  $("events").querySelector("tbody")!.innerHTML = "";
  for (const e of info.events) addEvent(e, false);
  plotsFor = "";
  buildPlots(info.devices);
  $<HTMLInputElement>("scrub").value = "0";
  await review();
});

function reviewWindow(): [number, number] {
  const span = Number($<HTMLSelectElement>("span").value);
  const t0 = reviewInfo.t0, t1 = reviewInfo.t1;
  if (!span || span >= t1 - t0) return [t0, t1];
  const at = t0 + (t1 - t0 - span) * Number($<HTMLInputElement>("scrub").value) / 1000;
  return [at, at + span];
}
let zoom: [number, number] | null = null;
function zoomTo(a: number, b: number) { zoom = [a, b]; review(); }
$("scrub").addEventListener("input", () => { zoom = null; review(); });
$("span").addEventListener("change", () => { zoom = null; review(); });

let reviewSeq = 0;
async function review() {
  if (!reviewInfo) return;
  const [a, b] = zoom ?? reviewWindow();
  const cols = Math.max(100, Math.min(4000, Math.round(($("plots").clientWidth || 1000) * devicePixelRatio)));
  const seq = ++reviewSeq;
  const q = `path=${encodeURIComponent(reviewName)}&t0=${a}&t1=${b}`;
  const v = await fetch(`/api/trial/view?${q}&columns=${cols}`).then((r) => r.json());
  if (seq !== reviewSeq) return;
  const colS = (v.t1 - v.t0) / v.columns;
  for (const [dev, series] of Object.entries<Json>(v.plots)) {
    const ring = new ColumnRing(v.columns + 2, colS);
    // Review columns start at t0 + k * width: shift onto the ring's grid.
    for (const [name, cols2] of Object.entries<Json>(series)) {
      ring.add(name, (cols2 as Json[]).map(([t, mn, mx]) => [Math.round((t - v.t0) / colS) * colS + Math.round(v.t0 / colS) * colS, mn, mx]));
    }
    rings.set("review:" + dev, ring);
  }
  $("review-range").textContent = `${(a - reviewInfo.t0).toFixed(2)} s - ${(b - reviewInfo.t0).toFixed(2)} s of ${(reviewInfo.t1 - reviewInfo.t0).toFixed(1)} s`;
  $<HTMLAnchorElement>("csv").href = `/api/trial/csv?${q}`;
  (window as any).talus.review = { columns: v.columns, t0: v.t0, t1: v.t1, series: Object.keys(v.plots[Object.keys(v.plots)[0]] || {}).length };
  dirty = true;
}

fetch("/api/info").then((r) => r.json()).then((i) => { trialDir = i.trial_dir; document.title = `Talus dashboard - ${i.host}`; }).catch(() => {});
connect();
setLink();
