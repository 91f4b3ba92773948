// The FCS dashboard: a Foxglove WebSocket client (protocol v1) of the fcs-bridge that serves this
// page. Messages are decoded with the IDL the bridge advertises (idl-cdr.mjs) into buffers; plots
// and tables are redrawn from those buffers at dashboard.redraw_rate_hz (config/bridge.yaml, sent
// in serverInfo's metadata), never per message. With fcs-bridge --allow-parameter-changes the
// parameter panel sets run-time parameters (fcs/parameter_request); with --overlay the plots draw a
// re-flight's trace.csv (fcs-refly) over the run.
import { enumNames, makeReader, parseIdl } from "./idl-cdr.mjs";
import { linePath } from "./line-path.mjs";

const SURFACES = ["left_elevon", "right_elevon", "pitch_flap", "left_amt", "right_amt"];
const DEG = 180 / Math.PI;
const COLORS = { value: "#1f5fbf", ref: "#d9480f", overlay: "#2b8a3e" };
const FAULT_CHANNEL = 1;      // our client channels: fcs/fault_command
const PARAMETER_CHANNEL = 2;  // and fcs/parameter_request
const OVERLAY_URL = "/overlay/trace.csv";
// The topics the page shows; the others' messages are counted, not decoded.
const DECODED = new Set(["fcs/aircraft_state", "fcs/reference", "fcs/surface_command", "fcs/surface_state",
  "fcs/service_status", "fcs/surface_health", "fcs/surface_diagnosis", "fcs/event", "fcs/parameter_value",
  "fcs/parameter_ack"]);

// config/bridge.yaml's dashboard section, from serverInfo's metadata; nothing is drawn before it came.
const SETTINGS = ["redraw_rate_hz", "table_refresh_hz", "history_s", "line_gap_s", "rate_window_s",
  "status_alive_timeout_s", "events_shown"];
const settings = {};
let settingsLoaded = false;
const $ = (id) => document.getElementById(id);

// ---- buffers ----

// Time-stamped samples of one line, trimmed to the plot's history.
class Series {
  constructor() {
    this.t = [];
    this.y = [];
  }
  push(t, y) {
    if (this.t.length > 0 && t < this.t[this.t.length - 1] - 1) {
      this.t.length = 0;  // a new run (sim time went back): start over
      this.y.length = 0;
    }
    this.t.push(t);
    this.y.push(y);
  }
  trim(from) {
    let n = 0;
    while (n < this.t.length && this.t[n] < from) n++;
    if (n > 4096 || n === this.t.length) {
      this.t.splice(0, n);
      this.y.splice(0, n);
    }
  }
}

