// Independent check of a talus-sim --rig recording: the same readers as check_mcap.mjs
// (@mcap/core for structure and CRCs, @foxglove/omgidl-* to decode every message from the
// schema in the file), compared with the CSV talus-sim wrote in the same run (%.17g, so a
// double survives the text exactly).
//   node check_sim_mcap.mjs --file sim.mcap --csv sim.csv --ticks N
import fs from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { decompress as zstdDecompress } from "fzstd";

const args = Object.fromEntries(
  process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith("--") ? [...acc, [a.slice(2), all[i + 1]]] : acc), []),
);
const ticks = Number(args.ticks);
let passed = 0;
let failed = 0;
function check(ok, what) {
  if (ok) passed++;
  else {
    failed++;
    if (failed < 20) console.error(`FAIL ${what}`);
  }
}

const decompressHandlers = { zstd: (data, size) => zstdDecompress(data, new Uint8Array(Number(size))) };
const bytes = new Uint8Array(fs.readFileSync(args.file));
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
stream.append(bytes);
let streamed = 0;
for (let r; (r = stream.nextRecord()); ) if (r.type === "Message") streamed++;
check(stream.done(), "stream reader consumed the whole file (chunk CRCs checked)");
check(BigInt(streamed) === indexed.statistics.messageCount, "statistics.message_count = messages in file");

const rows = fs.readFileSync(args.csv, "utf8").trim().split("\n");
const header = rows.shift().split(",");
const col = Object.fromEntries(header.map((h, i) => [h, i]));
const csv = new Map(rows.map((l) => l.split(",")).map((f) => [Number(f[col.seq]), f]));
check(csv.size === ticks, `CSV has ${ticks} rows (got ${csv.size})`);

const readers = new Map();
for (const [id, ch] of indexed.channelsById) {
  const schema = indexed.schemasById.get(ch.schemaId);
  check(ch.messageEncoding === "cdr" && schema?.encoding === "omgidl", `${ch.topic}: cdr + omgidl`);
  readers.set(id, { topic: ch.topic, type: schema.name, reader: new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))) });
}
const count = new Map();
for await (const msg of indexed.readMessages()) {
  const r = readers.get(msg.channelId);
  const m = r.reader.readMessage(msg.data);
  count.set(r.type, (count.get(r.type) ?? 0) + 1);
  const seq = Number(r.type === "talus::msg::SensorSample" ? m.sequence_number : m.sample_sequence_number);
  const row = csv.get(seq);
  if (!row) {
    check(false, `${r.topic}: sequence ${seq} not in the CSV`);
    continue;
  }
  if (r.type === "talus::msg::SensorSample") {
    check(m.truth.present === true, `sample ${seq}: truth present`);
    check(m.truth.heel_position_m === Number(row[col.truth_heel_m]), `sample ${seq}: truth.heel_position_m ${m.truth.heel_position_m} vs CSV ${row[col.truth_heel_m]}`);
    check(m.heel_position_m === Number(row[col.heel_m]), `sample ${seq}: heel_position_m`);
    check(msg.logTime === BigInt(m.hw_time_ns), `sample ${seq}: log time is the simulated time`);
  } else if (r.type === "talus::msg::ActuatorCommand") {
    check(m.motor_current_a === Number(row[col.current_cmd_a]), `command ${seq}: motor_current_a`);
  } else if (r.type === "talus::msg::ControllerState") {
    check(m.error === Number(row[col.error]), `state ${seq}: error`);
  }
}
for (const t of ["talus::msg::SensorSample", "talus::msg::ActuatorCommand", "talus::msg::ControllerState"]) {
  check(count.get(t) === ticks, `${t}: ${ticks} messages (got ${count.get(t)})`);
}
console.log(`talus-sim --rig recording: ${streamed} messages decoded and compared with the CSV (${args.file})`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
