#!/usr/bin/env bash
# fcs-monitor --once (docs/USAGE.md, Monitoring):
#   - an empty domain: it says so (JSON "empty": true; the table says nothing was heard), exit 3,
#     within monitor.discovery_s + 1 s;
#   - beside two realtime loops on the machine's two cores (the watched one and another on the next
#     domain), --once --json answers within discovery_s + 1 s with all five services of the watched
#     run alive, in realtime mode, 5 tries of 5; a fault injected with fcs-fault shows on that surface
#     and no other;
#   - presence: a service that was never heard from in the window is "not_heard" (a loop started
#     without guidance), one frozen (SIGSTOP) for a second is "stale", one frozen past its status
#     lease is "gone"; the others stay alive;
#   - launch.sh started in the background by a script stops on SIGINT: exit 130, no service left
#     running, no pid file left.
# usage: test_monitor.sh DOMAIN (DOMAIN + 1 carries the second loop, DOMAIN + 2 a partial one)
source "$(dirname "$0")/lib.sh"
domain=$1
clean_shm_leftovers
monitor=$FCS_BIN_DIR/fcs-monitor

scenario=$(short_scenario paper-deadzone 60)  # the test stops both runs with SIGINT once done
services_config=$work/config/services.yaml
discovery_s=$(sed -n 's/^  discovery_s: *\([0-9.]*\).*/\1/p' "$services_config")
[[ -n $discovery_s ]] || fail "no monitor.discovery_s in $services_config"
# A second services config whose monitor listens 1 s (an empty domain answers at once).
short_config=$work/config/services-1s.yaml
sed 's/^  discovery_s: *[0-9.]*/  discovery_s: 1/' "$services_config" >"$short_config"
grep -q "^  discovery_s: 1" "$short_config" || fail "could not set monitor.discovery_s"

# once OUT CONFIG DOMAIN [--json]: one snapshot; sets once_rc and once_s (its wall time). At the
# services' SCHED_FIFO priority, as an operator runs it beside realtime loops (docs/USAGE.md): under
# the normal scheduler two loops' SCHED_FIFO threads left it, on two cores, 1.9 s late once.
once() {
  local out=$1 config=$2 d=$3 t0
  shift 3
  t0=$EPOCHREALTIME
  once_rc=0
  chrt -f "$fifo_priority" "$monitor" --once --domain "$d" --services-config "$config" "$@" >"$out" 2>"$out.err" || once_rc=$?
  once_s=$(awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.2f", b - a }')
}
within() {  # WINDOW_S: the last snapshot answered within WINDOW_S + 1 s
  awk -v s="$once_s" -v w="$1" 'BEGIN { exit !(s <= w + 1) }' || fail "fcs-monitor --once took $once_s s, window $1 s"
}

# ---- an empty domain
once "$work/empty.json" "$short_config" $((domain + 2)) --json
[[ $once_rc -eq 3 ]] || fail "an empty domain: exit $once_rc, expected 3: $(cat "$work/empty.json.err")"
within 1
/usr/bin/python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); assert d["empty"] and not d["services"], d' \
  "$work/empty.json" || fail "an empty domain: the JSON does not say so: $(cat "$work/empty.json")"
once "$work/empty.txt" "$short_config" $((domain + 2))
{ [[ $once_rc -eq 3 ]] && grep -q "no FCS service heard from in 1 s" "$work/empty.txt"; } ||
  fail "an empty domain: the table does not say so (exit $once_rc): $(cat "$work/empty.txt")"
note "empty domain: said so, exit 3, in $once_s s"

# ---- a service never heard from: four services by hand, no guidance (they wait for it at startup)
partial=()
for s in plant controller allocator actuator_bank; do
  args=(--scenario "$scenario" --domain $((domain + 2)))
  [[ $s == plant ]] && args+=(--out "$work/partial")
  "$FCS_BIN_DIR/fcs-${s//_/-}" "${args[@]}" >"$work/partial-$s.log" 2>&1 &
  partial+=("$!")
  background_pids+=("$!")
done
for _ in $(seq 1 100); do  # until each has joined the domain (its first log line): 10 s
  [[ $(cat "$work"/partial-*.log 2>/dev/null | grep -c " on domain $((domain + 2)) ") -eq 4 ]] && break
  sleep 0.1
done
once "$work/partial.json" "$services_config" $((domain + 2)) --json
kill "${partial[@]}" 2>/dev/null
[[ $once_rc -eq 0 ]] || fail "partial loop: exit $once_rc: $(cat "$work/partial.json.err")"
/usr/bin/python3 - "$work/partial.json" <<'EOF' || fail "partial loop: $(cat "$work/partial.json")"
import json, sys
s = json.load(open(sys.argv[1]))["services"]
assert s["guidance"]["presence"] == "not_heard" and not s["guidance"]["alive"] and s["guidance"]["state"] is None, s["guidance"]
for n in ("plant", "controller", "allocator", "actuator_bank"):
    assert s[n]["presence"] == "alive", (n, s[n])