class Plot {
  constructor(parent, id, title, unit, lines) {
    this.lines = lines.map((l) => ({ ...l, series: new Series() }));
    this.el = document.createElement("div");
    this.el.className = "plot";
    this.el.id = id;
    this.el.dataset.points = "0";
    const legend = this.lines.map((l) => `<span style="color:${l.color}">━ ${l.label}</span>`).join("");
    this.el.innerHTML = `<h3>${title} (${unit})<span class="legend">${legend}</span></h3><canvas></canvas>`;
    parent.appendChild(this.el);
    this.canvas = this.el.querySelector("canvas");
    this.points = 0;
    this.overlay = null;  // { t, y }: a re-flight's line over the run's sim time
  }
  setOverlay(t, y) {
    this.overlay = { t, y };
    this.el.dataset.overlayPoints = "0";
    this.el.querySelector(".legend").insertAdjacentHTML("beforeend",
      `<span style="color:${COLORS.overlay}">┅ re-flight</span>`);
  }
  push(line, t, y) {
    this.lines[line].series.push(t, y);
    this.points++;
  }
  draw() {
    const c = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(c.clientWidth * dpr));
    const h = Math.max(1, Math.round(c.clientHeight * dpr));
    if (c.width !== w || c.height !== h) {
      c.width = w;
      c.height = h;
    }
    const g = c.getContext("2d");
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    const W = c.clientWidth;
    const H = c.clientHeight;
    g.clearRect(0, 0, W, H);
    this.el.dataset.points = String(this.points);
    let tMax = -Infinity;
    for (const l of this.lines) if (l.series.t.length) tMax = Math.max(tMax, l.series.t[l.series.t.length - 1]);
    if (!Number.isFinite(tMax)) {
      g.fillStyle = "#8a93a6";
      g.fillText("waiting for data", 10, H / 2);
      return;
    }
    // The window: the last history_s of sim time, filling from the run's start until it is full.
    let tFirst = Infinity;
    for (const l of this.lines) {
      l.series.trim(tMax - settings.history_s);
      if (l.series.t.length) tFirst = Math.min(tFirst, l.series.t[0]);
    }
    const tMin = Math.max(tFirst, tMax - settings.history_s);
    let yMin = Infinity;
    let yMax = -Infinity;
    for (const l of this.lines) {
      const { t, y } = l.series;
      // Extremes over every sample (a spike between drawn points still sets the scale).
      for (let k = 0; k < t.length; k++) {
        if (t[k] < tMin) continue;
        if (y[k] < yMin) yMin = y[k];
        if (y[k] > yMax) yMax = y[k];
      }
    }
    if (this.overlay) {  // the re-flight sets the scale too, where it parts from the run
      const { t, y } = this.overlay;
      for (let k = lowerBound(t, tMin); k < t.length && t[k] <= tMax; k++) {
        if (y[k] < yMin) yMin = y[k];
        if (y[k] > yMax) yMax = y[k];
      }
    }
    if (yMax - yMin < 1e-3) {
      yMin -= 0.5;
      yMax += 0.5;
    }
    const pad = 0.08 * (yMax - yMin);
    yMin -= pad;
    yMax += pad;
    const left = 44;
    const bottom = H - 16;
    const X = (t) => left + ((t - tMin) / settings.history_s) * (W - left - 6);
    const Y = (v) => 4 + ((yMax - v) / (yMax - yMin)) * (bottom - 4);
    g.strokeStyle = "#e3e6ec";
    g.fillStyle = "#5b6375";
    g.font = "10px system-ui, sans-serif";
    g.lineWidth = 1;
    for (let k = 0; k <= 4; k++) {
      const v = yMin + ((yMax - yMin) * k) / 4;
      g.beginPath();
      g.moveTo(left, Y(v));
      g.lineTo(W - 6, Y(v));
      g.stroke();
      g.fillText(v.toFixed(Math.abs(yMax - yMin) < 2 ? 2 : 1), 2, Y(v) + 3);
    }
    for (let s = Math.ceil(tMin); s <= tMax; s += Math.max(1, Math.round(settings.history_s / 10))) {
      g.fillText(String(s), X(s) - 3, H - 3);
    }
    for (const l of this.lines) {
      const { t, y } = l.series;
      g.strokeStyle = l.color;
      g.lineWidth = l.width ?? 1.4;
      g.setLineDash(l.dash ?? []);
      g.beginPath();
      let first = 0;
      while (first < t.length && t[first] < tMin) first++;
      for (const { k, join } of linePath(t, y, first, Math.max(1, Math.floor(t.length / W)), settings.line_gap_s)) {
        if (join) g.lineTo(X(t[k]), Y(y[k]));
        else g.moveTo(X(t[k]), Y(y[k]));
      }
      g.stroke();
      g.setLineDash([]);
    }
    if (this.overlay) {
      // The re-flight over the window's sim time, up to the run's newest sample.
      const { t, y } = this.overlay;
      const first = lowerBound(t, tMin);
      const end = lowerBound(t, tMax + 1e-9);
      g.strokeStyle = COLORS.overlay;
      g.lineWidth = 1.2;
      g.setLineDash([2, 2]);
      g.beginPath();
      const tv = t.subarray(0, end);
      for (const { k, join } of linePath(tv, y.subarray(0, end), first, Math.max(1, Math.floor((end - first) / W)),
        settings.line_gap_s)) {
        if (join) g.lineTo(X(t[k]), Y(y[k]));
        else g.moveTo(X(t[k]), Y(y[k]));
      }
      g.stroke();
      g.setLineDash([]);
      this.el.dataset.overlayPoints = String(Math.max(0, end - first));
    }
  }
}

