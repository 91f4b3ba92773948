#!/usr/bin/env bash
# The dashboard page in Debian's chromium (headless, puppeteer-core: js/browser.js) during a
# realtime run of the paper scenario with FDIR (paper-deadzone, 20 s, a 1 deg bias on the left elevon
# from 1 s: lib.sh fdir_scenario) behind fcs-bridge
# --allow-fault-commands: the page connects, every plot reports data, Pause holds the plots, the
# fault buttons show, a click on "stuck" for the pitch flap (at 1.5 s of the page's sim time; a
# fault the paper run recovers from, docs/FAULTS.md) is acknowledged by actuator_bank in the page's
# status log and shows in its surface-health table, fcs-fdir's detection of the left elevon shows in
# the page's events table and its diagnosis in the surface-health table; with
# --allow-parameter-changes, the parameter panel refuses a mistyped and an out-of-range gain and sets
# controller.k1 from 0.5 s, which the controller applies (change log, value in force, its
# parameter_changed event); with --overlay of fcs-sim's flight of the same scenario, every plot draws
# it over the run. The screenshot is kept as OUT_DIR/dashboard.png.
# Realtime, as the page is watched, with realtime_fifo_priority 0: the services share the normal
# scheduler with the bridge and the browser (SCHED_FIFO services leave them only what they do not
# use, on the shared 2-core machine at times nothing for seconds, docs/BRIDGE.md). Not lockstep: a
# lockstep run outran a slow page, which clicked at its sim time 1.5 s after the run had ended.
# usage: test_dashboard_browser.sh OUT_DIR DOMAIN
source "$(dirname "$0")/lib.sh"
: "${FCS_CHROMIUM:?}"
scenario=$(fdir_scenario paper-deadzone 20)
services_config=$work/config/services-normal-scheduler.yaml
sed 's/^realtime_fifo_priority: [0-9]*/realtime_fifo_priority: 0/' "$FCS_SOURCE_DIR/config/services.yaml" >"$services_config"
grep -q "^realtime_fifo_priority: 0 " "$services_config" || fail "could not set realtime_fifo_priority in $services_config"
"$FCS_BIN_DIR/fcs-sim" --scenario "$scenario" --out "$out/overlay" --quiet || fail "fcs-sim of $scenario failed"
start_bridge bridge --allow-fault-commands --allow-parameter-changes --overlay "$out/overlay" --scenario "$scenario"
node_bg browser browser.js --url "http://127.0.0.1:$bridge_port/" --chromium "$FCS_CHROMIUM" --profile "$out/profile" \
  --screenshot "$out/dashboard.png" --ready "$out/browser.ready" --until-sim-time-s 15 --faults allowed \
  --click-fault pitch_flap:stuck --click-at-sim-time-s 1.5 --expect-event fault_detected:left_elevon \
  --parameters allowed --set-parameter controller.k1=3 --set-at-sim-time-s 0.5 --expect-overlay
browser=$node_pid
wait_for_file "$out/browser.ready" 60 "$browser" || fail "the page did not connect: $(cat "$out/browser.log")"
"$launch" --scenario "$scenario" --mode realtime --services-config "$services_config" --domain "$domain" \
  --out "$out/run" 2>"$out/launch.log" ||
  fail "the run failed: $(tail -3 "$out/launch.log")"
rc=0
wait "$browser" || rc=$?
cat "$out/browser.log"
[[ $rc -eq 0 ]] || fail "the page's checks failed"
[[ -s $out/dashboard.png ]] || fail "no screenshot"
grep -q "fault command [0-9]*: stuck scheduled at .* on pitch_flap" "$out/run/actuator_bank.log" ||
  fail "actuator_bank did not schedule the page's stuck fault on pitch_flap"
stop_bridge bridge
note "every plot has data and the re-flight overlay, the page's fault button reached actuator_bank, its parameter" \
  "panel set controller.k1; screenshot $out/dashboard.png"
