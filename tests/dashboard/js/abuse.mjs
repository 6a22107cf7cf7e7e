// Bad input and load against talus-dashboard (a live system behind it, on loopback only):
// malformed, binary, oversized and unknown messages, forged and unauthenticated commands,
// failed logins, a hundred clients at once, and clients that stop reading (page and Foxglove).
// Meanwhile a well-behaved probe measures ping round trips and plot frames. At the end an
// E-STOP from the probe must still be acknowledged. Bounded in count and time.
//   env: DASH_URL, DASH_PID, DASH_USER
import WebSocket from "ws";
import { readFileSync } from "node:fs";
import { spawn } from "node:child_process";

const http = process.env.DASH_URL;
const wsUrl = http.replace(/^http/, "ws") + "ws";
const foxUrl = http.replace(/^http/, "ws");
const pid = process.env.DASH_PID;
const log = (...a) => console.log(new Date().toISOString().slice(11, 23), ...a);
const result = (k, v) => console.log(`RESULT ${k}=${v}`);
let failed = false;
const check = (ok, what) => { if (!ok) { console.log("FAILED:", what); failed = true; } else log("ok:", what); };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const rssKb = () => Number(/VmRSS:\s+(\d+)/.exec(readFileSync(`/proc/${pid}/status`, "utf8"))[1]);

function open(url, protocols, opts = {}) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, protocols, { handshakeTimeout: 20000, ...opts });
    const msgs = [];
    ws.msgs = msgs;
    ws.on("message", (d, binary) => { if (!binary) { try { msgs.push(JSON.parse(d.toString())); } catch {} } });
    ws.once("open", () => resolve(ws));
    ws.once("error", reject);
  });
}
function ack(ws, id, timeoutMs = 10000) {
  return new Promise((resolve, reject) => {
    const t0 = performance.now();
    const timer = setInterval(() => {
      const m = ws.msgs.find((x) => x.t === "ack" && x.id === id && x.stage !== "sent");
      if (m) { clearInterval(timer); resolve({ ...m, ms: performance.now() - t0 }); }
      else if (performance.now() - t0 > timeoutMs) { clearInterval(timer); reject(new Error(`no answer to request ${id}`)); }
    }, 2);
  });
}
const closed = (ws, ms) => new Promise((r) => { if (ws.readyState === WebSocket.CLOSED) return r(true); const t = setTimeout(() => r(false), ms); ws.once("close", () => { clearTimeout(t); r(true); }); });

const rss0 = rssKb();
log(`dashboard RSS at start: ${(rss0 / 1024).toFixed(1)} MiB`);

// ---- a well-behaved probe in its own process: ping round trips and plot frames, all along
const probeProc = spawn(process.execPath, [new URL("./probe.mjs", import.meta.url).pathname, wsUrl], { stdio: ["pipe", "pipe", "inherit"] });
let probeOut = "";
probeProc.stdout.on("data", (d) => (probeOut += d));
const probeDone = new Promise((r) => probeProc.once("exit", r));
// The E-STOP client at the end (connected now, while things are calm).
const probe = await open(wsUrl);

// ---- malformed and unknown messages: each answered with a reason, the socket stays open
const bad = [
  ["not json", "not JSON"],
  ['{"op":"launch","id":1}', "unknown op"],
  ['{"op":"arm","id":2,"confirm":true}', "needs 'token'"],
  ['{"op":"arm","id":3,"confirm":true,"token":"forged-token"}', "needs an operator login"],
  ['{"op":"arm","id":4,"token":"forged-token"}', "confirm"],
  ['{"op":"reset","id":5,"token":""}', "needs an operator login"],
  ['{"op":"law","id":6,"token":"x","law":"pid","device":"left"}', "needs an operator login"],
  ['{"op":"disarm","id":7,"token":"x","reason":' + JSON.stringify("r".repeat(300)) + "}", "longer than"],
  ["[" .repeat(1500) + "]".repeat(1500), "expected a JSON object"],
];
const c1 = await open(wsUrl);
for (const [text, why] of bad) {
  c1.send(text);
  await sleep(30);
}
for (let i = 0; i < 200 && c1.msgs.filter((m) => m.t === "ack").length < bad.length; i++) await sleep(100);
const acks = c1.msgs.filter((m) => m.t === "ack");
for (const [, why] of bad) check(acks.some((a) => !a.ok && a.text.includes(why)), `refused with '${why}'`);
c1.send(Buffer.from([1, 2, 3, 4]), { binary: true });
await sleep(300);
check(c1.readyState === WebSocket.OPEN, "a client sending garbage stays connected (and is answered)");
// Oversized: closes that client only.
c1.send(JSON.stringify({ op: "ping", id: 9, pad: "x".repeat(20000) }));
check(await closed(c1, 5000), "an oversized message (20 kB > 4 kB) closes that client");

// ---- failed logins are rate limited
const c2 = await open(wsUrl);
const loginAnswers = [];
for (let i = 0; i < 6; i++) {
  const id = 100 + i;
  c2.send(JSON.stringify({ op: "login", id, user: process.env.DASH_USER, password: "guess-" + i }));
  loginAnswers.push(await ack(c2, id, 15000));
}
log("logins:", loginAnswers.map((a) => a.text).join(" | "));
check(loginAnswers.some((a) => /too many failed logins/.test(a.text)), "repeated wrong passwords are rate limited");
check(loginAnswers.every((a) => !a.ok && !a.token), "no wrong password logs in");
c2.close();