// The first index of the sorted array `a` whose value is >= v.
function lowerBound(a, v) {
  let lo = 0;
  let hi = a.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (a[mid] < v) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

const plots = [];
function buildPlots() {
  const states = $("state-plots");
  const line = (label, color, extra = {}) => ({ label, color, ...extra });
  plots.alpha = new Plot(states, "plot-alpha", "α", "deg", [line("α", COLORS.value), line("α ref", COLORS.ref, { dash: [5, 3] })]);
  plots.beta = new Plot(states, "plot-beta", "β", "deg", [line("β", COLORS.value), line("β ref", COLORS.ref, { dash: [5, 3] })]);
  plots.p = new Plot(states, "plot-p", "p", "deg/s", [line("p", COLORS.value), line("p ref", COLORS.ref, { dash: [5, 3] })]);
  const surfaces = $("surface-plots");
  plots.surfaces = SURFACES.map(
    (s) => new Plot(surfaces, `plot-${s}`, s, "deg",
                    [line("commanded u", COLORS.ref, { dash: [5, 3] }), line("actual γ", COLORS.value)]));
  plots.all = [plots.alpha, plots.beta, plots.p, ...plots.surfaces];
}

// ---- tables ----

const services = new Map();   // name -> { status, received (ms) }
const health = new Map();     // surface -> decoded SurfaceHealth
const gamma = new Map();      // surface -> its latest actual position (rad), from fcs/surface_state
const diagnosis = new Map();  // surface -> its latest condition, from fcs/surface_diagnosis
const events = [];            // the newest fcs/event samples, newest first
const eventKinds = new Set(); // every "id:surface" seen (body data-events), so that a flood hides none
let eventsChanged = false;
const rates = new Map();      // topic -> { total, buckets: Map(100-ms bucket -> count) }
const BUCKET_MS = 100;
let simTime = null;
let runMode = "";
const parameters = new Map();  // key -> its latest fcs/parameter_value
const parameterLog = [];       // the newest fcs/parameter_ack samples, newest first
let parametersChanged = false;
let names = { service: [], fault: [], condition: [], event: [], severity: [], parameterType: [], outcome: [] };
// "CONDITION_LOSS_OF_EFFECTIVENESS" -> "loss_of_effectiveness"
const enumText = (list, v, prefix) => (list[v] ?? String(v)).replace(prefix, "").toLowerCase();

// The row of `key` in a table body, created with `cells` empty cells (and `extra` HTML) when new;
// rows are updated cell by cell, so that a button in one keeps working between redraws.
function rowOf(table, key, cells, extra = "") {
  const body = $(table).tBodies[0];
  let row = body.querySelector(`tr[data-key="${key}"]`);
  if (!row) {
    row = document.createElement("tr");
    row.dataset.key = key;
    row.innerHTML = "<td></td>".repeat(cells) + extra;
    const rows = [...body.rows];
    const after = rows.find((r) => r.dataset.key > key);
    body.insertBefore(row, after ?? null);
  }
  return row;
}
function setCells(row, values) {
  values.forEach((v, i) => {
    const cell = row.cells[i];
    const [text, cls] = Array.isArray(v) ? v : [v, ""];
    if (cell.textContent !== String(text)) cell.textContent = String(text);
    if (cell.className !== cls) cell.className = cls;
  });
}

function renderTables(now) {
  for (const [name, s] of services) {
    const st = s.status;
    const state = names.service[st.state] ?? String(st.state);
    const ended = ["SERVICE_FINISHED", "SERVICE_FAILED", "SERVICE_STOPPED"].includes(state);
    const alive = !ended && now - s.received <= settings.status_alive_timeout_s * 1000;
    const rejected = st.rejected_non_finite + st.rejected_out_of_range + st.rejected_stale + st.rejected_duplicate +
      st.rejected_out_of_sequence + st.rejected_malformed + st.rejected_unexpected_writer;
    setCells(rowOf("services", name, 6), [name, [alive ? "yes" : "no", alive ? "yes" : "no"], state.replace("SERVICE_", ""),
      [rejected, "num"], [st.deadline_misses_requested + st.deadline_misses_offered, "num"], [st.loop.last_step, "num"]]);
  }
  for (const s of SURFACES) {
    const h = health.get(s);
    const buttons = ["stuck", "float", "none"]
      .map((t) => `<button type="button" data-surface="${s}" data-type="${t}">${t === "none" ? "clear" : t}</button>`).join("");
    const row = rowOf("health", `${SURFACES.indexOf(s)}-${s}`, 7, `<td class="fault-col">${buttons}</td>`);
    row.dataset.surface = s;
    const fault = h ? (names.fault[h.active_fault] ?? String(h.active_fault)).replace("FAULT_", "").toLowerCase() : "–";
    row.classList.toggle("faulted", Boolean(h) && fault !== "none");
    const d = diagnosis.get(s) ?? "–";
    setCells(row, [s, fault, [d, d !== "–" && d !== "healthy" ? "diagnosed" : ""],
      [h ? h.effectiveness.toFixed(2) : "–", "num"], h ? (h.position_fixed ? "yes" : "no") : "–",
      h ? (h.failsafe ? "yes" : "no") : "–", [gamma.has(s) ? `${(gamma.get(s) * DEG).toFixed(2)}°` : "–", "num"]]);
  }
  if (eventsChanged) renderEvents();
  if (parametersChanged) renderParameters();
  const oldest = Math.floor((now - settings.rate_window_s * 1000) / BUCKET_MS);
  for (const [topic, r] of rates) {
    let n = 0;
    for (const [b, count] of r.buckets) {
      if (b < oldest) r.buckets.delete(b);
      else n += count;
    }
    setCells(rowOf("rates", topic, 3), [topic, [(n / settings.rate_window_s).toFixed(0), "num"], [r.total, "num"]]);
  }
  $("sim-time").textContent = simTime === null ? "–" : simTime.toFixed(3);
  $("run-mode").textContent = runMode ? `${runMode} run` : "";
}

// The bridge saw a new run and forgot the ended ones: so does the page (their services, surfaces'
// health and diagnosis, events); the runs still on the bus fill the tables again with their next
// statuses.
function forgetEndedRuns() {
  services.clear();
  health.clear();
  diagnosis.clear();
  events.length = 0;
  eventKinds.clear();
  eventsChanged = true;
  $("services").tBodies[0].replaceChildren();
  dirty = true;
}

function renderEvents() {
  eventsChanged = false;
  document.body.dataset.events = [...eventKinds].join(" ");
  const body = $("events").tBodies[0];
  body.replaceChildren(...events.map((e) => {
    const tr = document.createElement("tr");
    const severity = enumText(names.severity, e.severity, "SEVERITY_");
    tr.className = `severity-${severity}`;
    tr.dataset.event = enumText(names.event, e.id, "EVENT_");
    tr.dataset.surface = e.surface;
    for (const v of [e.sim_time_s.toFixed(3), severity, e.source, tr.dataset.event, e.surface || "–", e.text]) {
      const td = document.createElement("td");
      td.textContent = v;
      tr.appendChild(td);
    }
    return tr;
  }));
}

// A ParameterSetting as fcs-param prints it: 2.5, 1, 1, 2, 1, 1 or wls.
function settingText(s) {
  const type = names.parameterType[s.type] ?? "";
  if (type === "PARAMETER_NUMBERS") return [...s.values].slice(0, s.count).join(", ");
  if (type === "PARAMETER_NAME") return s.name;
  return String(s.value);
}

// What a person typed for a key of `type`, as the bridge takes it; an Error naming what is wrong
// (the bridge and the owning service check the key's range and the run).
function parseSetting(text, type, key) {
  const t = text.trim();
  const number = (x) => {
    if (!/^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/.test(x)) throw new Error(`${key}: '${x}' is not a number`);
    return Number(x);
  };
  if (type === "PARAMETER_NAME") {
    if (!/^[A-Za-z0-9_.-]+$/.test(t)) throw new Error(`${key} takes a name, got '${t}'`);
    return t;
  }
  if (type === "PARAMETER_NUMBERS") {
    const parts = t.replace(/^\[|\]$/g, "").split(/[\s,]+/).filter((x) => x !== "");
    if (parts.length === 0) throw new Error(`${key} takes a list of numbers`);
    return parts.map(number);
  }
  const v = number(t);
  if (type === "PARAMETER_INTEGER" && !Number.isInteger(v)) throw new Error(`${key} takes a whole number, got ${t}`);
  return v;
}

function renderParameters() {
  parametersChanged = false;
  for (const [key, v] of parameters) {
    const row = rowOf("params", key, 6,
      `<td class="param-col"><input type="text" data-key="${key}" spellcheck="false"><button type="button" data-key="${key}">set</button></td>`);
    setCells(row, [key, [settingText(v.setting), "num"], v.setting.unit || "–", v.range || "any", v.service,
      [v.step < 0 ? "start" : v.step, "num"]]);
  }
  const body = $("param-log").tBodies[0];
  body.replaceChildren(...parameterLog.map((a) => {
    const tr = document.createElement("tr");
    const outcome = enumText(names.outcome, a.outcome, "PARAMETER_");
    tr.className = `outcome-${outcome}`;
    tr.dataset.key = a.key;
    tr.dataset.outcome = outcome;
    for (const v of [a.step, a.sim_time_s.toFixed(3), a.service, a.key, settingText(a.setting), outcome, a.reason]) {
      const td = document.createElement("td");
      td.textContent = String(v);
      tr.appendChild(td);
    }
    return tr;
  }));
  document.body.dataset.parameterCount = String(parameters.size);
  document.body.dataset.parameterChanges = parameterLog.filter((a) => names.outcome[a.outcome] === "PARAMETER_APPLIED")
    .map((a) => a.key).join(" ");
}

function logStatus(level, message) {
  const li = document.createElement("li");
  li.className = `level-${level}`;
  li.textContent = `${new Date().toLocaleTimeString()}  ${message}`;
  const log = $("status-log");
  log.prepend(li);
  while (log.children.length > 50) log.lastChild.remove();
}

// ---- the connection ----

let ws = null;
let faultsAllowed = false;
let parametersAllowed = false;
const channels = new Map();      // channel id -> { topic, read }
const readersBySchema = new Map();
let dirty = true;
let paused = false;

function onServerInfo(info) {
  const missing = [];
  for (const key of SETTINGS) {
    const v = Number(info.metadata?.[`dashboard.${key}`]);
    if (Number.isFinite(v) && v > 0) settings[key] = v;
    else missing.push(`dashboard.${key}`);
  }
  if (missing.length) logStatus(2, `the bridge's serverInfo lacks ${missing.join(", ")}: nothing can be drawn`);
  settingsLoaded = missing.length === 0;
  faultsAllowed = (info.capabilities ?? []).includes("clientPublish");
  document.body.dataset.faults = faultsAllowed ? "allowed" : "off";
  $("fault-note").textContent = faultsAllowed
    ? "Fault buttons publish fcs/fault_command through the bridge, active from the current sim time."
    : "Fault commands are off (fcs-bridge --allow-fault-commands turns them on).";
  const publish = [];
  if (faultsAllowed && info.metadata?.["fcs.fault_commands"] === "allowed") {
    publish.push({ id: FAULT_CHANNEL, topic: "fcs/fault_command", encoding: "json", schemaName: "fcs::msg::FaultCommand" });
  }
  parametersAllowed = faultsAllowed && info.metadata?.["fcs.parameter_changes"] === "allowed";
  document.body.dataset.parameters = parametersAllowed ? "allowed" : "off";
  $("param-note").textContent = parametersAllowed
    ? "A new value goes to the service owning the key (fcs/parameter_request), in force from its next step."
    : "Parameter changes are off (fcs-bridge --allow-parameter-changes turns them on).";
  if (parametersAllowed) {
    publish.push({ id: PARAMETER_CHANNEL, topic: "fcs/parameter_request", encoding: "json", schemaName: "fcs::msg::ParameterRequest" });
  }
  if (publish.length) ws.send(JSON.stringify({ op: "advertise", channels: publish }));
  if (info.metadata?.["fcs.overlay"] && !overlayLoaded) loadOverlay(info.metadata["fcs.overlay"]);
}

// The re-flight's trace.csv the bridge serves (--overlay): α, β, p and each surface's γ over t_s.
let overlayLoaded = false;
async function loadOverlay(source) {
  overlayLoaded = true;
  try {
    const response = await fetch(OVERLAY_URL);
    if (!response.ok) throw new Error(`${OVERLAY_URL}: HTTP ${response.status}`);
    const lines = (await response.text()).trim().split("\n");
    const header = lines[0].split(",");
    const column = (name) => {
      const i = header.indexOf(name);
      if (i < 0) throw new Error(`${source} has no column ${name}`);
      return i;
    };
    const wanted = [["t_s"], ["alpha_rad", plots.alpha], ["beta_rad", plots.beta], ["p_rad_s", plots.p],
      ...SURFACES.map((s, i) => [`gamma_${s}_rad`, plots.surfaces[i]])];
    const cols = wanted.map(([name]) => column(name));
    const data = cols.map(() => new Float64Array(lines.length - 1));
    for (let k = 1; k < lines.length; k++) {
      const cells = lines[k].split(",");
      cols.forEach((c, j) => { data[j][k - 1] = Number(cells[c]); });
    }
    wanted.forEach(([, plot], j) => {
      if (plot) plot.setOverlay(data[0], data[j].map((v) => v * DEG));
    });
    document.body.dataset.overlay = String(lines.length - 1);
    logStatus(0, `re-flight overlay: ${lines.length - 1} steps of ${source}`);
    dirty = true;
  } catch (e) {
    document.body.dataset.overlay = "failed";
    logStatus(2, `re-flight overlay not drawn: ${e.message}`);
  }
}

function onAdvertise(list) {
  const subscriptions = [];
  for (const ch of list) {
    let parsed = readersBySchema.get(ch.schema);
    if (!parsed) {
      parsed = parseIdl(ch.schema);
      readersBySchema.set(ch.schema, parsed);
      names = {
        service: enumNames(parsed, "fcs::msg::ServiceState"),
        fault: enumNames(parsed, "fcs::msg::FaultType"),
        condition: enumNames(parsed, "fcs::msg::SurfaceCondition"),
        event: enumNames(parsed, "fcs::msg::EventId"),
        severity: enumNames(parsed, "fcs::msg::EventSeverity"),
        parameterType: enumNames(parsed, "fcs::msg::ParameterType"),
        outcome: enumNames(parsed, "fcs::msg::ParameterOutcome"),
      };
    }
    channels.set(ch.id, { topic: ch.topic, read: makeReader(parsed, ch.schemaName) });
    rates.set(ch.topic, rates.get(ch.topic) ?? { total: 0, buckets: new Map() });
    subscriptions.push({ id: ch.id, channelId: ch.id });
  }
  ws.send(JSON.stringify({ op: "subscribe", subscriptions }));
}

function onMessage(channelId, bytes) {
  const ch = channels.get(channelId);
  if (!ch) return;
  const r = rates.get(ch.topic);
  r.total++;
  const bucket = Math.floor(performance.now() / BUCKET_MS);
  r.buckets.set(bucket, (r.buckets.get(bucket) ?? 0) + 1);
  if (!DECODED.has(ch.topic)) return;  // counted only
  const m = ch.read(bytes);
  const t = m.sim_time_s;
  switch (ch.topic) {
    case "fcs/aircraft_state":
      plots.alpha.push(0, t, m.x[0] * DEG);
      plots.beta.push(0, t, m.x[1] * DEG);
      plots.p.push(0, t, m.x[2] * DEG);
      simTime = t;
      break;
    case "fcs/reference":
      plots.alpha.push(1, t, m.r[0] * DEG);
      plots.beta.push(1, t, m.r[1] * DEG);
      plots.p.push(1, t, m.r[2] * DEG);
      break;
    case "fcs/surface_command":
      plots.surfaces.forEach((p, i) => p.push(0, t, m.u[i] * DEG));
      break;
    case "fcs/surface_state":
      plots.surfaces.forEach((p, i) => p.push(1, t, m.gamma[i] * DEG));
      SURFACES.forEach((s, i) => gamma.set(s, m.gamma[i]));
      break;
    case "fcs/service_status":
      services.set(m.service, { status: m, received: performance.now() });
      runMode = m.mode;
      break;
    case "fcs/surface_health":
      health.set(m.surface, m);
      break;
    case "fcs/surface_diagnosis":
      SURFACES.forEach((s, i) => diagnosis.set(s, enumText(names.condition, m.condition[i], "CONDITION_")));
      break;
    case "fcs/event":
      eventKinds.add(`${enumText(names.event, m.id, "EVENT_")}:${m.surface || "-"}`);
      events.unshift(m);
      if (events.length > settings.events_shown) events.length = settings.events_shown;
      eventsChanged = true;
      break;
    case "fcs/parameter_value":
      parameters.set(m.key, m);
      parametersChanged = true;
      break;
    case "fcs/parameter_ack":
      parameterLog.unshift(m);
      if (parameterLog.length > settings.events_shown) parameterLog.length = settings.events_shown;
      parametersChanged = true;
      break;
    default:
      break;
  }
  dirty = true;
}

function connect() {
  ws = new WebSocket(`ws://${location.host}/`, ["foxglove.websocket.v1"]);
  ws.binaryType = "arraybuffer";
  ws.onopen = () => {
    document.body.dataset.connection = "open";
    $("connection").textContent = "connected";
  };
  ws.onclose = () => {
    document.body.dataset.connection = "closed";
    $("connection").textContent = "disconnected: reconnecting";
    channels.clear();
    setTimeout(connect, 1000);
  };
  ws.onmessage = (event) => {
    if (typeof event.data === "string") {
      const m = JSON.parse(event.data);
      if (m.op === "serverInfo") onServerInfo(m);
      else if (m.op === "advertise") onAdvertise(m.channels);
      else if (m.op === "status") {
        if (m.id === "fcs-bridge.run") forgetEndedRuns();
        logStatus(m.level, m.message);
      }
      return;
    }
    const bytes = new Uint8Array(event.data);
    const view = new DataView(event.data);
    if (bytes[0] === 1 && bytes.length >= 13) onMessage(view.getUint32(1, true), bytes.subarray(13));
    else if (bytes[0] === 2 && bytes.length >= 9) simTime = Number(view.getBigUint64(1, true)) / 1e9;
  };
}

// A client message (opcode 1) of JSON on one of our client channels.
function publishJson(channel, message) {
  const json = new TextEncoder().encode(JSON.stringify(message));
  const frame = new Uint8Array(5 + json.length);
  new DataView(frame.buffer).setUint32(1, channel, true);
  frame[0] = 1;
  frame.set(json, 5);
  ws.send(frame);
  logStatus(0, `sent ${JSON.stringify(message)}`);
}

function sendFault(surface, type) {
  if (!faultsAllowed || ws?.readyState !== WebSocket.OPEN) return;
  publishJson(FAULT_CHANNEL, type === "none" ? { surface, type } : { surface, type, at_s: simTime ?? 0 });
}

// The panel's "set" for `key`: checked here for its type (a clear error in the panel, nothing sent),
// then by the bridge (the schema's range) and the owning service (the run).
function sendParameter(key) {
  const input = $("params").querySelector(`input[data-key="${key}"]`);
  const current = parameters.get(key);
  if (!input || !current || !parametersAllowed || ws?.readyState !== WebSocket.OPEN) return;
  try {
    const value = parseSetting(input.value, names.parameterType[current.setting.type], key);
    input.classList.remove("invalid");
    input.title = "";
    publishJson(PARAMETER_CHANNEL, { key, value });
  } catch (e) {
    input.classList.add("invalid");
    input.title = e.message;
    $("param-note").textContent = `not sent: ${e.message}`;
    logStatus(2, `parameter not sent: ${e.message}`);
  }
}

// ---- redraw ----

let lastDraw = 0;
let lastTables = 0;
let redraws = 0;
function frame(now) {
  requestAnimationFrame(frame);
  if (!settingsLoaded || now - lastDraw < 1000 / settings.redraw_rate_hz) return;
  lastDraw = now;
  // Tables change text (layout and paint of the whole column): less often than the plots.
  if (now - lastTables >= 1000 / settings.table_refresh_hz) {
    lastTables = now;
    renderTables(now);
  }
  if (paused || !dirty) return;
  dirty = false;
  for (const p of plots.all) p.draw();
  redraws++;
  const withData = plots.all.filter((p) => p.points > 0).length;
  document.body.dataset.plotsWithData = `${withData}/${plots.all.length}`;
  document.body.dataset.allPlotsHaveData = String(withData === plots.all.length);
  document.body.dataset.redraws = String(redraws);
}

buildPlots();
$("pause").addEventListener("click", () => {
  paused = !paused;
  $("pause").textContent = paused ? "Resume" : "Pause";
  $("paused-note").hidden = !paused;
  document.body.dataset.paused = String(paused);
  dirty = true;
});
$("health").addEventListener("click", (e) => {
  const b = e.target.closest("button[data-surface]");
  if (b) sendFault(b.dataset.surface, b.dataset.type);
});
$("params").addEventListener("click", (e) => {
  const b = e.target.closest("button[data-key]");
  if (b) sendParameter(b.dataset.key);
});
$("params").addEventListener("keydown", (e) => {
  if (e.key === "Enter" && e.target.matches("input[data-key]")) sendParameter(e.target.dataset.key);
});
connect();
requestAnimationFrame(frame);
