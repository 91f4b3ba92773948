#!/usr/bin/env bash
# The dashboard page in Debian's chromium (headless, puppeteer-core: js/browser.js) during a
# realtime run of paper-deadzone (12 s) behind fcs-bridge --allow-fault-commands: the page connects,
# every plot reports data, Pause holds the plots, the fault buttons show, a click on "stuck" for the
# right AMT (at 1.5 s of the page's sim time: a page that falls behind still clicks while the run
# lasts) is acknowledged in the page's surface-health table, and the screenshot is kept as
# OUT_DIR/dashboard.png.
# usage: test_dashboard_browser.sh OUT_DIR DOMAIN
source "$(dirname "$0")/lib.sh"
: "${FCS_CHROMIUM:?}"
scenario=$(short_scenario paper-deadzone 12)
start_bridge bridge --allow-fault-commands --scenario "$scenario"
node_bg browser browser.js --url "http://127.0.0.1:$bridge_port/" --chromium "$FCS_CHROMIUM" --profile "$out/profile" \
  --screenshot "$out/dashboard.png" --ready "$out/browser.ready" --until-sim-time-s 10 --faults allowed \
  --click-fault right_amt:stuck --click-at-sim-time-s 1.5
browser=$node_pid
wait_for_file "$out/browser.ready" 60 "$browser" || fail "the page did not connect: $(cat "$out/browser.log")"
"$launch" --scenario "$scenario" --mode realtime --domain "$domain" --out "$out/run" 2>"$out/launch.log" ||
  fail "the run failed: $(tail -3 "$out/launch.log")"
rc=0
wait "$browser" || rc=$?
cat "$out/browser.log"
[[ $rc -eq 0 ]] || fail "the page's checks failed"
[[ -s $out/dashboard.png ]] || fail "no screenshot"
stop_bridge bridge
note "every plot has data; screenshot $out/dashboard.png"
