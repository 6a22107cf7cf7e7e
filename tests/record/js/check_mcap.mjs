// Independent check of a Talus MCAP recording, with readers Talus did not write:
//   @mcap/core                       structure, chunk CRCs, summary CRC, index, statistics, metadata
//   @foxglove/omgidl-parser          parses the omgidl schema embedded in the file
//   @foxglove/omgidl-serialization   decodes every message's CDR payload with that schema
// and compares every field with what talus-contract-probe published (expected.json from
// talus-record-expected, built from tests/support/contract_samples.cpp).
//
//   node check_mcap.mjs --file trial.mcap --expected expected.json [--min-per-topic N]
import fs from "node:fs";
import { crc32 } from "@foxglove/crc";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { decompress as zstdDecompress } from "fzstd";
import lz4 from "lz4js";

const args = Object.fromEntries(
  process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith("--") ? [...acc, [a.slice(2), all[i + 1]]] : acc), []),
);
const file = args.file;
const expected = JSON.parse(fs.readFileSync(args.expected, "utf8"));
const minPerTopic = Number(args["min-per-topic"] ?? 1);

let passed = 0;
let failed = 0;
function check(ok, what) {
  if (ok) {
    passed++;
  } else {
    failed++;
    console.error(`FAIL ${what}`);
  }
}

const decompressHandlers = {
  zstd: (data, size) => zstdDecompress(data, new Uint8Array(Number(size))),
  lz4: (data, size) => {
    const out = lz4.decompress(data, Number(size));
    return out instanceof Uint8Array ? out : Uint8Array.from(out);
  },
};

const bytes = new Uint8Array(fs.readFileSync(file));
const MAGIC = [0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a];
check(MAGIC.every((b, i) => bytes[i] === b), "leading magic");
check(MAGIC.every((b, i) => bytes[bytes.length - 8 + i] === b), "trailing magic");

// ---------------------------------------------------------------- indexed reader
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers }); // checks the summary CRC
check(indexed.footer.summaryCrc !== 0, "footer carries a summary CRC");
check(indexed.chunkIndexes.length > 0, "chunk indexes present");
check(indexed.statistics !== undefined, "statistics present");
check(indexed.header.profile === "", `header profile is empty (got '${indexed.header.profile}')`);

// Data section CRC: every byte from the file start up to the Data End record.
const dataEndOffset = Number(indexed.footer.summaryStart) - (1 + 8 + 4);
check(bytes[dataEndOffset] === 0x0f, "Data End record right before the summary");
const dataCrc = new DataView(bytes.buffer, bytes.byteOffset + dataEndOffset + 9, 4).getUint32(0, true);
check(dataCrc !== 0 && crc32(bytes.subarray(0, dataEndOffset)) === dataCrc, "data section CRC");

// ---------------------------------------------------------------- stream reader
const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
stream.append(bytes);
const records = [];
for (let r; (r = stream.nextRecord()); ) records.push(r);
check(stream.done(), "stream reader consumed the whole file");
check(records[0]?.type === "Header", "first record is the Header");
check(records[records.length - 1]?.type === "Footer", "last record is the Footer");
check(records.some((r) => r.type === "DataEnd"), "Data End record present");
const streamMessages = records.filter((r) => r.type === "Message");
check(BigInt(streamMessages.length) === indexed.statistics.messageCount, "statistics.message_count = messages in file");

// ---------------------------------------------------------------- schemas and channels
const indexOf = {
  "talus::msg::SensorSample": (m) => m.sequence_number,
  "talus::msg::ActuatorCommand": (m) => m.sequence_number,
  "talus::msg::ControllerState": (m) => m.sequence_number,
  "talus::msg::SafetyStatus": (m) => m.sequence_number,
  "talus::msg::SafetyEvent": (m) => m.sequence_number,
  "talus::msg::OperatorRequest": (m) => m.request_id,
  "talus::msg::OperatorResponse": (m) => m.request_id,
  "talus::msg::Heartbeat": (m) => m.counter,
};
const topicType = {
  "talus/left/sensor_sample": "talus::msg::SensorSample",
  "talus/right/sensor_sample": "talus::msg::SensorSample",
  "talus/left/actuator_command": "talus::msg::ActuatorCommand",
  "talus/right/actuator_command": "talus::msg::ActuatorCommand",
  "talus/left/controller_state": "talus::msg::ControllerState",
  "talus/right/controller_state": "talus::msg::ControllerState",
  "talus/safety/status": "talus::msg::SafetyStatus",
  "talus/safety/event": "talus::msg::SafetyEvent",
  "talus/operator/request": "talus::msg::OperatorRequest",
  "talus/operator/response": "talus::msg::OperatorResponse",
  "talus/heartbeat": "talus::msg::Heartbeat",
};
const readers = new Map();
for (const [id, ch] of indexed.channelsById) {
  const schema = indexed.schemasById.get(ch.schemaId);
  const want = topicType[ch.topic];
  check(want !== undefined, `channel ${ch.topic} is a Talus topic`);
  check(ch.messageEncoding === "cdr", `${ch.topic}: message encoding cdr`);
  check(schema?.encoding === "omgidl", `${ch.topic}: schema encoding omgidl`);
  check(schema?.name === want, `${ch.topic}: schema name ${schema?.name} is ${want}`);
  check(typeof ch.metadata.get("qos") === "string", `${ch.topic}: DDS Recorder style "qos" channel metadata`);
  const text = new TextDecoder().decode(schema.data);
  check(!/^\s*#/m.test(text), `${ch.topic}: schema has no preprocessor directives`);
  readers.set(id, { topic: ch.topic, type: schema.name, reader: new MessageReader(schema.name, parseIDL(text)) });
}

// Each writer's samples in sequence order, in the file as written (MCAP: a channel's sequence
// increases). One writer per topic here, except heartbeats, which every process writes.
{
  const last = new Map();
  let regressions = 0;
  for (const m of streamMessages) {
    if (indexed.channelsById.get(m.channelId)?.topic === "talus/heartbeat") continue;
    const prev = last.get(m.channelId);
    if (prev !== undefined && m.sequence <= prev) regressions++;
    last.set(m.channelId, m.sequence);
  }
  check(regressions === 0, `message sequence increases per channel (${regressions} regressions)`);
}

// ---------------------------------------------------------------- every message, field by field
function normalize(v) {
  if (typeof v === "bigint") return v.toString();
  if (ArrayBuffer.isView(v)) return Array.from(v, normalize);
  if (Array.isArray(v)) return v.map(normalize);
  if (v && typeof v === "object") return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, normalize(x)]));
  return v;
}
function diff(a, b, path = "") {
  if (typeof a !== typeof b) return `${path}: ${JSON.stringify(a)} (${typeof a}) vs expected ${JSON.stringify(b)} (${typeof b})`;
  if (a === null || typeof a !== "object") return a === b ? null : `${path}: ${JSON.stringify(a)} vs expected ${JSON.stringify(b)}`;
  if (Array.isArray(a) !== Array.isArray(b)) return `${path}: array mismatch`;
  const keys = new Set([...Object.keys(a), ...Object.keys(b)]);
  for (const k of keys) {
    if (!(k in a)) return `${path}.${k}: missing in the file`;
    if (!(k in b)) return `${path}.${k}: not expected`;
    const d = diff(a[k], b[k], `${path}.${k}`);
    if (d) return d;
  }
  return null;
}

