#!/usr/bin/env node
// The reverse conformance direction: writes MCAP files with the official TypeScript writer
// (@mcap/core McapWriter) in the layouts other tools produce -- chunked zstd / lz4 / none,
// unchunked, schemas repeated in chunks, attachments and metadata in the data section -- for
// fcs_mcap's reader to read (fcs-mcap-selftest --check).
//
//   node write-mcap.js OUT_DIR      writes OUT_DIR/ts-<layout>.mcap and prints one line per file:
//                                   "FILE TOPIC=COUNT,TOPIC=COUNT" (what a reader must find).
"use strict";

const fs = require("fs");
const path = require("path");
const { McapWriter } = require("@mcap/core");
const zstd = require("@foxglove/wasm-zstd");

class FileWritable {
  constructor(file) {
    this.fd = fs.openSync(file, "w");
    this.pos = 0n;
  }
  async write(buffer) {
    fs.writeSync(this.fd, buffer);
    this.pos += BigInt(buffer.byteLength);
  }
  position() {
    return this.pos;
  }
  close() {
    fs.closeSync(this.fd);
  }
}

const layouts = {
  "chunked-zstd": { useChunks: true, chunkSize: 4096, compressChunk: (d) => ({ compression: "zstd", compressedData: zstd.compress(d, 3) }) },
  "chunked-none": { useChunks: true, chunkSize: 4096 },
  "chunked-repeat": { useChunks: true, chunkSize: 2048, repeatSchemas: true, repeatChannels: true },
  // Unchunked, @mcap/core 2.2.2's writer indexes an attachment at the offset where its buffered
  // messages start (its own reader refuses that index too): no attachment index, which readers then
  // find by a linear pass.
  unchunked: { useChunks: false, useChunkIndex: false, useMessageIndex: false, useAttachmentIndex: false },
};

async function writeFile(file, options) {
  const writable = new FileWritable(file);
  const writer = new McapWriter({ writable, useStatistics: true, useSummaryOffsets: true, ...options });
  await writer.start({ profile: "", library: "@mcap/core McapWriter" });
  const idl = "module t { struct A { long long step; double x[3]; }; };";
  const schemaId = await writer.registerSchema({ name: "t::A", encoding: "omgidl", data: new TextEncoder().encode(idl) });
  const a = await writer.registerChannel({ topic: "ts/a", schemaId, messageEncoding: "cdr", metadata: new Map([["k", "v"]]) });
  const b = await writer.registerChannel({ topic: "ts/b", schemaId: 0, messageEncoding: "json", metadata: new Map() });
  const counts = { "ts/a": 0, "ts/b": 0 };
  for (let i = 0; i < 700; ++i) {
    const t = 1000000000n + BigInt(i) * 1000000n;
    const data = new Uint8Array(4 + 8 + 24);
    data.set([0, 1, 0, 0]);
    new DataView(data.buffer).setBigInt64(4, BigInt(i), true);
    await writer.addMessage({ channelId: a, sequence: i, logTime: t, publishTime: t, data });
    counts["ts/a"]++;
    if (i % 7 === 0) {
      await writer.addMessage({ channelId: b, sequence: i, logTime: t + 10n, publishTime: t, data: new TextEncoder().encode(`{"i":${i}}`) });
      counts["ts/b"]++;
    }
    if (i === 350) {
      await writer.addAttachment({ name: "note.txt", logTime: t, createTime: t, mediaType: "text/plain", data: new TextEncoder().encode("hello") });
      await writer.addMetadata({ name: "run", metadata: new Map([["scenario", "test"]]) });
    }
  }
  await writer.end();
  writable.close();
  return counts;
}

async function main() {
  const out = process.argv[2];
  if (!out) {
    console.error("usage: node write-mcap.js OUT_DIR");
    process.exit(2);
  }
  await zstd.isLoaded;
  fs.mkdirSync(out, { recursive: true });
  for (const [name, options] of Object.entries(layouts)) {
    const file = path.join(out, `ts-${name}.mcap`);
    const counts = await writeFile(file, options);
    console.log(`${file} ${Object.entries(counts).map(([t, n]) => `${t}=${n}`).join(",")}`);
  }
}

main().catch((e) => {
  console.error(`FAIL: ${e.stack || e.message}`);
  process.exit(1);
});
