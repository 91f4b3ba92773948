#!/usr/bin/env bash
# deploy/systemd through `cmake --install` into a temporary prefix (docs/DEPLOY.md):
#  - the layout: bin/ services and tools, libexec/fcs/{fcs-service-exec,discovery-server.sh},
#    share/fcs/{config,web,systemd}, share/doc/fcs/DEPLOY.md; the units and fcs.env name this prefix,
#    not /opt/fcs;
#  - systemd-analyze verify passes with no message on fcs@.service (with realtime.conf as a
#    drop-in), fcs-discovery-server.service and fcs.target, and fails on a unit whose ExecStart is
#    missing (the check is real);
#  - fcs-service-exec --print: each instance's binary and options from the example fcs.env;
#  - the five services started by fcs-service-exec from the installed tree (lockstep, a 2 s copy of
#    paper-deadzone) give fcs-sim's trace.csv and metrics.json byte for byte;
#  - fcs-service-exec discovery-server (through the installed discovery-server.sh) in a namespace
#    listens at its entry of FCS_DISCOVERY_SERVER and stops cleanly (exit 0) on SIGINT, the unit's
#    KillSignal.
# Environment: FCS_BUILD_DIR (the configured and built tree), CMAKE_COMMAND, DDS domain id in $1.
# shellcheck source=tests/network/lib.sh
source "$(dirname "$0")/lib.sh"
: "${FCS_BUILD_DIR:?}" "${CMAKE_COMMAND:?}"
domain=${1:?usage: test_systemd_units.sh DOMAIN}
require_command systemd-analyze systemd

root=$work/prefix
"$CMAKE_COMMAND" --install "$FCS_BUILD_DIR" --prefix "$root" >"$work/install.log" 2>&1 ||
  fail "cmake --install failed: $(tail -n 5 "$work/install.log")"

# --- layout
for f in fcs-plant fcs-guidance fcs-controller fcs-allocator fcs-actuator-bank fcs-sim fcs-config fcs-fault fcs-monitor; do
  [[ -x $root/bin/$f ]] || fail "bin/$f not installed"
done
[[ -x $root/libexec/fcs/fcs-service-exec ]] || fail "libexec/fcs/fcs-service-exec not installed (or not executable)"
[[ -x $root/libexec/fcs/discovery-server.sh ]] || fail "libexec/fcs/discovery-server.sh not installed (or not executable)"
for f in share/fcs/config/services.yaml share/fcs/config/qos/fcs_profiles.xml share/fcs/config/scenarios/paper-deadzone.yaml \
  share/fcs/web/dashboard/index.html share/doc/fcs/DEPLOY.md \
  share/fcs/systemd/fcs@.service share/fcs/systemd/fcs-discovery-server.service share/fcs/systemd/fcs.target \
  share/fcs/systemd/fcs.env share/fcs/systemd/realtime.conf; do
  [[ -f $root/$f ]] || fail "$f not installed"
done
units=$root/share/fcs/systemd
if grep -n '/opt/fcs' "$units"/*.service "$units"/fcs.target "$units"/fcs.env >"$work/opt.txt"; then
  fail "installed files still name /opt/fcs: $(cat "$work/opt.txt")"
fi
grep -qx "ExecStart=$root/libexec/fcs/fcs-service-exec %i" "$units/fcs@.service" || fail "fcs@.service: ExecStart is not the installed wrapper"
note "installed into $root"

# --- systemd-analyze verify: silent and successful. A drop-in beside the unit is read with it.
check=$work/units
mkdir -p "$check/fcs@.service.d"
cp "$units"/fcs@.service "$units"/fcs-discovery-server.service "$units"/fcs.target "$check/"
cp "$units/realtime.conf" "$check/fcs@.service.d/realtime.conf"
for u in fcs@.service fcs-discovery-server.service fcs.target; do
  out=$(systemd-analyze verify "$check/$u" 2>&1) || fail "systemd-analyze verify $u failed: $out"
  [[ -z $out ]] || fail "systemd-analyze verify $u is not clean: $out"
done
# And it does catch a unit that cannot start.
broken=$work/broken
mkdir -p "$broken"
sed "s|^ExecStart=.*|ExecStart=$root/libexec/fcs/no-such-program %i|" "$units/fcs@.service" >"$broken/fcs@.service"
if out=$(systemd-analyze verify "$broken/fcs@.service" 2>&1); then
  fail "systemd-analyze verify passed a unit with a missing ExecStart: $out"
fi
grep -q 'is not executable' <<<"$out" || fail "systemd-analyze verify of the broken unit said: $out"
note "systemd-analyze verify: fcs@.service (+ realtime.conf), fcs-discovery-server.service, fcs.target clean"

# --- the wrapper's command lines from the example fcs.env (KEY=VALUE lines, as systemd reads them).
wrapper=$root/libexec/fcs/fcs-service-exec
# shellcheck disable=SC2016 # $0 and $@ belong to the inner bash
with_env() { env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin bash -c 'set -a; source "$0"; set +a; exec "$@"' "$units/fcs.env" "$@"; }
common="--scenario $root/share/fcs/config/scenarios/paper-deadzone.yaml --mode realtime --domain 0 --interface 192.0.2.11 --peers 192.0.2.12,192.0.2.13 --run flight-1"
declare -A expected=(
  [plant]="$root/bin/fcs-plant $common --out /var/lib/fcs/flight-1"
  [guidance]="$root/bin/fcs-guidance $common"
  [controller]="$root/bin/fcs-controller $common"
  [allocator]="$root/bin/fcs-allocator $common"
  [actuator_bank]="$root/bin/fcs-actuator-bank $common"
  [controller_standby]="$root/bin/fcs-controller $common --standby"
)
for name in "${!expected[@]}"; do
  got=$(with_env "$wrapper" --print "$name") || fail "fcs-service-exec --print $name failed"
  [[ $got == "${expected[$name]}" ]] || fail "fcs-service-exec --print $name: '$got', expected '${expected[$name]}'"
done
got=$(with_env env FCS_DISCOVERY_SERVER=192.0.2.10:11811,192.0.2.20:11812 FCS_DISCOVERY_SERVER_ID=1 "$wrapper" --print discovery-server) ||
  fail "fcs-service-exec --print discovery-server failed"
[[ $got == "$root/libexec/fcs/discovery-server.sh 192.0.2.20 11812 1" ]] || fail "discovery-server: '$got'"
expect_failure 2 "unknown NAME 'pilot'" with_env "$wrapper" pilot
expect_failure 2 "FCS_SCENARIO is not set" env -i PATH=/usr/bin:/bin "$wrapper" plant
expect_failure 2 "FCS_DISCOVERY_SERVER_ID 2, but FCS_DISCOVERY_SERVER '192.0.2.10:11811' has 1 entries" \
  env -i PATH=/usr/bin:/bin FCS_DISCOVERY_SERVER=192.0.2.10:11811 FCS_DISCOVERY_SERVER_ID=2 "$wrapper" discovery-server
note "fcs-service-exec maps every instance to its binary and options"

# --- a lockstep run of the five services through the wrapper, from the installed tree only.
scenario=$root/share/fcs/config/scenarios/net-short-2s.yaml
sed -e 's/^duration_s: .*/duration_s: 2.0/' -e 's/^name: .*/name: net-short-2s/' \
  "$root/share/fcs/config/scenarios/paper-deadzone.yaml" >"$scenario"
