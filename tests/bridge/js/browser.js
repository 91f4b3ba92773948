#!/usr/bin/env node
// The dashboard in Debian's chromium, headless, driven by puppeteer-core (which never downloads a
// browser of its own).
//
//   node browser.js --url http://127.0.0.1:PORT/ --chromium /usr/bin/chromium --profile DIR
//                   --screenshot OUT.png --ready FILE [--until-sim-time-s T] [--faults allowed|off]
//                   [--click-fault SURFACE:TYPE --click-at-sim-time-s T0] [--expect-event ID:SURFACE]
//                   [--parameters allowed|off] [--set-parameter KEY=VALUE --set-at-sim-time-s T1]
//                   [--expect-overlay]
//
// Opens the page, writes --ready once it is connected (the test then starts the run), waits until
// the page reports data in every plot and the sim time has passed T, checks that Pause holds the
// plots (no redraw while paused) and that the fault buttons show only when the bridge allows fault
// commands, saves the screenshot, and prints what the page shows. With --click-fault: at sim time
// T0 it clicks that fault button and waits for the page's surface-health table to show the fault
// and its status log actuator_bank's acceptance. With --expect-event: the page has shown that fcs/event
// on that surface (body data-events), and its surface-health table a diagnosis other than healthy there.
// With --set-parameter: at sim time T1, in the parameter panel, a value not of the key's type is
// refused by the page (marked, nothing sent), a negative one by the bridge (its status says why, the
// value in force unchanged), then VALUE is set: the change log shows the owning service's
// acknowledgement (applied, from a step), the panel the value in force from that step, and the events
// table the service's parameter_changed event. With --expect-overlay: every plot draws the
// re-flight (fcs-bridge --overlay) over the run.
// Exit 1 on any failure, also on an error the page throws.
"use strict";

const fs = require("fs");
const puppeteer = require("puppeteer-core");
const { parseArgs, kTopics, kOnDemand } = require("./lib.js");