// ---- HTTP: nothing outside the page and the trials
const paths = ["/../../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/api/trial/open?path=../../etc/passwd", "/api/trial/csv?path=/etc/passwd", "/api/nope"];
for (const p of paths) {
  const r = await fetch(http.replace(/\/$/, "") + p);
  const body = await r.text();
  check(r.status === 404 && !body.includes("root:"), `GET ${p} -> ${r.status}`);
}
const post = await fetch(http + "api/info", { method: "POST", body: "x" });
check(post.status === 405, `POST is refused (${post.status})`);

// ---- a hundred clients at once (80 pages, 20 Foxglove subscribed to everything)
const t100 = performance.now();
const many = await Promise.all([
  ...Array.from({ length: 80 }, () => open(wsUrl)),
  ...Array.from({ length: 20 }, () => open(foxUrl, ["foxglove.websocket.v1"])),
]);
for (const f of many.slice(80)) {
  f.on("message", (d, binary) => {
    if (binary) return;
    const m = JSON.parse(d.toString());
    if (m.op === "advertise") f.send(JSON.stringify({ op: "subscribe", subscriptions: m.channels.map((c, i) => ({ id: i, channelId: c.id })) }));
  });
}
log(`100 clients connected in ${(performance.now() - t100).toFixed(0)} ms`);
let hellos = 0;
for (let i = 0; i < 300 && hellos < 80; i++) {
  await sleep(100);
  hellos = many.slice(0, 80).filter((w) => w.msgs.some((m) => m.t === "snapshot")).length;
}
check(hellos === 80, `all 80 pages got their snapshot (${hellos})`);
// Foxglove clients may not publish or call anything: answered with an error status.
many[80].send(JSON.stringify({ op: "advertise", channels: [{ id: 1, topic: "talus/safety/status", encoding: "cdr", schemaName: "x" }] }));
many[80].send(Buffer.concat([Buffer.from([1, 1, 0, 0, 0]), Buffer.alloc(64)]), { binary: true });
for (let i = 0; i < 200 && many[80].msgs.filter((m) => m.op === "status" && m.level === 2).length < 2; i++) await sleep(100);
check(many[80].msgs.filter((m) => m.op === "status" && m.level === 2).length >= 2, "Foxglove publish attempts are refused (read-only)");

// ---- clients that stop reading: a page and a Foxglove client subscribed to every topic
const slowPage = await open(wsUrl);
const slowFox = await open(foxUrl, ["foxglove.websocket.v1"]);
slowFox.on("message", (d, binary) => {
  if (binary) return;
  const m = JSON.parse(d.toString());
  if (m.op === "advertise") slowFox.send(JSON.stringify({ op: "subscribe", subscriptions: m.channels.map((c, i) => ({ id: i, channelId: c.id })) }));
});
await sleep(500);
slowPage._socket.pause();
slowFox._socket.pause();
log("two clients stopped reading");
const rssMid = [];
for (let i = 0; i < 12; i++) { await sleep(1000); rssMid.push(rssKb()); }
const rssPeak = Math.max(...rssMid);
log(`RSS while 100 clients are connected and 2 do not read: ${rssMid.map((k) => (k / 1024).toFixed(1)).join(" ")} MiB`);
result("rss_start_mib", (rss0 / 1024).toFixed(1));
result("rss_peak_mib", (rssPeak / 1024).toFixed(1));
check(rssPeak - rss0 < 400 * 1024, `memory stays bounded (+${((rssPeak - rss0) / 1024).toFixed(1)} MiB)`);
const slowFoxClosed = await closed(slowFox, 15000);
log(`the Foxglove client that stopped reading was ${slowFoxClosed ? "closed by the server" : "kept (frames dropped)"}`);

// ---- the probe saw the dashboard responsive throughout
probeProc.stdin.end();
await probeDone;
const pr = JSON.parse(probeOut.trim().split("\n").at(-1));
log(`probe (own process): ${pr.pings} pings, round trip p50 ${pr.p50.toFixed(1)} ms, p99 ${pr.p99.toFixed(1)} ms, max ${pr.max.toFixed(1)} ms; ${pr.frames} plot frames`);
result("ping_p50_ms", pr.p50.toFixed(1));
result("ping_p99_ms", pr.p99.toFixed(1));
result("ping_max_ms", pr.max.toFixed(1));
result("probe_frames", pr.frames);
check(pr.pings > 20, "the probe's pings were answered all along");
check(pr.frames > 0, "the probe kept receiving plot frames");

// ---- and the E-STOP still works, without a login
probe.send(JSON.stringify({ op: "estop", id: 1, reason: "abuse test: e-stop still works" }));
const e = await ack(probe, 1, 10000);
log(`e-stop under load: ${e.text} after ${e.ms.toFixed(1)} ms`);
result("estop_ok", e.ok);
result("estop_ms", e.ms.toFixed(1));
check(e.ok, "the e-stop under load is accepted");

for (const w of [...many, probe, slowPage, slowFox]) { try { w._socket?.resume(); w.terminate(); } catch {} }
process.exit(failed ? 1 : 0);
