#!/usr/bin/env bash
# fcs-bridge's command line and its plain-HTTP side, without a run: bad arguments and files exit 2
# naming what is wrong, a port in use exits 1, SIGTERM exits 0; the page is served, other paths get
# 404, and a WebSocket handshake without one of the two subprotocols gets 400 naming both.
# usage: test_cli.sh OUT_DIR DOMAIN
source "$(dirname "$0")/lib.sh"
bridge=$FCS_BIN_DIR/fcs-bridge

# expect_exit CODE PATTERN args...: fcs-bridge exits CODE and says PATTERN.
expect_exit() {
  local code=$1 pattern=$2 rc=0
  shift 2
  timeout 20 "$bridge" --domain "$domain" --port 0 "$@" >"$out/cli.log" 2>&1 || rc=$?
  [[ $rc -eq $code ]] || fail "fcs-bridge $* exited $rc, expected $code: $(cat "$out/cli.log")"
  grep -q -- "$pattern" "$out/cli.log" || fail "fcs-bridge $*: no '$pattern' in: $(cat "$out/cli.log")"
}
expect_exit 2 "/nonexistent/bridge.yaml: cannot open file" --bridge-config /nonexistent/bridge.yaml
sed 's/^time_period_ms: 50/time_period_ms: 0/' "$FCS_SOURCE_DIR/config/bridge.yaml" >"$out/bad-bridge.yaml"
expect_exit 2 "key 'time_period_ms': expected a finite number > 0, got '0'" --bridge-config "$out/bad-bridge.yaml"
expect_exit 2 "--address 'localhostt': not an IP address" --address localhostt
mkdir -p "$out/empty-web"
expect_exit 2 "no index.html" --web-root "$out/empty-web"
expect_exit 2 "/nonexistent/scenario.yaml: cannot open file" --scenario /nonexistent/scenario.yaml
expect_exit 2 "/nonexistent/trace.csv: not a file" --overlay /nonexistent/trace.csv
expect_exit 2 "$out/empty-web/trace.csv: not a file" --overlay "$out/empty-web"  # a directory without one
note "bad arguments and files: exit 2 with the reason"

start_bridge bridge
base=http://127.0.0.1:$bridge_port
curl -s -i --max-time 10 "$base/" >"$out/index.http" || fail "GET / failed"
{ grep -q "^HTTP/1.1 200" "$out/index.http" && grep -qi "^Content-Type: text/html" "$out/index.http" &&
  grep -q "<title>FCS live</title>" "$out/index.http"; } || fail "GET / did not serve the page: $(head -5 "$out/index.http")"
# (into a file: grep -q would close the pipe early, and pipefail report curl's SIGPIPE)
curl -s -i --max-time 10 "$base/app.mjs" >"$out/app.http" || fail "GET /app.mjs failed"
grep -qi "^Content-Type: text/javascript" "$out/app.http" || fail "app.mjs not served as JavaScript: $(head -5 "$out/app.http")"
curl -s -i --max-time 10 --path-as-is "$base/../../etc/passwd" >"$out/404.http"
grep -q "^HTTP/1.1 404" "$out/404.http" || fail "a path outside the page was not refused: $(head -3 "$out/404.http")"
curl -s -i --max-time 10 -H "Connection: Upgrade" -H "Upgrade: websocket" -H "Sec-WebSocket-Version: 13" \
  -H "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==" -H "Sec-WebSocket-Protocol: foxglove.websocket.v2" "$base/" \
  >"$out/handshake.http"
{ grep -q "^HTTP/1.1 400" "$out/handshake.http" &&
  grep -q "foxglove.sdk.v1 or foxglove.websocket.v1; this client offered foxglove.websocket.v2" "$out/handshake.http"; } ||
  fail "a handshake without our subprotocols was not refused with both named: $(cat "$out/handshake.http")"
note "the page is served, other paths 404, a wrong subprotocol 400"

rc=0
timeout 20 "$bridge" --domain "$domain" --port "$bridge_port" >"$out/busy.log" 2>&1 || rc=$?
{ [[ $rc -eq 1 ]] && grep -q "cannot listen on 127.0.0.1:$bridge_port" "$out/busy.log"; } ||
  fail "a second bridge on port $bridge_port exited $rc: $(cat "$out/busy.log")"
stop_bridge bridge
note "a port in use: exit 1; SIGTERM: exit 0"
