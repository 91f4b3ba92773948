#!/usr/bin/env node
// Conformance check of an MCAP file written by fcs_mcap (fcs-record, fcs-mcap-selftest) with the
// official TypeScript reader, @mcap/core, and Foxglove's OMG IDL / CDR decoder.
//
//   node check-mcap.js FILE.mcap [--expect EXPECTED.json] [--trace TRACE.csv] [--dump-json OUT.json]
//                      [--attachments-out DIR]
//
// Checks, failing (exit 1) on the first class of problem found:
//   - McapIndexedReader opens the file through its summary (footer, summary CRC);
//   - the data section CRC in Data End matches the bytes; the chunk CRCs match (indexed read and
//     a full McapStreamReader pass, which also requires the closing footer and magic);
//   - one channel per topic, message encoding "cdr", schema encoding "omgidl";
//   - the message count per channel equals the Statistics record's (and both passes agree);
//   - every attachment reads through its Attachment Index with its CRC checked, every metadata
//     record through its Metadata Index, as many of each as the Statistics record counts and the
//     linear pass finds;
//   - every payload decodes with @foxglove/omgidl-serialization using the schema recorded in the
//     file (the IDL text), with the schema name as the root type;
//   - with --expect: the per-topic counts and the listed samples (index -> decoded value) match, and
//     the attachments and metadata listed (name, media type, times, data as hex; name, pairs);
//   - with --trace (an FCS run's trace.csv, lockstep): each loop topic has one message per step,
//     from its first recorded step to the run's last without a gap (a recorder that matched a
//     publisher late misses a prefix, which fcs-record reports), and the decoded x, r, v, u,
//     gamma of every step equal the trace's values exactly; --trace-complete: from step 0.
// --dump-json writes {topic: [decoded messages...]} for other checks (e.g. against trace.csv).
// --attachments-out DIR writes each attachment as DIR/<its name> and the metadata records as
// DIR/metadata.json ([{name, metadata: {key: value}}]), as the official reader read them.
"use strict";

const fs = require("fs");
const path = require("path");
const { plain } = require("./values.js");
// The packages come from the tests' npm workspace (deploy/install-deps.sh installs it), not from a
// build: without them, say how to get them (exit 2) rather than fail with a module stack trace.
function need(name) {
  try {
    return require(name);
  } catch (e) {
    if (e.code !== "MODULE_NOT_FOUND") throw e;
    console.error(`check-mcap.js: ${name} is not installed beside this script: run 'npm ci' in ${__dirname}, ` +
      "or deploy/install-deps.sh (the tests' workspace, tests/node_modules)");
    process.exit(2);
  }
}
const { McapIndexedReader, McapStreamReader } = need("@mcap/core");
const { crc32 } = need("@foxglove/crc");
const { parseIDL } = need("@foxglove/omgidl-parser");
const { MessageReader } = need("@foxglove/omgidl-serialization");
const zstd = need("@foxglove/wasm-zstd");
const lz4 = need("@foxglove/wasm-lz4");

function usage() {
  console.error("usage: node check-mcap.js FILE.mcap [--expect EXPECTED.json] [--trace TRACE.csv] [--dump-json OUT.json] " +
    "[--attachments-out DIR]");
  process.exit(2);
}

// IReadable over a file descriptor: random access reads, as McapIndexedReader wants.
class FileReadable {
  constructor(fd, size) {
    this.fd = fd;
    this.fileSize = size;
  }
  async size() {
    return BigInt(this.fileSize);
  }
  async read(offset, size) {
    const n = Number(size);
    const buf = Buffer.alloc(n);
    let done = 0;
    while (done < n) {
      const r = fs.readSync(this.fd, buf, done, n - done, Number(offset) + done);
      if (r === 0) throw new Error(`short read at ${Number(offset) + done}`);
      done += r;
    }
    return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
  }
}

const decompressHandlers = {
  zstd: (buffer, decompressedSize) => zstd.decompress(buffer, Number(decompressedSize)),
  lz4: (buffer, decompressedSize) => lz4(buffer, Number(decompressedSize)),
};


function deepEqual(a, b, path, diffs) {
  if (typeof a !== typeof b || Array.isArray(a) !== Array.isArray(b)) {
    diffs.push(`${path}: ${JSON.stringify(a)} != ${JSON.stringify(b)}`);
    return;
  }
  if (Array.isArray(a)) {
    if (a.length !== b.length) diffs.push(`${path}: length ${a.length} != ${b.length}`);
    for (let i = 0; i < Math.min(a.length, b.length); ++i) deepEqual(a[i], b[i], `${path}[${i}]`, diffs);
    return;
  }
  if (a && typeof a === "object") {
    for (const k of new Set([...Object.keys(a), ...Object.keys(b)]))
      deepEqual(a[k], b[k], `${path}.${k}`, diffs);
    return;
  }
  if (a !== b) diffs.push(`${path}: ${JSON.stringify(a)} != ${JSON.stringify(b)}`);
}

