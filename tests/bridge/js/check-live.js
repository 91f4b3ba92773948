#!/usr/bin/env node
// A Foxglove client of fcs-bridge during a lockstep run, checked against the run's trace.csv.
//
//   node check-live.js --url ws://127.0.0.1:PORT --subprotocol foxglove.websocket.v1|foxglove.sdk.v1
//                      --ready FILE --done FILE [--trace TRACE.csv] [--summary OUT.json]
//
// Connects offering only --subprotocol (which the server must select), subscribes to every channel
// it advertises, writes --ready, and takes messages until --done exists (the test creates it once
// the run is over); then checks, exiting 1 on any failure:
//   - serverInfo declares `time`; every FCS topic is advertised once as cdr / omgidl with the IDL;
//   - every advertised channel delivered messages (not with --any-channels);
//   - with --trace (a lockstep run's): fcs/aircraft_state, fcs/reference, fcs/surface_command,
//     fcs/surface_state decoded with @foxglove/omgidl-serialization have one message per step from
//     their first step to the trace's last, equal to trace.csv's x, r, u, gamma exactly, each stamped
//     with its sim time (ns), and the time messages rise to the run's last sim time (after the
//     previous run's, when the bridge saw one). The services do not wait for the bridge (as they
//     wait for fcs-record with --await-recorder), so its readers may match a producer after step
//     0: the first step may be as late as --max-first-step (default 0);
//   - the dashboard's own decoder (web/dashboard/idl-cdr.mjs) decodes every message of every
//     channel to the same values as the official decoder;
//   - the bridge dropped nothing of this client's (no drop status), unless --allow-drops;
//   - with --final-statuses N: the last fcs/service_status of N services says FINISHED (and of no
//     more: a service of an earlier run does not show), or the bridge said why not (a stall, steps
//     missing on the bus, messages dropped: its status ids fcs-bridge.stall, .bus-missing, .dropped,
//     .bus-dropped).
"use strict";

const fs = require("fs");
const path = require("path");
const { parseArgs, connect, decoders, plain, readTrace, waitForFile, kTopics, kOnDemand } = require("./lib.js");