async function main() {
  const o = parseArgs(process.argv.slice(2), {
    url: "", chromium: "/usr/bin/chromium", profile: "", screenshot: "", ready: "", until_sim_time_s: "1", faults: "off",
    timeout_s: "90", click_fault: "", click_at_sim_time_s: "0", expect_event: "", parameters: "off",
    set_parameter: "", set_at_sim_time_s: "0", expect_overlay: false,
  });
  const browser = await puppeteer.launch({
    executablePath: o.chromium,
    headless: true,
    userDataDir: o.profile,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
      "--disable-component-update", "--disable-sync", "--window-size=1680,1050"],
    defaultViewport: { width: 1680, height: 1050 },
  });
  const errors = [];
  try {
    const page = await browser.newPage();
    page.on("pageerror", (e) => errors.push(e.message));
    page.on("console", (m) => {
      if (m.type() === "error") errors.push(m.text());
    });
    await page.goto(o.url, { waitUntil: "load" });
    await page.waitForFunction(() => document.body.dataset.connection === "open", { timeout: 10000 });
    fs.writeFileSync(o.ready, "connected\n");
    const timeout = Number(o.timeout_s) * 1000;
    const simTimeReached = (t) => page.waitForFunction((x) => Number(document.getElementById("sim-time").textContent) >= x,
      { timeout, polling: 50 }, t);
    // The change is checked at the end: the page takes seconds to show what a busy run sends.
    const parameterSet = o.set_parameter ? await setParameter(page, o, simTimeReached, errors) : null;
    if (o.click_fault) {
      const [surface, type] = o.click_fault.split(":");
      await simTimeReached(Number(o.click_at_sim_time_s));
      await page.click(`#health button[data-surface='${surface}'][data-type='${type}']`);
      await page.waitForFunction((s, t) => {
        const row = document.querySelector(`#health tr[data-surface='${s}']`);
        const log = document.getElementById("status-log").textContent;
        return row && row.cells[1].textContent === t && log.includes(`actuator_bank accepted fault command`);
      }, { timeout: 30000, polling: 100 }, surface, type).catch(async () => {
        const row = await page.evaluate((s) => document.querySelector(`#health tr[data-surface='${s}']`)?.textContent, surface);
        const log = await page.evaluate(() => document.getElementById("status-log").textContent);
        errors.push(`after clicking ${type} for ${surface}: health row '${row}', status log '${log.slice(0, 400)}'`);
      });
      console.log(`browser: clicked ${type} for ${surface}; the page shows it in the surface health table`);
    }
    if (o.expect_event) {
      const [id, surface] = o.expect_event.split(":");
      await page.waitForFunction((i, s) => {
        const row = document.querySelector(`#health tr[data-surface='${s}']`);
        return (document.body.dataset.events ?? "").split(" ").includes(`${i}:${s}`) &&
          row && !["healthy", "–"].includes(row.cells[2].textContent);
      }, { timeout: 30000, polling: 100 }, id, surface).catch(async () => {
        const shown = await page.evaluate(() => document.body.dataset.events);
        errors.push(`no ${id} event on ${surface} with its diagnosis in the page; events seen: '${shown}'`);
      });
      const seen = await page.evaluate((s) => ({
        event: document.querySelector("#events tbody tr")?.textContent,
        diagnosis: document.querySelector(`#health tr[data-surface='${s}']`)?.cells[2].textContent,
      }), surface);
      console.log(`browser: the events table shows ${id} on ${surface} (diagnosis ${seen.diagnosis}); newest: ${seen.event}`);
    }
    await page.waitForFunction((t) => document.body.dataset.allPlotsHaveData === "true" &&
      Number(document.getElementById("sim-time").textContent) >= t, { timeout, polling: 100 }, Number(o.until_sim_time_s));
    if (parameterSet) await parameterSet();
    const parameters = await page.evaluate(() => document.body.dataset.parameters);
    if (parameters !== o.parameters) errors.push(`the page shows parameter changes '${parameters}', expected '${o.parameters}'`);
    if (o.expect_overlay) {
      const overlay = await page.evaluate(() => ({
        steps: document.body.dataset.overlay,
        drawn: [...document.querySelectorAll(".plot")].map((p) => `${p.id}=${p.dataset.overlayPoints ?? "none"}`),
      }));
      if (!(Number(overlay.steps) > 0) || overlay.drawn.some((d) => !(Number(d.split("=")[1]) > 0))) {
        errors.push(`re-flight overlay: ${overlay.steps} steps loaded, drawn ${overlay.drawn.join(", ")}`);
      }
      console.log(`browser: re-flight overlay of ${overlay.steps} steps drawn (${overlay.drawn.join(", ")})`);
    }
    const faults = await page.evaluate(() => document.body.dataset.faults);
    if (faults !== o.faults) errors.push(`the page shows fault commands '${faults}', expected '${o.faults}'`);
    const buttonsShown = await page.evaluate(() => {
      const b = document.querySelector("#health button[data-type='stuck']");
      return b !== null && b.offsetParent !== null;
    });
    if (buttonsShown !== (o.faults === "allowed")) errors.push(`fault buttons ${buttonsShown ? "shown" : "hidden"} with fault commands ${o.faults}`);

    // Pause holds the plots: no redraw while data keeps coming (the rates table, which goes on,
    // shows new rates); Resume draws again.
    await page.click("#pause");
    await page.waitForFunction(() => document.body.dataset.paused === "true", { timeout: 5000, polling: 20 });
    const before = await page.evaluate(() => Number(document.body.dataset.redraws));
    const rxBefore = await page.evaluate(() => document.querySelector("#rates tbody").textContent);
    const dataCame = await page.waitForFunction((rx) => document.querySelector("#rates tbody").textContent !== rx,
      { timeout: 10000, polling: 50 }, rxBefore).then(() => true, () => false);
    const after = await page.evaluate(() => Number(document.body.dataset.redraws));
    if (after !== before) errors.push(`the plots were redrawn ${after - before} times while paused`);
    await page.click("#pause");
    if (dataCame) {
      await page.waitForFunction((n) => Number(document.body.dataset.redraws) > n, { timeout: 10000, polling: 50 }, after)
        .catch(() => errors.push("no redraw after Resume"));
    }

    const shown = await page.evaluate(() => ({
      plots: document.body.dataset.plotsWithData,
      points: [...document.querySelectorAll(".plot")].map((p) => `${p.id}=${p.dataset.points}`),
      simTime: document.getElementById("sim-time").textContent,
      services: [...document.querySelectorAll("#services tbody tr")].map((r) => r.textContent.replace(/\s+/g, " ")),
      health: [...document.querySelectorAll("#health tbody tr")].map((r) => `${r.cells[0].textContent}:${r.cells[1].textContent}:${r.cells[2].textContent}`),
      rates: [...document.querySelectorAll("#rates tbody tr")].map((r) => `${r.cells[0].textContent} ${r.cells[1].textContent}/s`),
      redraws: Number(document.body.dataset.redraws),
    }));
    if (shown.services.length < 5) errors.push(`the service table has ${shown.services.length} rows`);
    if (shown.health.length !== 5 || shown.health.some((h) => h.split(":").includes("–"))) errors.push(`surface health: ${shown.health}`);
    // A rate for every topic the run carries, and for no topic the bridge does not advertise.
    const rated = new Set(shown.rates.map((r) => r.split(" ")[0]));
    const unrated = kTopics.filter((t) => !kOnDemand.has(t) && !rated.has(t));
    const unknown = [...rated].filter((t) => !kTopics.includes(t));
    if (unrated.length || unknown.length) errors.push(`message rates missing for [${unrated}], shown for unknown [${unknown}]`);
    await page.screenshot({ path: o.screenshot });
    console.log(`browser: plots with data ${shown.plots} (${shown.points.join(", ")}); sim time ${shown.simTime} s; ${shown.redraws} redraws`);
    console.log(`browser: services ${JSON.stringify(shown.services)}`);
    console.log(`browser: health ${shown.health.join(", ")}; rates ${shown.rates.join(", ")}`);
    console.log(`browser: screenshot ${o.screenshot}`);
  } finally {
    await browser.close();
  }
  for (const e of errors) console.error(`FAIL: ${e}`);
  process.exit(errors.length ? 1 : 0);
}