// The FCS loop topics: which field of the decoded sample holds which trace.csv columns.
const kSurfaces = ["left_elevon", "right_elevon", "pitch_flap", "left_amt", "right_amt"];
const kLoopFields = {
  "fcs/aircraft_state": ["x", ["alpha_rad", "beta_rad", "p_rad_s", "q_rad_s", "r_rad_s"]],
  "fcs/reference": ["r", ["alpha_ref_rad", "beta_ref_rad", "p_ref_rad_s"]],
  "fcs/virtual_command": ["v", ["v_roll_rad_s2", "v_pitch_rad_s2", "v_yaw_rad_s2"]],
  "fcs/surface_command": ["u", kSurfaces.map((s) => `u_${s}_rad`)],
  "fcs/surface_state": ["gamma", kSurfaces.map((s) => `gamma_${s}_rad`)],
};

function compareTrace(tracePath, topics, decoded, fail, complete) {
  const lines = fs.readFileSync(tracePath, "utf8").split("\n").filter((l) => l.length > 0);
  const header = lines[0].split(",");
  const col = new Map(header.map((h, i) => [h, i]));
  const rows = lines.slice(1).map((l) => l.split(",").map(Number));
  const stepCol = col.get("step");
  for (const [topic, [field, columns]] of Object.entries(kLoopFields)) {
    const id = topics.get(topic);
    if (id === undefined) {
      fail(`--trace: topic ${topic} is not in the file`);
      continue;
    }
    const values = decoded.get(id) ?? [];
    const first = values.length > 0 ? values[0].step : rows.length;
    if (complete && first !== 0) fail(`${topic}: the recording starts at step ${first}, not 0`);
    if (values.length !== rows.length - first)
      fail(`${topic}: ${values.length} messages from step ${first}, trace.csv has ${rows.length} steps`);
    else if (first > 0) console.log(`  ${topic}: recorded from step ${first} (the recorder matched its publisher late)`);
    values.forEach((v, i) => {
      if (v.step !== first + i && i < 5) fail(`${topic}: message ${i} is step ${v.step}, expected ${first + i}`);
    });
    let mismatches = 0;
    for (const v of values) {
      const row = rows[v.step];
      if (!row || row[stepCol] !== v.step) {
        if (mismatches++ < 5) fail(`${topic}: step ${v.step} is not in trace.csv`);
        continue;
      }
      columns.forEach((c, i) => {
        const expected = row[col.get(c)];
        if (v[field][i] !== expected && !(v[field][i] === 0 && expected === 0) && mismatches++ < 5)
          fail(`${topic} step ${v.step}: ${field}[${i}] = ${v[field][i]}, trace.csv ${c} = ${expected}`);
      });
    }
    if (mismatches > 5) fail(`${topic}: ${mismatches} values differ from trace.csv in all`);
  }
}

