// talus-dashboard with TLS from its configuration (a self-signed certificate made by the test):
// the page over https, the E-STOP over wss, and plain http on the TLS port refused.
//   env: DASH_URL (https://...)
import https from "node:https";
import http from "node:http";
import WebSocket from "ws";

const url = process.env.DASH_URL;
const result = (k, v) => console.log(`RESULT ${k}=${v}`);
let failed = false;
const check = (ok, what) => { console.log(ok ? "ok:" : "FAILED:", what); if (!ok) failed = true; };
const get = (mod, u, opts = {}) => new Promise((resolve) => {
  const req = mod.get(u, opts, (res) => { let b = ""; res.on("data", (d) => (b += d)); res.on("end", () => resolve({ status: res.statusCode, body: b, headers: res.headers })); });
  req.on("error", (e) => resolve({ error: e.message }));
  req.setTimeout(10000, () => req.destroy(new Error("timeout")));
});

check(url.startsWith("https://"), `the dashboard announces ${url}`);
const page = await get(https, url, { rejectUnauthorized: false });
check(page.status === 200 && page.body.includes("E-STOP"), "the page over https");
const info = await get(https, url + "api/info", { rejectUnauthorized: false });
check(info.status === 200 && JSON.parse(info.body).tls === true, "api/info says tls");
const strict = await get(https, url, {});
check(!!strict.error, `a client that checks certificates refuses the self-signed one (${strict.error})`);
const plain = await get(http, url.replace("https://", "http://"));
check(!!plain.error || plain.status !== 200, "plain http on the TLS port gets no page");

const ws = new WebSocket(url.replace("https://", "wss://") + "ws", { rejectUnauthorized: false, origin: url.replace(/\/$/, "") });
await new Promise((r, j) => { ws.once("open", r); ws.once("error", j); });
const t0 = performance.now();
ws.send(JSON.stringify({ op: "estop", id: 1, reason: "tls test" }));
const ack = await new Promise((resolve) => {
  const timer = setTimeout(() => resolve(null), 10000);
  ws.on("message", (d) => { const m = JSON.parse(d.toString()); if (m.t === "ack" && m.id === 1 && m.stage !== "sent") { clearTimeout(timer); resolve(m); } });
});
check(ack && ack.ok, `e-stop over wss: ${ack?.text}`);
result("estop_wss_ms", (performance.now() - t0).toFixed(1));
ws.close();
process.exit(failed ? 1 : 0);