const kSurfaces = ["left_elevon", "right_elevon", "pitch_flap", "left_amt", "right_amt"];
const kLoopFields = {
  "fcs/aircraft_state": ["x", ["alpha_rad", "beta_rad", "p_rad_s", "q_rad_s", "r_rad_s"]],
  "fcs/reference": ["r", ["alpha_ref_rad", "beta_ref_rad", "p_ref_rad_s"]],
  "fcs/surface_command": ["u", kSurfaces.map((s) => `u_${s}_rad`)],
  "fcs/surface_state": ["gamma", kSurfaces.map((s) => `gamma_${s}_rad`)],
};
async function main() {
  const o = parseArgs(process.argv.slice(2), { url: "", subprotocol: "", ready: "", done: "", trace: "", summary: "",
    max_first_step: "0", allow_drops: false, final_statuses: "", any_channels: false });
  if (!o.url || !o.subprotocol || !o.ready || !o.done) throw new Error("missing option (see the header)");
  const failures = [];
  const fail = (m) => {
    failures.push(m);
    console.error(`FAIL: ${m}`);
  };

  const s = await connect(o.url, o.subprotocol);
  if (s.ws.protocol !== o.subprotocol) fail(`the server selected subprotocol '${s.ws.protocol}', not '${o.subprotocol}'`);
  const received = new Map();  // channel id -> [{ time, data }]
  const bySub = new Map();
  for (const [id] of s.channels) {
    bySub.set(s.client.subscribe(id), id);
    received.set(id, []);
  }
  s.client.on("message", (m) => {
    const id = bySub.get(m.subscriptionId);
    // Copied: the event's view points into the websocket's frame.
    received.get(id).push({ time: m.timestamp, data: new Uint8Array(m.data.buffer.slice(m.data.byteOffset, m.data.byteOffset + m.data.byteLength)) });
  });
  fs.writeFileSync(o.ready, "subscribed\n");
  await waitForFile(o.done, 600000);
  await new Promise((r) => setTimeout(r, 300));  // what is still in flight
  s.client.close();

  // The advertisement.
  const caps = s.serverInfo.capabilities ?? [];
  if (!caps.includes("time")) fail(`serverInfo capabilities ${JSON.stringify(caps)} lack "time"`);
  const topics = [...s.channels.values()].map((c) => c.topic).sort();
  if (JSON.stringify(topics) !== JSON.stringify([...kTopics].sort())) fail(`advertised topics ${topics}`);
  const idl = fs.readFileSync(path.join(process.env.FCS_SOURCE_DIR, "idl/fcs.idl"), "utf8");
  for (const c of s.channels.values()) {
    if (c.encoding !== "cdr" || c.schemaEncoding !== "omgidl" || c.schema !== idl || !c.schemaName.startsWith("fcs::msg::"))
      fail(`${c.topic}: advertised as ${c.encoding}/${c.schemaEncoding} ${c.schemaName}, schema ${c.schema === idl ? "= idl/fcs.idl" : "differs from idl/fcs.idl"}`);
  }
  const topicOf = new Map([...s.channels].map(([id, c]) => [c.topic, id]));
  if (!o.any_channels)
    for (const [id, list] of received)
      if (list.length === 0 && !kOnDemand.has(s.channels.get(id).topic)) fail(`${s.channels.get(id).topic}: no message received`);

  // Decoded, against trace.csv.
  const official = decoders(s.channels);
  const { idlReaders } = await dashboardDecoders(s.channels);
  const { col, rows } = o.trace ? readTrace(o.trace) : { col: new Map(), rows: [] };
  const counts = {};
  let crossChecked = 0;
  let crossMismatches = 0;
  const firstSteps = {};
  for (const [id, list] of received) {
    const topic = s.channels.get(id).topic;
    counts[topic] = list.length;
    const decoded = [];
    for (const m of list) {
      const a = plain(official.get(id).readMessage(m.data));
      const b = plain(idlReaders.get(id)(m.data));
      const where = firstDifference(a, b, "");
      if (where !== null && crossMismatches++ === 0) fail(`${topic}: the dashboard decoder differs from the official one at ${where}`);
      crossChecked++;
      decoded.push({ value: a, time: m.time });
    }
    if (!o.trace || !(topic in kLoopFields)) continue;
    const [field, columns] = kLoopFields[topic];
    const first = decoded.length ? decoded[0].value.step : -1;
    firstSteps[topic] = first;
    if (first < 0 || first > Number(o.max_first_step)) fail(`${topic}: the first message is step ${first}, expected 0..${o.max_first_step}`);
    if (decoded.length !== rows.length - first) fail(`${topic}: ${decoded.length} messages from step ${first}, trace.csv has ${rows.length} steps`);
    let bad = 0;
    decoded.forEach(({ value: v, time }, i) => {
      const row = rows[v.step];
      const problems = [];
      if (v.step !== first + i) problems.push(`message ${i} is step ${v.step}, expected ${first + i}`);
      if (!row) problems.push(`step ${v.step} is not in trace.csv`);
      else {
        if (v.sim_time_s !== row[col.get("t_s")]) problems.push(`sim_time_s ${v.sim_time_s} != t_s ${row[col.get("t_s")]}`);
        columns.forEach((c, k) => {
          if (v[field][k] !== row[col.get(c)]) problems.push(`${field}[${k}] = ${v[field][k]}, trace ${c} = ${row[col.get(c)]}`);
        });
      }
      if (BigInt(time) !== BigInt(Math.round(v.sim_time_s * 1e9))) problems.push(`stamped ${time} ns, sim time ${v.sim_time_s} s`);
      if (problems.length && bad++ < 3) fail(`${topic} step ${v.step}: ${problems.join("; ")}`);
    });
    if (bad > 3) fail(`${topic}: ${bad} messages differ from trace.csv in all`);
  }

  const times = s.times.map((t) => Number(t) / 1e9);
  if (times.length < 2 && !o.any_channels) fail(`only ${times.length} time messages`);
  // The first time message may be a previous run's (the bridge outlives runs): the clock then
  // starts over once, at the new run's first step.
  const back = times.filter((t, i) => i > 0 && t < times[i - 1]).length;
  if (back > 1 || (back === 1 && !(times[1] < times[0]))) fail(`time messages went backwards ${back} times`);
  if (crossMismatches > 0) fail(`${crossMismatches} messages decoded differently by the dashboard's decoder`);
  if (o.trace) {
    const lastT = rows.length ? rows[rows.length - 1][col.get("t_s")] : 0;
    if (times.length && Math.abs(times[times.length - 1] - lastT) > 1e-6) fail(`the last time message says ${times[times.length - 1]} s, the run ended at ${lastT} s`);
  }
  const drops = s.statuses.filter((x) => /dropped/.test(x.message));
  if (drops.length && !o.allow_drops) fail(`the bridge dropped messages of this client: ${drops[0].message}`);
  let finals = null;
  const explained = s.statuses.filter((x) => /^fcs-bridge\.(stall|bus-missing|dropped|bus-dropped)$/.test(x.id ?? ""));
  if (o.final_statuses) {
    // The last status of each service (the latest run's: the bridge announces a new run first).
    const finished = enumIndex(idl, "ServiceState", "SERVICE_FINISHED");
    const last = new Map();
    const statusChannel = topicOf.get("fcs/service_status");
    for (const m of received.get(statusChannel) ?? []) {
      const v = plain(official.get(statusChannel).readMessage(m.data));
      last.set(v.service, v.state);
    }
    finals = [...last].filter(([, st]) => st === finished).map(([n]) => n).sort();
    const want = Number(o.final_statuses);
    if ((finals.length !== want || last.size !== want) && explained.length === 0)
      fail(`final statuses: ${finals.length} FINISHED of ${last.size} services (${[...last.keys()].sort()}), expected ${want}, and the bridge reported nothing that explains it`);
  }

  const summary = { finished: finals, explained: explained.map((x) => x.message), subprotocol: s.ws.protocol, steps: o.trace ? rows.length : null, first_steps: firstSteps, messages: counts, time_messages: times.length,
    last_time_s: times[times.length - 1], drop_statuses: drops.length, cross_checked_messages: crossChecked, statuses: s.statuses.map((x) => x.message), failures };
  if (o.summary) fs.writeFileSync(o.summary, JSON.stringify(summary, null, 2));
  console.log(`check-live (${s.ws.protocol}): messages ${JSON.stringify(counts)}; ` +
    `${times.length} time messages up to ${summary.last_time_s} s; ${crossChecked - crossMismatches} of ${crossChecked} messages decoded alike by both decoders`);
  if (failures.length) process.exit(1);
  console.log(`check-live (${s.ws.protocol}): every channel received${o.trace ? `; aircraft_state, reference, ` +
    `surface_command, surface_state equal trace.csv step for step (of ${rows.length} steps, from steps ` +
    `${JSON.stringify(firstSteps)})` : ""}`);
}