async function main() {
  const args = process.argv.slice(2);
  let file;
  let expectPath;
  let dumpPath;
  let tracePath;
  let traceComplete = false;
  let attachmentsOut;
  for (let i = 0; i < args.length; ++i) {
    if (args[i] === "--expect") expectPath = args[++i];
    else if (args[i] === "--trace") tracePath = args[++i];
    else if (args[i] === "--trace-complete") traceComplete = true;
    else if (args[i] === "--dump-json") dumpPath = args[++i];
    else if (args[i] === "--attachments-out") attachmentsOut = args[++i];
    else if (args[i].startsWith("--")) usage();
    else if (!file) file = args[i];
    else usage();
  }
  if (!file) usage();
  await zstd.isLoaded;
  await lz4.isLoaded;

  const failures = [];
  const fail = (msg) => failures.push(msg);
  const fd = fs.openSync(file, "r");
  const size = fs.fstatSync(fd).size;
  const readable = new FileReadable(fd, size);

  // 1. Indexed open: footer, summary, summary CRC.
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  if (reader.chunkIndexes.length === 0) fail("the summary has no Chunk Index records");
  if (!reader.statistics) fail("the summary has no Statistics record");

  // 2. Data section CRC.
  if (reader.dataSectionCrc == undefined) {
    fail("Data End has no data section CRC");
  } else {
    const data = await readable.read(0n, reader.dataEndOffset);
    const crc = crc32(data);
    if (crc !== reader.dataSectionCrc)
      fail(`data section CRC mismatch: computed ${crc}, Data End says ${reader.dataSectionCrc}`);
  }

  // 3. Channels and schemas.
  const topics = new Map();
  const decoders = new Map();
  for (const [id, ch] of reader.channelsById) {
    if (topics.has(ch.topic)) fail(`topic ${ch.topic} has two channels (${topics.get(ch.topic)} and ${id})`);
    topics.set(ch.topic, id);
    if (ch.messageEncoding !== "cdr") fail(`channel ${ch.topic}: message encoding '${ch.messageEncoding}', not 'cdr'`);
    const schema = reader.schemasById.get(ch.schemaId);
    if (!schema) {
      fail(`channel ${ch.topic}: schema ${ch.schemaId} is not in the summary`);
      continue;
    }
    if (schema.encoding !== "omgidl") fail(`schema ${schema.name}: encoding '${schema.encoding}', not 'omgidl'`);
    try {
      const defs = parseIDL(new TextDecoder().decode(schema.data));
      decoders.set(id, new MessageReader(schema.name, defs));
    } catch (e) {
      fail(`schema ${schema.name} (channel ${ch.topic}): cannot build a decoder: ${e.message}`);
    }
  }

  // 4. Every message through the index (chunk CRCs validated), decoded.
  const counts = new Map();
  const decoded = new Map();
  let decodeErrors = 0;
  for await (const msg of reader.readMessages({ validateCrcs: true })) {
    counts.set(msg.channelId, (counts.get(msg.channelId) ?? 0) + 1);
    const dec = decoders.get(msg.channelId);
    if (!dec) continue;
    try {
      const value = plain(dec.readMessage(msg.data));
      if (!decoded.has(msg.channelId)) decoded.set(msg.channelId, []);
      decoded.get(msg.channelId).push(value);
    } catch (e) {
      if (decodeErrors++ < 5)
        fail(`${reader.channelsById.get(msg.channelId).topic}: message at log time ${msg.logTime} does not decode: ${e.message}`);
    }
  }
  if (decodeErrors > 5) fail(`... ${decodeErrors} messages did not decode in all`);
  const stats = reader.statistics;
  if (stats) {
    let total = 0;
    for (const n of counts.values()) total += n;
    if (BigInt(total) !== stats.messageCount) fail(`read ${total} messages, Statistics says ${stats.messageCount}`);
    for (const [id, n] of stats.channelMessageCounts) {
      const got = counts.get(id) ?? 0;
      if (BigInt(got) !== n) fail(`channel ${id}: read ${got} messages, Statistics says ${n}`);
    }
    if (stats.chunkCount !== reader.chunkIndexes.length)
      fail(`Statistics counts ${stats.chunkCount} chunks, the summary indexes ${reader.chunkIndexes.length}`);
  }

  // 4b. Attachments and metadata through their indexes (attachment CRCs validated).
  const attachments = [];
  for await (const a of reader.readAttachments({ validateCrcs: true })) attachments.push(a);
  const metadata = [];
  for await (const m of reader.readMetadata()) metadata.push(m);
  if (attachments.length !== reader.attachmentIndexes.length)
    fail(`read ${attachments.length} attachments, the summary indexes ${reader.attachmentIndexes.length}`);
  if (metadata.length !== reader.metadataIndexes.length)
    fail(`read ${metadata.length} metadata records, the summary indexes ${reader.metadataIndexes.length}`);
  if (stats && stats.attachmentCount !== attachments.length)
    fail(`read ${attachments.length} attachments, Statistics says ${stats.attachmentCount}`);
  if (stats && stats.metadataCount !== metadata.length)
    fail(`read ${metadata.length} metadata records, Statistics says ${stats.metadataCount}`);

  // 5. A full linear pass with the stream reader: every record, chunk and attachment CRCs, footer, magic.
  let streamAttachments = 0;
  let streamMetadata = 0;
  {
    const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
    const streamCounts = new Map();
    let dataEnd = false;
    const chunkSize = 1 << 20;
    for (let off = 0; off < size; off += chunkSize) {
      stream.append(await readable.read(BigInt(off), BigInt(Math.min(chunkSize, size - off))));
      let rec;
      while ((rec = stream.nextRecord())) {
        if (rec.type === "Message") streamCounts.set(rec.channelId, (streamCounts.get(rec.channelId) ?? 0) + 1);
        if (rec.type === "DataEnd") dataEnd = true;
        if (rec.type === "Attachment") streamAttachments++;
        if (rec.type === "Metadata") streamMetadata++;
      }
    }
    if (!stream.done()) fail("McapStreamReader: the file does not end in a valid footer and magic");
    if (!dataEnd) fail("McapStreamReader: no Data End record");
    for (const [id, n] of counts)
      if ((streamCounts.get(id) ?? 0) !== n) fail(`channel ${id}: stream pass read ${streamCounts.get(id) ?? 0}, indexed ${n}`);
    if (streamAttachments !== attachments.length || streamMetadata !== metadata.length)
      fail(`stream pass read ${streamAttachments} attachments and ${streamMetadata} metadata records, ` +
        `indexed ${attachments.length} and ${metadata.length}`);
  }

  // 6. Expectations.
  if (expectPath) {
    const expect = JSON.parse(fs.readFileSync(expectPath, "utf8"));
    for (const [topic, e] of Object.entries(expect.topics)) {
      const id = topics.get(topic);
      if (id === undefined) {
        fail(`expected topic ${topic} is not in the file`);
        continue;
      }
      const schema = reader.schemasById.get(reader.channelsById.get(id).schemaId);
      if (e.schema && schema && schema.name !== e.schema) fail(`${topic}: schema ${schema.name}, expected ${e.schema}`);
      const got = counts.get(id) ?? 0;
      if (e.count !== undefined && got !== e.count) fail(`${topic}: ${got} messages, expected ${e.count}`);
      for (const s of e.samples ?? []) {
        const values = decoded.get(id) ?? [];
        if (s.index >= values.length) {
          fail(`${topic}: no message #${s.index}`);
          continue;
        }
        const diffs = [];
        deepEqual(values[s.index], s.value, `${topic}#${s.index}`, diffs);
        for (const d of diffs.slice(0, 5)) fail(`decoded value differs: ${d}`);
      }
    }
    for (const topic of topics.keys())
      if (!(topic in expect.topics)) fail(`topic ${topic} in the file is not expected`);
    if (expect.attachments) {
      const got = attachments.map((a) => ({
        name: a.name,
        media_type: a.mediaType,
        log_time: String(a.logTime),
        create_time: String(a.createTime),
        data_hex: Buffer.from(a.data).toString("hex"),
      }));
      const diffs = [];
      deepEqual(got, expect.attachments, "attachments", diffs);
      for (const d of diffs.slice(0, 5)) fail(`attachment differs: ${d}`);
    }
    if (expect.metadata) {
      const got = metadata.map((m) => ({ name: m.name, metadata: Object.fromEntries(m.metadata) }));
      const diffs = [];
      deepEqual(got, expect.metadata, "metadata", diffs);
      for (const d of diffs.slice(0, 5)) fail(`metadata differs: ${d}`);
    }
  }

  if (attachmentsOut) {
    for (const a of attachments) {
      const target = path.resolve(attachmentsOut, a.name);
      if (!target.startsWith(path.resolve(attachmentsOut) + path.sep)) {
        fail(`attachment name '${a.name}' leads outside ${attachmentsOut}`);
        continue;
      }
      fs.mkdirSync(path.dirname(target), { recursive: true });
      fs.writeFileSync(target, a.data);
    }
    fs.mkdirSync(attachmentsOut, { recursive: true });
    fs.writeFileSync(path.join(attachmentsOut, "metadata.json"),
      JSON.stringify(metadata.map((m) => ({ name: m.name, metadata: Object.fromEntries(m.metadata) }))));
  }

  if (tracePath) compareTrace(tracePath, topics, decoded, fail, traceComplete);

  if (dumpPath) {
    const out = {};
    for (const [id, values] of decoded) out[reader.channelsById.get(id).topic] = values;
    fs.writeFileSync(dumpPath, JSON.stringify(out));
  }

  fs.closeSync(fd);
  const lines = [];
  for (const [topic, id] of [...topics].sort()) {
    const ch = reader.channelsById.get(id);
    const schema = reader.schemasById.get(ch.schemaId);
    lines.push(`  ${topic}: ${counts.get(id) ?? 0} messages (${schema ? schema.name : "no schema"})`);
  }
  console.log(
    `${file}: ${size} bytes, ${reader.chunkIndexes.length} chunks, library '${reader.header.library}', ` +
      `compression ${[...new Set(reader.chunkIndexes.map((c) => c.compression || "none"))].join("/")}`,
  );
  console.log(lines.join("\n"));
  console.log(`  ${attachments.length} attachments, ${metadata.length} metadata records`);
  if (failures.length > 0) {
    console.error(`FAIL: ${failures.length} problem(s):`);
    for (const f of failures) console.error(`  - ${f}`);
    process.exit(1);
  }
  console.log("OK: @mcap/core reads it indexed, CRCs match, counts match, every payload decodes, the attachments and metadata read");
}

main().catch((e) => {
  console.error(`FAIL: ${e.stack || e.message}`);
  process.exit(1);
});
