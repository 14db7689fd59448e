// Reads an MCAP file written by rig-export with Foxglove's own TypeScript library (npm
// @mcap/core), the reader Foxglove builds on, and checks what Foxglove needs:
//   - McapIndexedReader opens it from its summary (footer, summary CRC, chunk indexes);
//   - every schema is "jsonschema" and parses as a JSON Schema object titled with its name;
//   - every channel is "json" with a schema; every message is UTF-8 JSON that validates
//     against its channel's schema; messages come in log-time order;
//   - the Statistics record agrees with the messages read; chunk, attachment and summary CRCs
//     hold (checked by @mcap/core), and so does the data section CRC (checked here);
//   - McapStreamReader reads the same messages from the start of the file;
//   - the messages per topic are the ones given on the command line (TOPIC=COUNT), no more.
// Prints a summary; exits 1 on any problem.
//
// usage: node check_mcap.mjs --modules NPM_PREFIX FILE.mcap [TOPIC=COUNT ...]

import { open, readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";
import { pathToFileURL } from "node:url";

function usage(message) {
  console.error(`check_mcap: ${message}`);
  console.error("usage: node check_mcap.mjs --modules NPM_PREFIX FILE.mcap [TOPIC=COUNT ...]");
  process.exit(2);
}

const args = process.argv.slice(2);
let modules = "";
let file = "";
const expected = new Map();
for (let i = 0; i < args.length; ++i) {
  if (args[i] === "--modules") {
    modules = args[++i] ?? usage("--modules: missing value");
  } else if (!file) {
    file = args[i];
  } else {
    const m = /^(.+)=(\d+)$/.exec(args[i]);
    if (!m) usage(`expected TOPIC=COUNT (got '${args[i]}')`);
    expected.set(m[1], Number(m[2]));
  }
}
if (!modules || !file) usage("expected --modules NPM_PREFIX and FILE.mcap");

// @mcap/core is an ES module ("type": "module"): import its "import" entry point. Its
// dependency @foxglove/crc is CommonJS.
const corePackage = JSON.parse(
  await readFile(path.join(modules, "node_modules/@mcap/core/package.json"), "utf8"),
);
const core = await import(
  pathToFileURL(path.join(modules, "node_modules/@mcap/core", corePackage.exports["."].import)).href
);
const { crc32 } = createRequire(path.join(modules, "package.json"))("@foxglove/crc");

const problems = [];
const problem = (p) => {
  if (problems.length < 50) problems.push(p);
};

// A small JSON Schema validator: the keywords rig-export writes.
function validate(value, schema, where) {
  switch (schema.type) {
    case "object": {
      if (value === null || typeof value !== "object" || Array.isArray(value)) {
        return problem(`${where}: not an object`);
      }
      if (!schema.properties) return;
      for (const key of schema.required ?? []) {
        if (!(key in value)) problem(`${where}: missing ${key}`);
      }
      for (const [key, v] of Object.entries(value)) {
        const p = schema.properties[key];
        if (!p) {
          if (schema.additionalProperties === false) problem(`${where}: unexpected ${key}`);
        } else {
          validate(v, p, `${where}.${key}`);
        }
      }
      return;
    }
    case "array":
      if (!Array.isArray(value)) return problem(`${where}: not an array`);
      if (schema.minItems !== undefined && value.length < schema.minItems) {
        problem(`${where}: ${value.length} items, fewer than ${schema.minItems}`);
      }
      if (schema.maxItems !== undefined && value.length > schema.maxItems) {
        problem(`${where}: ${value.length} items, more than ${schema.maxItems}`);
      }
      value.forEach((v, i) => validate(v, schema.items, `${where}[${i}]`));
      return;
    case "integer":
      if (!Number.isInteger(value)) return problem(`${where}: not an integer`);
      if (schema.minimum !== undefined && value < schema.minimum) problem(`${where}: < minimum`);
      if (schema.maximum !== undefined && value > schema.maximum) problem(`${where}: > maximum`);
      return;
    case "number":
      if (typeof value !== "number") problem(`${where}: not a number`);
      return;
    case "string":
      if (typeof value !== "string") problem(`${where}: not a string`);
      return;
    case "boolean":
      if (typeof value !== "boolean") problem(`${where}: not a boolean`);
      return;
    default:
      problem(`${where}: schema type ${JSON.stringify(schema.type)} unknown`);
  }
}

const handle = await open(file, "r");
const size = (await handle.stat()).size;
const readable = {
  size: async () => BigInt(size),
  read: async (offset, length) => {
    const buffer = new Uint8Array(Number(length));
    const { bytesRead } = await handle.read(buffer, 0, Number(length), Number(offset));
    if (bytesRead !== Number(length)) throw new Error(`short read at ${offset}`);
    return buffer;
  },
};

const reader = await core.McapIndexedReader.Initialize({ readable });
if (reader.header.library !== "hilrig") problem(`header library '${reader.header.library}'`);
if (reader.header.profile !== "") problem(`header profile '${reader.header.profile}'`);

const schemas = new Map();
for (const s of reader.schemasById.values()) {
  if (s.encoding !== "jsonschema") problem(`schema ${s.name}: encoding '${s.encoding}'`);
  try {
    const parsed = JSON.parse(new TextDecoder("utf-8", { fatal: true }).decode(s.data));
    if (parsed.type !== "object") problem(`schema ${s.name}: not an object schema`);
    if (parsed.title !== s.name) problem(`schema ${s.name}: title '${parsed.title}'`);
    schemas.set(s.id, parsed);
  } catch (e) {
    problem(`schema ${s.name}: not JSON: ${e.message}`);
  }
}
for (const c of reader.channelsById.values()) {
  if (c.messageEncoding !== "json") problem(`channel ${c.topic}: encoding '${c.messageEncoding}'`);
  if (!reader.schemasById.has(c.schemaId)) problem(`channel ${c.topic}: no schema`);
}

const perTopic = new Map();
const perChannel = new Map();
let count = 0;
let lastTime = -1n;
let firstTime = 0n;
const decoder = new TextDecoder("utf-8", { fatal: true });
for await (const m of reader.readMessages({ validateCrcs: true })) {
  const channel = reader.channelsById.get(m.channelId);
  if (!channel) {
    problem(`message on unknown channel ${m.channelId}`);
    continue;
  }
  if (count === 0) firstTime = m.logTime;
  if (m.logTime < lastTime) problem(`${channel.topic}: message out of log-time order`);
  lastTime = m.logTime;
  ++count;
  perTopic.set(channel.topic, (perTopic.get(channel.topic) ?? 0) + 1);
  perChannel.set(m.channelId, (perChannel.get(m.channelId) ?? 0) + 1);
  let value;
  try {
    value = JSON.parse(decoder.decode(m.data));
  } catch (e) {
    problem(`${channel.topic} #${m.sequence}: not JSON: ${e.message}`);
    continue;
  }
  const schema = schemas.get(channel.schemaId);
  if (schema) validate(value, schema, `${channel.topic} #${m.sequence}`);
}

const stats = reader.statistics;
if (!stats) {
  problem("no Statistics record");
} else {
  if (stats.messageCount !== BigInt(count)) {
    problem(`statistics: ${stats.messageCount} messages, ${count} read`);
  }
  for (const [id, n] of stats.channelMessageCounts) {
    if (BigInt(perChannel.get(id) ?? 0) !== n) problem(`statistics: channel ${id} count`);
  }
  if (count > 0 && (stats.messageStartTime !== firstTime || stats.messageEndTime !== lastTime)) {
    problem("statistics: message start/end time");
  }
}

const metadata = [];
for await (const m of reader.readMetadata()) metadata.push(`${m.name} (${m.metadata.size} keys)`);
const attachments = [];
for await (const a of reader.readAttachments({ validateCrcs: true })) {
  attachments.push(`${a.name} (${a.mediaType}, ${a.data.byteLength} bytes)`);
}

const bytes = new Uint8Array(await readFile(file));
let dataCrc = "not filled";
if (reader.dataSectionCrc !== undefined) {
  const actual = crc32(bytes.subarray(0, Number(reader.dataEndOffset)));
  dataCrc = actual === reader.dataSectionCrc ? "ok" : "WRONG";
  if (actual !== reader.dataSectionCrc) problem("data section CRC wrong");
} else {
  problem("data section CRC not filled");
}

// The same file from the start, as a stream (what a reader without the summary does).
const stream = new core.McapStreamReader({ validateCrcs: true });
stream.append(bytes);
let streamed = 0;
const recordTypes = new Map();
for (let record; (record = stream.nextRecord()); ) {
  recordTypes.set(record.type, (recordTypes.get(record.type) ?? 0) + 1);
  if (record.type === "Message") ++streamed;
}
if (!stream.done()) problem("the stream reader did not reach the end");
if (streamed !== count) problem(`stream reader: ${streamed} messages, indexed reader: ${count}`);

for (const [topic, n] of expected) {
  if ((perTopic.get(topic) ?? 0) !== n) {
    problem(`${topic}: ${perTopic.get(topic) ?? 0} messages, expected ${n}`);
  }
}
if (expected.size > 0) {
  for (const topic of perTopic.keys()) {
    if (!expected.has(topic)) problem(`${topic}: not expected`);
  }
}
await handle.close();

console.log(`mcap:        ${file} (${size} bytes), library "${reader.header.library}"`);
console.log(
  `schemas:     ${schemas.size} (${[...reader.schemasById.values()].map((s) => s.name).join(", ")})`,
);
console.log(`channels:    ${reader.channelsById.size}`);
for (const c of reader.channelsById.values()) {
  const s = reader.schemasById.get(c.schemaId);
  console.log(`  ${c.topic.padEnd(24)} ${(s?.name ?? "-").padEnd(26)} ${perChannel.get(c.id) ?? 0}`);
}
console.log(
  `messages:    ${count}, JSON and valid against their schemas; log time ${firstTime}..${lastTime} ns`,
);
console.log(`chunks:      ${reader.chunkIndexes.length} (CRCs checked)`);
console.log(`metadata:    ${metadata.join(", ") || "-"}`);
console.log(`attachments: ${attachments.join(", ") || "-"}`);
console.log(`crc:         summary ok, data section ${dataCrc}`);
console.log(
  `stream:      ${[...recordTypes].map(([t, n]) => `${t} ${n}`).join(", ")}`,
);
if (problems.length > 0) {
  for (const p of problems) console.log(`PROBLEM: ${p}`);
  process.exit(1);
}
console.log("OK");
