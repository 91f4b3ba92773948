#!/usr/bin/env node
// Publishes fault commands through fcs-bridge as a Foxglove client would: advertise a client channel
// on fcs/fault_command with encoding json, then send each command as a client message.
//
//   node fault-client.js --url ws://127.0.0.1:PORT --commands COMMANDS.json --ready FILE --done FILE --out STATUSES.json
//
// COMMANDS.json: an array of commands (objects, sent as JSON text; a string is sent as it is). Writes
// --ready once every command is sent and answered by a status, keeps listening until --done exists
// (actuator_bank's acknowledgements come once the run is up), then writes every status message it
// got to --out: [{level, message}].
"use strict";

const fs = require("fs");
const { parseArgs, connect, waitForFile, sleep } = require("./lib.js");

async function main() {
  const o = parseArgs(process.argv.slice(2), { url: "", subprotocol: "foxglove.sdk.v1", commands: "", ready: "", done: "", out: "" });
  const commands = JSON.parse(fs.readFileSync(o.commands, "utf8"));
  const s = await connect(o.url, o.subprotocol);
  // The bridge handles a client's messages in order: the advertisement before the commands on it.
  const channel = s.client.advertise({ topic: "fcs/fault_command", encoding: "json", schemaName: "fcs::msg::FaultCommand" });
  const encoder = new TextEncoder();
  for (const c of commands) {
    const before = s.statuses.length;
    s.client.sendMessage(channel, encoder.encode(typeof c === "string" ? c : JSON.stringify(c)));
    for (let waited = 0; s.statuses.length === before && waited < 5000; waited += 20) await sleep(20);
    if (s.statuses.length === before) throw new Error(`no status answered ${JSON.stringify(c)}`);
  }
  fs.writeFileSync(o.ready, "sent\n");
  await waitForFile(o.done, 600000);
  s.client.close();
  const statuses = s.statuses.map(({ level, message }) => ({ level, message }));
  fs.writeFileSync(o.out, JSON.stringify(statuses, null, 2));
  for (const x of statuses) console.log(`fault-client: status level ${x.level}: ${x.message}`);
}

main().catch((e) => {
  console.error(`fault-client: ${e.stack ?? e}`);
  process.exit(1);
});
