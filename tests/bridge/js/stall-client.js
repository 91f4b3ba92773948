#!/usr/bin/env node
// A deliberately stalled Foxglove client: subscribes to every channel, writes --ready, then stops
// reading its socket (the kernel's buffers fill, then the bridge's) until --done exists; then reads
// everything the bridge still holds for it and reports.
//
//   node stall-client.js --url ws://127.0.0.1:PORT --subprotocol P --ready FILE --done FILE [--summary OUT.json]
//                        [--require-drops]
//
// With --require-drops it exits 1 unless the bridge told it, in a status message, that it dropped
// its oldest messages (the run must then outlast what the kernel and the bridge buffer for it).
"use strict";

const fs = require("fs");
const { parseArgs, connect, waitForFile, sleep } = require("./lib.js");

async function main() {
  const o = parseArgs(process.argv.slice(2), { url: "", subprotocol: "foxglove.websocket.v1", ready: "", done: "", summary: "",
    require_drops: false });
  const s = await connect(o.url, o.subprotocol);
  let messages = 0;
  let lastMessageAt = Date.now();
  s.client.on("message", () => {
    messages++;
    lastMessageAt = Date.now();
  });
  for (const [id] of s.channels) s.client.subscribe(id);
  // The subscriptions handed to the kernel (reading stops below, writing does not).
  for (let waited = 0; s.ws.bufferedAmount > 0 && waited < 5000; waited += 10) await sleep(10);
  if (s.ws.bufferedAmount > 0) throw new Error("the subscriptions were not sent within 5 s");
  s.ws._socket.pause();  // stop reading: nothing more is taken off the socket
  const stalledAt = messages;
  fs.writeFileSync(o.ready, "stalled\n");
  await waitForFile(o.done, 600000);
  s.ws._socket.resume();
  // Read what is left until nothing has come for a second (at most 20 s).
  const resumedAt = Date.now();
  lastMessageAt = resumedAt;
  while (Date.now() - lastMessageAt < 1000 && Date.now() - resumedAt < 20000) await sleep(100);
  s.client.close();
  const drops = s.statuses.filter((x) => /reads too slowly: dropped/.test(x.message));
  const summary = { messages_before_stall: stalledAt, messages, drop_statuses: drops.map((x) => x.message) };
  if (o.summary) fs.writeFileSync(o.summary, JSON.stringify(summary, null, 2));
  console.log(`stall-client: ${stalledAt} messages before the stall, ${messages} in all; ` +
    `${drops.length} drop statuses${drops.length ? `, the last: "${drops[drops.length - 1].message}"` : ""}`);
  process.exit(drops.length > 0 || !o.require_drops ? 0 : 1);
}

main().catch((e) => {
  console.error(`stall-client: ${e.stack ?? e}`);
  process.exit(1);
});