EOF
note "never heard from: not_heard; the others alive"

# ---- two realtime loops
launch_background "$work/rt" --scenario "$scenario" --mode realtime --domain "$domain"
rt_pid=$launch_pid
launch_background "$work/other" --scenario "$scenario" --mode realtime --domain $((domain + 1))
for try in 1 2 3 4 5; do
  once "$work/try$try.json" "$services_config" "$domain" --json
  [[ $once_rc -eq 0 ]] || fail "try $try: exit $once_rc: $(cat "$work/try$try.json.err")"
  within "$discovery_s"
  /usr/bin/python3 - "$work/try$try.json" <<'EOF' || fail "try $try: not all five alive: $(cat "$work/try$try.json")"
import json, sys
d = json.load(open(sys.argv[1]))
assert len(d["runs"]) == 1, d["runs"]
for n in ("plant", "guidance", "controller", "allocator", "actuator_bank"):
    v = d["services"][n]
    assert v["alive"] and v["presence"] == "alive" and v["mode"] == "realtime", (n, v)
for v in d["surfaces"].values():
    assert isinstance(v["command_rad"], (int, float)) and isinstance(v["position_rad"], (int, float)), v
EOF
  note "try $try: all five alive, answered in $once_s s (window $discovery_s s)"
done

# A fault injected with fcs-fault shows on that surface only.
"$FCS_BIN_DIR/fcs-fault" inject --domain "$domain" --scenario "$scenario" --surface pitch_flap --type stuck \
  --timeout-s 10 >"$work/inject.out" 2>&1 || fail "fcs-fault inject exited $?: $(cat "$work/inject.out")"
once "$work/fault.json" "$services_config" "$domain" --json
/usr/bin/python3 - "$work/fault.json" <<'EOF' || fail "the fault on pitch_flap: $(cat "$work/fault.json")"
import json, sys
f = json.load(open(sys.argv[1]))["surfaces"]
assert f["pitch_flap"]["fault"] == "stuck" and "stuck" in f["pitch_flap"]["health_detail"], f["pitch_flap"]
for n, v in f.items():
    assert n == "pitch_flap" or v["fault"] == "none", (n, v)
EOF
note "the fault on pitch_flap, and on no other surface"

# Frozen guidance, seen by two snapshots started together, with windows of 4 s and 6 s, guidance
# frozen 3 s in (once they heard it: a frozen participant answers no discovery): 1 s later it is
# stale (no status for more than monitor.stale_after_ms, its lease of 2 s not lapsed), 3 s later gone.
for w in 4 6; do
  sed "s/^  discovery_s: *[0-9.]*/  discovery_s: $w/" "$services_config" >"$work/config/services-${w}s.yaml"
done
guidance=$(cat "$work/rt/guidance.pid")
once "$work/stale.json" "$work/config/services-4s.yaml" "$domain" --json &
stale_pid=$!
once "$work/gone.json" "$work/config/services-6s.yaml" "$domain" --json &
gone_pid=$!
sleep 3  # the freeze's place in both windows
kill -STOP "$guidance"
wait "$stale_pid" "$gone_pid"
kill -CONT "$guidance"
for case in stale gone; do
  /usr/bin/python3 - "$work/$case.json" "$case" <<'EOF' || fail "frozen guidance, $case: $(cat "$work/$case.json")"
import json, sys
s = json.load(open(sys.argv[1]))["services"]
assert s["guidance"]["presence"] == sys.argv[2] and not s["guidance"]["alive"], s["guidance"]
for n in ("plant", "controller", "allocator", "actuator_bank"):
    assert s[n]["alive"], (n, s[n])
EOF
done
note "frozen guidance: stale within its lease, gone past it; the others alive"

# Both launchers were started in the background by this script: SIGINT stops each run, exit 130,
# nothing left behind (no process of the run, no pid file).
for l in "$rt_pid:rt" "$launch_pid:other"; do
  pid=${l%%:*} dir=$work/${l#*:}
  services_pids=$(cat "$dir"/*.pid)
  kill -INT "$pid"
  rc=0
  wait "$pid" || rc=$?
  [[ $rc -eq 130 ]] || fail "launch.sh exited $rc after SIGINT, expected 130: $(tail -n 3 "$dir.err")"
  for p in $services_pids; do ! kill -0 "$p" 2>/dev/null || fail "pid $p of $dir still runs after the launcher's exit"; done
  [[ -z $(ls "$dir"/*.pid 2>/dev/null) ]] || fail "pid files left in $dir: $(ls "$dir"/*.pid)"
  grep -q "^launch: interrupted (SIGINT)" "$dir.err" || fail "the launcher did not say it was interrupted: $(tail -n 3 "$dir.err")"
done
note "both runs stopped by SIGINT (exit 130), nothing left running, no pid file left"
