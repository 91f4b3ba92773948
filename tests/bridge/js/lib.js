// Shared by the bridge's node tests: a Foxglove client (the official @foxglove/ws-protocol over the
// `ws` package) on a chosen subprotocol, the official OMG IDL decoder, trace.csv, and a done-file
// that the test script creates when the run is over.
"use strict";

const fs = require("fs");
const { plain } = require("../../mcap/js/values.js");
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

// Every topic the bridge advertises (the bus table's, docs/BUS.md).
const kTopics = ["fcs/aircraft_state", "fcs/reference", "fcs/virtual_command", "fcs/surface_command",
  "fcs/surface_state", "fcs/surface_diagnosis", "fcs/surface_health", "fcs/fault_command", "fcs/service_status",
  "fcs/event", "fcs/parameter_request", "fcs/parameter_ack", "fcs/parameter_value"];
// Advertised, but carried only when someone tunes the run (fcs-param): no message is required there.
const kOnDemand = new Set(["fcs/parameter_request", "fcs/parameter_ack", "fcs/parameter_value"]);

function parseArgs(argv, spec) {
  const out = { ...spec };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (!a.startsWith("--")) throw new Error(`unexpected argument '${a}'`);
    const key = a.slice(2).replace(/-/g, "_");
    if (!(key in spec)) throw new Error(`unknown option ${a}`);
    out[key] = typeof spec[key] === "boolean" ? true : argv[++i];
  }
  return out;
}

// Opens ws://URL offering exactly `subprotocol`. Resolves once serverInfo and advertise arrived:
// { client, ws, serverInfo, channels (Map id -> channel), statuses [], times [] }.
function connect(url, subprotocol, { timeoutMs = 10000 } = {}) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, [subprotocol]);
    const client = new FoxgloveClient({ ws });
    const session = { client, ws, serverInfo: null, channels: new Map(), statuses: [], times: [] };
    const timer = setTimeout(() => reject(new Error(`${url}: no serverInfo and advertise within ${timeoutMs} ms`)), timeoutMs);
    client.on("error", (e) => reject(e));
    client.on("serverInfo", (info) => {
      session.serverInfo = info;
    });
    client.on("status", (s) => session.statuses.push({ ...s, at: Date.now() }));
    client.on("time", (t) => session.times.push(t.timestamp));
    client.on("advertise", (channels) => {
      for (const c of channels) session.channels.set(c.id, c);
      if (session.serverInfo) {
        clearTimeout(timer);
        resolve(session);
      }
    });
  });
}

// One official decoder per channel, from the schema the bridge advertised.
function decoders(channels) {
  const out = new Map();
  for (const [id, c] of channels) {
    if (c.encoding !== "cdr" || c.schemaEncoding !== "omgidl") throw new Error(`${c.topic}: encoding ${c.encoding}/${c.schemaEncoding}`);
    out.set(id, new MessageReader(c.schemaName, parseIDL(c.schema)));
  }
  return out;
}


function readTrace(path) {
  const lines = fs.readFileSync(path, "utf8").split("\n").filter((l) => l.length > 0);
  const header = lines[0].split(",");
  const col = new Map(header.map((h, i) => [h, i]));
  const rows = lines.slice(1).map((l) => l.split(",").map(Number));
  return { col, rows };
}

function waitForFile(path, timeoutMs) {
  return new Promise((resolve, reject) => {
    const start = Date.now();
    const poll = setInterval(() => {
      if (fs.existsSync(path)) {
        clearInterval(poll);
        resolve();
      } else if (Date.now() - start > timeoutMs) {
        clearInterval(poll);
        reject(new Error(`${path} did not appear within ${timeoutMs} ms`));
      }
    }, 50);
  });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

module.exports = { kTopics, kOnDemand, parseArgs, connect, decoders, plain, readTrace, waitForFile, sleep };