// The parameter panel: a value of the wrong type is refused in the page, one out of range by the
// bridge, then KEY=VALUE is sent; the function returned checks that the service owning it applied it
// (change log, value in force, event).
async function setParameter(page, o, simTimeReached, errors) {
  const eq = o.set_parameter.indexOf("=");
  const key = o.set_parameter.slice(0, eq);
  const value = o.set_parameter.slice(eq + 1);
  const sel = (what) => `#params ${what}[data-key='${key}']`;
  await page.waitForSelector(sel("input"), { timeout: 30000 }).catch(() => errors.push(`no ${key} in the parameter panel`));
  const inForce = () => page.evaluate((k) => document.querySelector(`#params tr[data-key='${k}']`)?.cells[1].textContent, key);
  const before = await inForce();
  await simTimeReached(Number(o.set_at_sim_time_s));
  // The value entered and "set" clicked in one round trip: the page is busy drawing a 1 kHz run, and
  // typing key by key there took seconds.
  const type = (text) => page.evaluate((k, t) => {
    const input = document.querySelector(`#params input[data-key='${k}']`);
    input.value = t;
    document.querySelector(`#params button[data-key='${k}']`).click();
  }, key, text);
  const sent = () => page.evaluate(() => document.getElementById("status-log").textContent.split("sent {").length - 1);
  const sentBefore = await sent();
  await type("fast");
  const marked = await page.evaluate((s) => document.querySelector(s).classList.contains("invalid"), sel("input"));
  if (!marked || (await sent()) !== sentBefore) errors.push(`'fast' for ${key}: marked ${marked}, sent anyway ${(await sent()) - sentBefore}`);
  await type("-1");
  await page.waitForFunction(() => document.getElementById("status-log").textContent.includes("parameter request refused"),
    { timeout: 10000, polling: 50 }).catch(() => errors.push(`${key}=-1 was not refused by the bridge`));
  if ((await inForce()) !== before) errors.push(`${key} changed to ${await inForce()} after a refused request`);
  await type(value);
  const sentAt = await page.evaluate(() => document.getElementById("sim-time").textContent);
  return async () => {
    const applied = await page.waitForFunction((k, v) => {
      const log = document.querySelector(`#param-log tr[data-key='${k}'][data-outcome='applied']`);
      const row = document.querySelector(`#params tr[data-key='${k}']`);
      return log && row && Number(row.cells[1].textContent) === Number(v) && row.cells[5].textContent === log.cells[0].textContent &&
        (document.body.dataset.events ?? "").split(" ").includes("parameter_changed:-");
    }, { timeout: 30000, polling: 100 }, key, value).then(() => true, () => false);
    const shown = await page.evaluate((k) => ({
      change: document.querySelector(`#param-log tr[data-key='${k}']`)?.textContent,
      row: document.querySelector(`#params tr[data-key='${k}']`)?.textContent,
      events: document.body.dataset.events,
      log: document.getElementById("status-log").textContent.slice(0, 600),
    }), key);
    if (!applied) {
      errors.push(`${key}=${value}: change log '${shown.change}', panel '${shown.row}', events '${shown.events}', status log '${shown.log}'`);
    }
    console.log(`browser: set ${key} from ${before} to ${value} in the panel (sent at sim time ${sentAt} s); change log: ${shown.change}`);
  };
}

main().catch((e) => {
  console.error(`browser: ${e.stack ?? e}`);
  process.exit(1);
});
