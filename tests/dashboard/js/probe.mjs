// A well-behaved page client in a process of its own (so the load generator's own event loop
// does not count against the dashboard): pings every 100 ms and counts plot frames until its
// standard input closes, then prints the round trips and exits.
//   node probe.mjs <ws url>
import WebSocket from "ws";

const ws = new WebSocket(process.argv[2]);
const rtts = [];
let frames = 0, id = 0, sentAt = 0, waiting = 0;
ws.on("message", (d) => {
  const m = JSON.parse(d.toString());
  if (m.t === "plot") frames++;
  if (m.t === "ack" && m.id === waiting) { rtts.push(performance.now() - sentAt); waiting = 0; }
});
await new Promise((r) => ws.once("open", r));
const timer = setInterval(() => {
  if (waiting) return;  // one ping in flight at a time; a late answer shows as a long round trip
  waiting = ++id;
  sentAt = performance.now();
  ws.send(JSON.stringify({ op: "ping", id: waiting }));
}, 100);
process.stdin.resume();
process.stdin.on("end", () => {
  clearInterval(timer);
  if (waiting) rtts.push(performance.now() - sentAt);
  const s = [...rtts].sort((a, b) => a - b);
  const pct = (p) => s[Math.min(s.length - 1, Math.floor(p * s.length))] ?? NaN;
  console.log(JSON.stringify({ pings: s.length, p50: pct(0.5), p99: pct(0.99), max: s.at(-1), frames }));
  process.exit(0);
});
