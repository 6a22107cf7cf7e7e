// The dashboard's Foxglove WebSocket endpoint, read with Foxglove's own client library
// (@foxglove/ws-protocol): serverInfo, advertised channels with omgidl schemas, subscriptions,
// and samples decoded with the advertised schema (@foxglove/omgidl-parser + -serialization).
//   env: DASH_URL (http://host:port/)
import wsProtocol from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;

const wsUrl = process.env.DASH_URL.replace(/^http/, "ws");
const result = (k, v) => console.log(`RESULT ${k}=${v}`);
let failed = false;
const check = (ok, what) => { if (!ok) { console.log("FAILED:", what); failed = true; } };

const client = new FoxgloveClient({ ws: new WebSocket(wsUrl, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const readers = new Map();   // subscription id -> {topic, reader}
const counts = new Map();
let serverInfo = null;
const last = {};
const sensorSeq = [];

client.on("error", (e) => { console.log("client error:", e?.message ?? e); failed = true; });
client.on("serverInfo", (i) => { serverInfo = i; console.log("serverInfo:", JSON.stringify(i)); });
client.on("advertise", (channels) => {
  console.log(`advertised ${channels.length} channels`);
  for (const ch of channels) {
    check(ch.encoding === "cdr", `${ch.topic}: encoding ${ch.encoding}`);
    check(ch.schemaEncoding === "omgidl", `${ch.topic}: schema encoding ${ch.schemaEncoding}`);
    check(!/^\s*#/m.test(ch.schema), `${ch.topic}: schema is self-contained`);
    if (!["talus/left/sensor_sample", "talus/left/controller_state", "talus/safety/status", "talus/heartbeat"].includes(ch.topic)) continue;
    const reader = new MessageReader(ch.schemaName, parseIDL(ch.schema));
    const id = client.subscribe(ch.id);
    readers.set(id, { topic: ch.topic, reader });
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const r = readers.get(subscriptionId);
  if (!r) { check(false, `message for unknown subscription ${subscriptionId}`); return; }
  const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  const m = r.reader.readMessage(bytes);
  counts.set(r.topic, (counts.get(r.topic) ?? 0) + 1);
  last[r.topic] = m;
  if (r.topic === "talus/left/sensor_sample") sensorSeq.push(BigInt(m.sequence_number));
  check(typeof timestamp === "bigint" && timestamp > 0n, "timestamp set");
});

await new Promise((res) => setTimeout(res, 6000));
client.close();

const ss = last["talus/left/sensor_sample"];
const st = last["talus/safety/status"];
const hb = last["talus/heartbeat"];
check(serverInfo?.name === "talus-dashboard", "serverInfo names talus-dashboard");
check(ss && ss.device_id === 0 && typeof ss.heel_position_m === "number" && isFinite(ss.heel_position_m), "sensor sample decodes (device_id LEFT, heel position)");
check(st && typeof st.state === "number" && st.limits && st.limits.motor_current_peak_a > 0, "safety status decodes with its limits");
check(hb && typeof hb.role === "number" && typeof hb.host === "string", "heartbeat decodes");
let ascending = sensorSeq.length > 1;
for (let i = 1; i < sensorSeq.length; i++) if (sensorSeq[i] <= sensorSeq[i - 1]) ascending = false;
check(ascending, "sensor sequence numbers ascend");
for (const [t, n] of counts) console.log(`${t}: ${n} samples decoded`);
if (ss) console.log("last sensor sample:", JSON.stringify({ seq: String(ss.sequence_number), heel_position_m: ss.heel_position_m, gate: ss.output_gate, applied_current_a: ss.applied_current_a }));
if (st) console.log("last status: state", st.state, "peak current limit", st.limits.motor_current_peak_a, "A");
result("sensor_samples", counts.get("talus/left/sensor_sample") ?? 0);
result("status_samples", counts.get("talus/safety/status") ?? 0);
result("state_samples", counts.get("talus/left/controller_state") ?? 0);
result("heartbeats", counts.get("talus/heartbeat") ?? 0);
process.exit(failed ? 1 : 0);