// The position of a value in an enum of the IDL text (as CDR encodes it).
function enumIndex(idl, name, value) {
  const m = new RegExp(`enum ${name}\\s*\\{([^}]*)\\}`).exec(idl);
  if (!m) throw new Error(`no enum ${name} in the IDL`);
  const names = m[1].replace(/\/\/.*$/gm, "").split(",").map((x) => x.trim()).filter((x) => x);
  return names.indexOf(value);
}

// The path of the first value that differs between two decoded messages ("" for the whole), or null.
function firstDifference(a, b, at) {
  if (typeof a !== typeof b || Array.isArray(a) !== Array.isArray(b) || (a === null) !== (b === null))
    return `${at || "."}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`;
  if (a && typeof a === "object") {
    const keys = new Set([...Object.keys(a), ...Object.keys(b)]);
    for (const k of keys) {
      const d = firstDifference(a[k], b[k], `${at}.${k}`);
      if (d !== null) return d;
    }
    return null;
  }
  return Object.is(a, b) || a === b ? null : `${at}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`;
}

// The dashboard's decoder (an ES module), one reader per channel.
async function dashboardDecoders(channels) {
  const mod = await import(path.join(process.env.FCS_SOURCE_DIR, "web/dashboard/idl-cdr.mjs"));
  const idlReaders = new Map();
  for (const [id, c] of channels) idlReaders.set(id, mod.makeReader(mod.parseIdl(c.schema), c.schemaName));
  return { idlReaders };
}

main().catch((e) => {
  console.error(`check-live: ${e.stack ?? e}`);
  process.exit(1);
});
