#!/usr/bin/env bash
# The discovery-server line of README.md as written: `fast-discovery-server -i 0 -l IP -p PORT`,
# nothing else, on host 1 of two namespaces, and the services with only --interface (their host's
# address), --discovery-server IP:PORT and --run. Plant, guidance and the controller share the
# server's host (the server answers them at 127.0.0.1, where the clients listen too); the allocator
# and the actuator bank are on host 2. The lockstep run equals fcs-sim's byte for byte, and
# fcs-monitor (a super client) on the server's host sees the five services alive during it.
# usage: test_bare_discovery_server.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
port=$((11811 + domain))

# The command exactly as README.md has it, with IP and PORT filled in.
# shellcheck disable=SC2016 # the backquotes are Markdown's, not the shell's
readme_cmd=$(grep -o '`fast-discovery-server [^`]*`' "$FCS_SOURCE_DIR/README.md" | head -n 1 | tr -d '`')
[[ $readme_cmd == "fast-discovery-server -i 0 -l IP -p PORT" ]] ||
  fail "README.md's discovery-server command is '$readme_cmd', not the one this test runs"
read -r -a server_cmd <<<"${readme_cmd/IP/$(host_ip 1)}"
server_cmd=("${server_cmd[@]/PORT/$port}")

# Long enough (20 000 lockstep steps, several seconds) to outlast the monitor's discovery window.
scenario=$(short_scenario paper-deadzone 20)
run_sim "$scenario" "$work/sim"
make_hosts 2
mkdir -p "$work/dds"
# A background job of a script has SIGINT ignored, and the server stops on SIGINT only; no
# function around it, so that $! is the server's pid (ip netns exec and env exec it).
ip netns exec "$(host_ns 1)" env --default-signal=INT "${server_cmd[@]}" >"$work/server.log" 2>&1 &
server_pid=$!
background_pids+=("$server_pid")
for _ in $(seq 1 50); do
  in_host 1 ss -uln | grep -q "[:.]$port " && break
  kill -0 "$server_pid" 2>/dev/null || fail "${server_cmd[*]} exited: $(cat "$work/server.log")"
  sleep 0.1
done
in_host 1 ss -uln | grep -q "[:.]$port " || fail "${server_cmd[*]} does not listen on port $port"

declare -A pid_of
# start HOST SERVICE [ARGS...]
start() {
  local h=$1 s=$2
  shift 2
  in_host "$h" "$FCS_BIN_DIR/fcs-${s//_/-}" --scenario "$scenario" --mode lockstep --domain "$domain" \
    --interface "$(host_ip "$h")" --discovery-server "$(host_ip 1):$port" --run bare-server "$@" \
    >"$work/dds/$s.log" 2>&1 &
  pid_of[$s]=$!
  background_pids+=("$!")
}
start 2 actuator_bank
start 2 allocator
start 1 controller
start 1 guidance
start 1 plant --out "$work/dds"
for _ in $(seq 1 300); do
  grep -q "all five services READY" "$work/dds/plant.log" 2>/dev/null && break
  kill -0 "${pid_of[plant]}" 2>/dev/null || break
  sleep 0.1
done
in_host 1 "$FCS_BIN_DIR/fcs-monitor" --once --json --domain "$domain" --interface "$(host_ip 1)" \
  --discovery-server "$(host_ip 1):$port" --run bare-server >"$work/monitor.json" 2>"$work/monitor.err" ||
  fail "fcs-monitor on the server's host exited $?: $(cat "$work/monitor.err")"
wait "${pid_of[plant]}" || fail "fcs-plant exited $?: $(tail -n 3 "$work/dds/plant.log")"
for s in guidance controller allocator actuator_bank; do
  wait "${pid_of[$s]}" || fail "$s exited $?: $(tail -n 3 "$work/dds/$s.log")"
done
assert_identical_runs "$work/sim" "$work/dds"
/usr/bin/python3 - "$work/monitor.json" <<'PY' || fail "fcs-monitor did not see the five services: $(cat "$work/monitor.json")"
import json, sys
services = json.load(open(sys.argv[1]))["services"]
missing = [n for n in ("plant", "guidance", "controller", "allocator", "actuator_bank")
           if not services.get(n, {}).get("alive")]
sys.exit(1 if missing else 0)
PY
kill -INT "$server_pid"
for _ in $(seq 1 50); do
  kill -0 "$server_pid" 2>/dev/null || break
  sleep 0.1
done
kill -0 "$server_pid" 2>/dev/null && fail "the discovery server did not stop within 5 s of SIGINT"
wait "$server_pid" || fail "the discovery server exited $? on SIGINT: $(tail -n 3 "$work/server.log")"
note "'${server_cmd[*]}' on host 1: services on its host and on host 2 identical to fcs-sim, seen by fcs-monitor"