grep -q '^duration_s: 2.0$' "$scenario" || fail "could not shorten the scenario"
"$root/bin/fcs-sim" --scenario "$scenario" --out "$work/sim" --quiet || fail "installed fcs-sim failed"
declare -A pid_of
for name in actuator_bank allocator controller guidance plant; do
  env -i PATH=/usr/bin:/bin FCS_SCENARIO="$scenario" FCS_MODE=lockstep FCS_DOMAIN="$domain" FCS_OUT="$work/run" \
    "$wrapper" "$name" >"$work/$name.log" 2>&1 &
  pid_of[$name]=$!
  background_pids+=($!)
done
deadline=$((SECONDS + 120))
for name in plant actuator_bank allocator controller guidance; do
  while kill -0 "${pid_of[$name]}" 2>/dev/null && [[ $SECONDS -lt $deadline ]]; do sleep 0.2; done
  kill -0 "${pid_of[$name]}" 2>/dev/null && fail "$name still running after 120 s: $(tail -n 3 "$work/$name.log")"
  wait "${pid_of[$name]}"
  code=$?
  [[ $code -eq 0 ]] || fail "$name (through fcs-service-exec) exited $code: $(tail -n 3 "$work/$name.log")"
done
background_pids=()
for f in trace.csv metrics.json; do
  cmp -s "$work/sim/$f" "$work/run/$f" || fail "$f of the run through fcs-service-exec differs from fcs-sim's"
done
note "the five services through fcs-service-exec (installed tree, lockstep) match fcs-sim byte for byte"

# --- the discovery server, in a namespace of its own: listens at its entry, SIGINT stops it with 0.
require_root
subnet=$(free_subnet)
netns_up "$prefix" 1 --subnet "$subnet" >"$work/up.out" 2>"$work/up.err" || fail "up 1 failed: $(cat "$work/up.err")"
# A background job of a non-interactive shell starts with SIGINT ignored; systemd starts its
# services with every signal at its default, as this does.
ip netns exec "${prefix}1" env -i PATH=/usr/bin:/bin FCS_DISCOVERY_SERVER="192.0.2.99:11811,$subnet.1:11888" \
  FCS_DISCOVERY_SERVER_ID=1 FCS_RUNTIME_DIR="$work" python3 -c '
import os, signal, sys
signal.signal(signal.SIGINT, signal.SIG_DFL)
os.execv(sys.argv[1], sys.argv[1:])
' "$wrapper" discovery-server >"$work/discovery.log" 2>&1 &
server=$!
background_pids+=("$server")
for _ in $(seq 100); do
  grep -q 'Server is running' "$work/discovery.log" && break
  kill -0 "$server" 2>/dev/null || break
  sleep 0.1
done
grep -q "Server Addresses:   UDPv4:\[$subnet.1\]:11888" "$work/discovery.log" ||
  fail "the discovery server did not start at $subnet.1:11888: $(cat "$work/discovery.log")"
grep -q 'Server ID:          1' "$work/discovery.log" || fail "the discovery server is not id 1: $(cat "$work/discovery.log")"
kill -INT "$server"
for _ in $(seq 50); do
  kill -0 "$server" 2>/dev/null || break
  sleep 0.1
done
kill -0 "$server" 2>/dev/null && fail "the discovery server is still running 5 s after SIGINT"
wait "$server"
code=$?
[[ $code -eq 0 ]] || fail "the discovery server exited $code on SIGINT"
grep -q 'Server shut down' "$work/discovery.log" || fail "no clean shutdown: $(cat "$work/discovery.log")"
background_pids=()
note "fcs-service-exec discovery-server: id 1 at $subnet.1:11888, SIGINT -> exit 0"
note "passed"
