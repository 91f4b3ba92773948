#!/usr/bin/env bash
# A discovery server killed mid-run: the matched loop keeps flying (discovery is over; the data go
# peer to peer), so the lockstep run still equals fcs-sim byte for byte. A participant that joins
# afterwards, through the dead server, discovers nobody: fcs-monitor sees no service.
# usage: test_discovery_server_killed.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
scenario=$(short_scenario paper-deadzone 8)
run_sim "$scenario" "$work/sim"
make_hosts 3
port=$((11811 + domain))
write_inventory "$work/hosts.yaml" "$port"

launch_background "$work/dds" --scenario "$scenario" --mode lockstep --domain "$domain" --hosts "$work/hosts.yaml"
server_pid=$(cat "$work/dds/discovery_server.pid") || fail "no discovery_server.pid"
kill -KILL "$server_pid" || fail "cannot kill the discovery server ($server_pid)"
note "discovery server killed at step $(grep -c . "$work/dds/trace.csv" 2>/dev/null || echo '?')"

in_host 2 "$FCS_BIN_DIR/fcs-monitor" --once --json --domain "$domain" --interface "$(host_ip 2)" \
  --discovery-server "$(host_ip 1):$port" >"$work/monitor.json" 2>"$work/monitor.err" ||
  fail "fcs-monitor exited $?: $(cat "$work/monitor.err")"
kill -0 "$launch_pid" 2>/dev/null || note "(the run ended before the late monitor finished)"
wait "$launch_pid" || { cat "$work/dds.err" >&2; fail "the run failed after the discovery server was killed"; }
assert_identical_runs "$work/sim" "$work/dds"
/usr/bin/python3 - "$work/monitor.json" <<'PY' || fail "the late monitor discovered services through a dead server"
import json, sys
snapshot = json.load(open(sys.argv[1]))
alive = [name for name, s in snapshot["services"].items() if s["alive"]]
sys.exit(1 if alive or snapshot["runs"] else 0)
PY
note "run identical to fcs-sim after the server died; a monitor joining later discovered no service"