const perTopic = new Map();
const span = new Map(); // topic -> [lowest, highest] index seen
let compared = 0;
let recorderHeartbeats = 0;
for await (const msg of indexed.readMessages()) {
  const r = readers.get(msg.channelId);
  const decoded = normalize(r.reader.readMessage(msg.data));
  check(msg.publishTime > 0n && msg.logTime > 0n, `${r.topic}: publish and log time set`);
  if (r.type === "talus::msg::Heartbeat" && decoded.role === 3) {
    recorderHeartbeats++; // the recorder's own heartbeat (ROLE_RECORDER)
    check(decoded.healthy === true, "recorder heartbeat healthy");
    continue;
  }
  const n = indexOf[r.type](decoded);
  const want = expected[r.type]?.[n];
  if (!want) {
    check(false, `${r.topic}: index ${n} beyond expected.json`);
    continue;
  }
  const d = diff(decoded, want, r.type);
  check(d === null, `${r.topic} #${n}: ${d}`);
  compared++;
  perTopic.set(r.topic, (perTopic.get(r.topic) ?? 0) + 1);
  const k = BigInt(n);
  const sp = span.get(r.topic);
  span.set(r.topic, sp ? [k < sp[0] ? k : sp[0], k > sp[1] ? k : sp[1]] : [k, k]);
}
for (const topic of Object.keys(topicType)) {
  check((perTopic.get(topic) ?? 0) >= minPerTopic, `${topic}: at least ${minPerTopic} messages (got ${perTopic.get(topic) ?? 0})`);
}
check(recorderHeartbeats > 0, "the recorder's own heartbeats are recorded");
// The indexed and the streamed view see the same messages.
check(compared + recorderHeartbeats === streamMessages.length, "indexed read yields every message of the stream");

// ---------------------------------------------------------------- metadata
const metadata = new Map();
for (const r of records.filter((x) => x.type === "Metadata")) {
  if (!metadata.has(r.name)) metadata.set(r.name, []);
  metadata.get(r.name).push(r.metadata);
}
check(indexed.metadataIndexes.length === records.filter((x) => x.type === "Metadata").length, "a Metadata Index per Metadata record");
const trial = metadata.get("trial")?.[0];
check(trial !== undefined, "trial metadata");
for (const k of ["subject_id", "subject_weight_kg", "law", "gains", "devices", "start_time_ns", "start_time_utc"]) {
  check(trial?.has(k), `trial metadata has ${k}`);
}
if (args.subject) check(trial?.get("subject_id") === args.subject, `trial subject_id is ${args.subject}`);
const version = metadata.get("version")?.[0];
check(version?.has("release") && version?.has("commit"), "version metadata (release, commit)");
const config = metadata.get("config")?.[0];
check(config?.has("talus.yaml") && config?.has("fastdds_profiles.xml") && config?.has("record.yaml"), "config snapshot");
const end = metadata.get("trial_end")?.[0];
check(end?.has("end_time_ns") && end?.has("samples_dropped"), "trial_end metadata");
// The recorder's drop count is exact: what is missing between the first and last sequence number.
for (const topic of Object.keys(topicType)) {
  if (topic.startsWith("talus/operator/") || topic === "talus/heartbeat") continue;
  const [lo, hi] = span.get(topic) ?? [0n, -1n];
  const missing = hi - lo + 1n - BigInt(perTopic.get(topic) ?? 0);
  check(String(missing) === (end?.get(`${topic}.dropped`) ?? "0"), `${topic}: trial_end says ${end?.get(`${topic}.dropped`)} dropped, file misses ${missing}`);
  if (missing > 0n) console.log(`note: ${topic}: ${missing} samples dropped under load (counted in trial_end)`);
}
check((metadata.get("operator_events") ?? []).length > 0, "operator events recorded");

console.log(`compared ${compared} messages field by field on ${perTopic.size} topics (${file})`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
