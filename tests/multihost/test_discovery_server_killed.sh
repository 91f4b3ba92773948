#!/usr/bin/env bash
# A discovery server killed mid-run: the matched loop keeps flying (discovery is over; the data and
# the participants' liveliness go peer to peer). A realtime run over three namespaces whose server is
# SIGKILLed once all five are READY completes: every step in the trace, every service exit 0, nobody
# declared lost -- for 13 s, past the participants' 10 s lease. A participant that joins afterwards,
# through the dead server, discovers nobody: fcs-monitor sees no service.
# usage: test_discovery_server_killed.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
readonly seconds=13  # > leaseDuration (10 s) of the fcs_participant profile
scenario=$(short_scenario paper-deadzone "$seconds")
make_hosts 3
port=$((11811 + domain))
write_inventory "$work/hosts.yaml" "$port"

launch_background "$work/dds" --scenario "$scenario" --mode realtime --domain "$domain" --hosts "$work/hosts.yaml"
server_pid=$(cat "$work/dds/discovery_server.pid") || fail "no discovery_server.pid"
kill -KILL "$server_pid" || fail "cannot kill the discovery server ($server_pid)"

# fcs-monitor exits 3 when it hears nobody, as it should here.
in_host 2 "$FCS_BIN_DIR/fcs-monitor" --once --json --domain "$domain" --interface "$(host_ip 2)" \
  --discovery-server "$(host_ip 1):$port" >"$work/monitor.json" 2>"$work/monitor.err"
rc=$?
[[ $rc -eq 3 ]] || fail "fcs-monitor exited $rc, expected 3 (nobody heard): $(cat "$work/monitor.err")"
wait "$launch_pid" || { cat "$work/dds.err" >&2; fail "the run failed after the discovery server was killed"; }
steps=$(($(wc -l <"$work/dds/trace.csv") - 1))
[[ $steps -eq $((seconds * 1000)) ]] || fail "trace.csv has $steps steps, expected $((seconds * 1000))"
! grep -h " lost at step" "$work/dds/"*.log || fail "a service was declared lost after the server died"
/usr/bin/python3 - "$work/monitor.json" <<'PY' || fail "the late monitor discovered services through a dead server"
import json, sys
snapshot = json.load(open(sys.argv[1]))
alive = [name for name, s in snapshot["services"].items() if s["alive"]]
sys.exit(1 if alive or snapshot["runs"] else 0)
PY
note "server killed at the start; the ${seconds} s realtime run completed, nobody lost; a late monitor saw no service"
