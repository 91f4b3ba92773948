#!/usr/bin/env bash
# deploy/launch.sh: one scenario across the five FCS service processes (SPEC §2, §8).
#   launch.sh --scenario FILE [--mode lockstep|realtime] [--domain N] [--out DIR]
#             [--record FILE.mcap | --await-recorder] [--services-config FILE] [--order ORDER]
#             [--start-gap-ms MS] [--standby-controller] [--run ID] [--hosts FILE] [--secure KEYSTORE]
# Starts fcs-plant, fcs-guidance, fcs-controller, fcs-allocator and fcs-actuator-bank, and fcs-fdir
# when the scenario names an fdir preset (any order works: the plant starts step 0 only once all are
# READY), waits for the run, and stops
# everything (SIGTERM, then SIGKILL after launch.stop_timeout_s) on completion, on a failure or on
# Ctrl-C. DIR gets every service's log (<service>.log) plus trace.csv and metrics.json, and
# <service>.pid while the run lasts. --record starts fcs-record first (log: DIR/record.log), makes
# every service wait for it (--await-recorder) so the recording holds the run from step 0, and
# closes the recording (SIGINT) once the services have stopped. --await-recorder makes them wait for
# an fcs-record started by someone else.
# --standby-controller (realtime only) also starts a hot-standby fcs-controller (--standby, log
# DIR/controller_standby.log) right after the controller: the run survives losing either one of the
# two (exit 0), not both.
# --hosts FILE spreads the run over the hosts of an inventory (docs/DEPLOY.md, `fcs-config hosts`):
# each service runs through its host's command prefix (`ip netns exec NS`, `ssh HOST`) with
# --interface set to the host's address and either --peers (every host's address) or
# --discovery-server (the inventory's server, which the launcher starts with deploy/discovery-server.sh
# and stops with SIGINT). fcs-record runs on the inventory's recorder host. Logs still come to DIR.
# --secure KEYSTORE runs the loop with DDS-Security (docs/SECURITY.md): every service, and fcs-record
# with --record, takes --keystore KEYSTORE and acts as its own enclave (fcs-record as recorder).
# Not with a discovery server (Fast DDS 2.9 has no secure one): use static peers.
# Every run has an identity (--run ID, else FCS_RUN, else one made from host, time and pid; written
# to DIR/run_id): its services and recorder publish in the DDS partition fcs.run.ID, so that a second
# loop on the same domain cannot disturb this one (and refuses to start: exit 2).
# Exit status: 0 when every service exited 0; 2 for a missing or malformed scenario or config;
# 3 when the run stalled; 1 for any other failure; 130 when interrupted. A failure names the
# service that caused it: services that stop because another one failed exit 4 and are not blamed.
# Binaries come from build/bin of this repository, or FCS_BIN_DIR; launch.* of the services config
# comes from `fcs-config get services` (docs/CONFIG.md).
set -uo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin_dir=${FCS_BIN_DIR:-$repo/build/bin}
services=(plant guidance controller allocator actuator_bank)  # and fdir when the scenario names one (below)

usage() {
  # The header comment, up to `set -uo pipefail`.
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"
  cat <<EOF
ORDER is a comma-separated list of the run's services (the five, and fdir when the scenario names an
fdir preset), or 'reverse' or 'random'
(default: actuator_bank,allocator,controller,guidance,plant). MS delays each start.
EOF
}

say() { echo "launch: $*" >&2; }
die() {
  local code=$1
  shift
  say "$*"
  # A discovery server already started goes with us (stop_server is defined once it can be needed).
  if declare -F stop_server >/dev/null; then stop_server; fi
  exit "$code"
}

scenario="" mode="lockstep" domain="" out_dir="" services_config="" order="" start_gap_ms=0 record=""
await_recorder=0 standby=0 run=${FCS_RUN:-} hosts_file="" keystore=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --scenario) scenario=${2:-}; shift 2 ;;
    --mode) mode=${2:-}; shift 2 ;;
    --domain) domain=${2:-}; shift 2 ;;
    --out) out_dir=${2:-}; shift 2 ;;
    --record) record=${2:-}; shift 2 ;;
    --await-recorder) await_recorder=1; shift ;;
    --standby-controller) standby=1; shift ;;
    --services-config) services_config=${2:-}; shift 2 ;;
    --order) order=${2:-}; shift 2 ;;
    --start-gap-ms) start_gap_ms=${2:-}; shift 2 ;;
    --run) run=${2:-}; shift 2 ;;
    --hosts) hosts_file=${2:-}; shift 2 ;;
    --secure) keystore=${2:-}; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) usage >&2; die 2 "unknown argument '$1'" ;;
  esac
done

[[ -n $scenario ]] || die 2 "--scenario FILE is required"
[[ -f $scenario ]] || die 2 "$scenario: cannot open file"
[[ $mode == lockstep || $mode == realtime ]] || die 2 "--mode: expected lockstep or realtime, got '$mode'"
[[ -z $domain || $domain =~ ^[0-9]+$ ]] || die 2 "--domain: expected a whole number, got '$domain'"
[[ $start_gap_ms =~ ^[0-9]+$ ]] || die 2 "--start-gap-ms: expected a whole number, got '$start_gap_ms'"
[[ -z $record || $record == *.mcap ]] || die 2 "--record: expected a FILE.mcap, got '$record'"

if [[ -z $run ]]; then
  host=$(uname -n)
  run=$(echo "${host%%.*}" | tr -c 'A-Za-z0-9._\n-' '-')-$(date +%Y%m%dT%H%M%S)-$$
fi
[[ $run =~ ^[A-Za-z0-9._-]{1,64}$ ]] || die 2 "--run: expected 1 to 64 characters of A-Z a-z 0-9 . _ -, got '$run'"
export FCS_RUN=$run  # every process of the run takes it (services, fcs-record)

if [[ -n $keystore ]]; then
  [[ -d $keystore ]] || die 2 "--secure: $keystore is not a directory (make one with deploy/security/make-keystore.sh)"
  keystore=$(cd "$keystore" && pwd)
fi

binary_of() {
  if [[ $1 == controller_standby ]]; then echo "$bin_dir/fcs-controller"; else echo "$bin_dir/fcs-${1//_/-}"; fi
}
for s in "${services[@]}"; do
  [[ -x $(binary_of "$s") ]] || die 1 "$(binary_of "$s") not found (build first, or set FCS_BIN_DIR)"
done
[[ -x $bin_dir/fcs-config ]] || die 1 "$bin_dir/fcs-config not found (build first, or set FCS_BIN_DIR)"

# The inventory (--hosts): per service its host's prefix and network options. Without it every
# process runs here on loopback, as always.
declare -A prefix_of net_args_of
server_prefix="" server_address="" recorder_host=""
declare -A host_prefix host_address
if [[ -n $hosts_file ]]; then
  inventory=$("$bin_dir/fcs-config" hosts "$hosts_file" 2>&1) || { echo "$inventory" >&2; exit 2; }
  peers=""
  while IFS=$'\t' read -r kind a b c d; do
    case $kind in
      host)  # NAME ADDRESS SERVICES PREFIX
        host_address[$a]=$b host_prefix[$a]=$d
        peers+=${peers:+,}$b
        [[ $c == - ]] || for s in ${c//,/ }; do prefix_of[$s]=$d net_args_of[$s]=$a; done
        ;;
      server) server_address=$b server_prefix=${host_prefix[$a]} ;;
      recorder) recorder_host=$a ;;
    esac
  done <<<"$inventory"
  # net_args_of held each service's host; now its options.
  for s in "${!net_args_of[@]}"; do
    h=${net_args_of[$s]}
    if [[ -n $server_address ]]; then
      net_args_of[$s]="--interface ${host_address[$h]} --discovery-server $server_address"
    else
      net_args_of[$s]="--interface ${host_address[$h]} --peers $peers"
    fi
  done
  [[ -z $keystore || -z $server_address ]] ||
    die 2 "--secure with a discovery server ($hosts_file): Fast DDS 2.9 has no secure discovery server; use static peers"
  [[ $standby -eq 0 || -n ${prefix_of[controller_standby]:-} ]] ||
    die 2 "$hosts_file: --standby-controller needs a host listing controller_standby"
  if [[ -n $recorder_host ]]; then
    prefix_of[fcs-record]=${host_prefix[$recorder_host]}
    if [[ -n $server_address ]]; then
      net_args_of[fcs-record]="--interface ${host_address[$recorder_host]} --discovery-server $server_address"
    else
      net_args_of[fcs-record]="--interface ${host_address[$recorder_host]} --peers $peers"
    fi
  fi
fi
# on_host SERVICE COMMAND...: runs COMMAND where SERVICE runs, with its network options appended.
# Only in a subshell (`&` or `$(...)`): it execs, so that $! is the program's pid (signals reach it).
on_host() {
  local s=$1
  shift
  # shellcheck disable=SC2086  # the prefix and the options are words by design
  exec ${prefix_of[$s]:-} "$@" ${net_args_of[$s]:-}
}

common_args=(--scenario "$scenario" --mode "$mode")
[[ -n $keystore ]] && common_args+=(--keystore "$keystore")
[[ -n $domain ]] && common_args+=(--domain "$domain")
[[ -n $services_config ]] && common_args+=(--services-config "$services_config")
# Recording: every service waits for fcs-record's readers before READY, so step 0 is recorded.
[[ -n $record || $await_recorder == 1 ]] && common_args+=(--await-recorder)
# Hot standby: the plant waits for it and survives losing one controller (the plant's --check below
# refuses it in lockstep).
[[ $standby -eq 1 ]] && common_args+=(--standby-controller)

# The plant loads scenario, services config and QoS profiles exactly as the run will: a bad file
# stops everything here, with the loader's reason, before any process starts.
if ! check=$(on_host plant "$(binary_of plant)" "${common_args[@]}" --run "$run" --check 2>&1); then
  echo "$check" >&2
  exit 2
fi

# The processes of this run: the five services, fcs-fdir when the scenario names an fdir preset
# (fcs-config processes), and the hot-standby controller with --standby-controller.
processes=$("$bin_dir/fcs-config" processes "$scenario" 2>&1) || { echo "$processes" >&2; exit 2; }
mapfile -t services <<<"$processes"
for s in "${services[@]}"; do
  [[ -x $(binary_of "$s") ]] || die 1 "$(binary_of "$s") not found (build first, or set FCS_BIN_DIR)"
  [[ -z $hosts_file || -n ${prefix_of[$s]+set} ]] || die 2 "$hosts_file: the run has $s but no host lists it"
done
run_services=("${services[@]}")
[[ $standby -eq 1 ]] && run_services+=(controller_standby)

[[ -n $services_config ]] || services_config=$(dirname "$scenario")/../services.yaml
# The launcher's own timing, launch.* of the services config, as the services' loader validated it.
launch_keys=(launch.exit_timeout_s launch.stop_timeout_s launch.discovery_server_start_timeout_s)
if ! timings=$("$bin_dir/fcs-config" get services "$services_config" "${launch_keys[@]}" 2>&1); then
  echo "$timings" >&2
  exit 2
fi
{ read -r exit_timeout_s; read -r stop_timeout_s; read -r server_start_timeout_s; } <<<"$timings"

if [[ -z $out_dir ]]; then
  out_dir=$repo/out/$(basename "$scenario" .yaml)-$mode
fi
mkdir -p "$out_dir" || die 1 "cannot create $out_dir"
echo "$run" >"$out_dir/run_id"
rm -f "$out_dir"/{trace.csv,metrics.json} "$out_dir"/{plant,guidance,controller,controller_standby,allocator,actuator_bank,fdir}.{log,pid}

case $order in
  "") start_order=(actuator_bank allocator controller guidance plant) ;;
  reverse) start_order=(plant guidance controller allocator actuator_bank) ;;
esac
# fcs-fdir starts first, or last in reverse.
if [[ ${#services[@]} -gt 5 && ( -z $order || $order == reverse ) ]]; then
  if [[ $order == reverse ]]; then start_order+=(fdir); else start_order=(fdir "${start_order[@]}"); fi
fi
case $order in
  "" | reverse) ;;
  random) mapfile -t start_order < <(printf '%s\n' "${services[@]}" | shuf) ;;
  *)
    IFS=, read -r -a start_order <<<"$order"
    sorted_given=$(printf '%s\n' "${start_order[@]}" | sort | tr '\n' ' ')
    sorted_all=$(printf '%s\n' "${services[@]}" | sort | tr '\n' ' ')
    [[ $sorted_given == "$sorted_all" ]] || die 2 "--order: expected each of ${services[*]} once, got '$order'"
    ;;
esac
if [[ $standby -eq 1 ]]; then
  # The standby starts right after the primary.
  with_standby=()
  for s in "${start_order[@]}"; do
    with_standby+=("$s")
    [[ $s == controller ]] && with_standby+=(controller_standby)
  done
  start_order=("${with_standby[@]}")
fi

declare -A pid_of service_of exit_of stopped_by_us
alive=()
exit_order=()
failed=0
interrupted=0

# Records every service that has exited since the last call. bash reaps its children as they end,
# so a pid that no longer answers kill -0 has exited and `wait PID` returns its status.
reap_exited() {
  local keep=() p s code why
  for p in "${alive[@]}"; do
    if kill -0 "$p" 2>/dev/null; then
      keep+=("$p")
      continue
    fi
    wait "$p" 2>/dev/null
    code=$?
    s=${service_of[$p]}
    exit_of[$s]=$code
    exit_order+=("$s")
    if [[ $code -eq 0 ]]; then
      say "$s exited 0"
    elif [[ $standby -eq 1 && ($s == controller || $s == controller_standby) && -z ${stopped_by_us[$s]:-} ]] &&
      twin_alive "$s"; then
      # Hot standby: one controller lost, the other carries fcs/virtual_command on.
      say "$s exited $code; $(twin_of "$s") carries on (hot standby)"
      tolerated_loss=$s
    else
      why=$(grep -E ' (error|critical): ' "$out_dir/$s.log" | tail -n 1 | sed 's/^.* \(error\|critical\): //')
      say "$s exited $code${why:+: $why}"
      failed=1
    fi
  done
  alive=("${keep[@]+"${keep[@]}"}")
}

# Hot standby: the other controller instance, and whether it is still running.
twin_of() { if [[ $1 == controller ]]; then echo controller_standby; else echo controller; fi; }
twin_alive() {
  local twin p
  twin=$(twin_of "$1")
  for p in "${alive[@]}"; do [[ ${service_of[$p]} == "$twin" ]] && return 0; done
  return 1
}
tolerated_loss=""

readonly poll_s=0.1  # how often the launcher looks at its children and the plant's log

# SIGTERM to every service still running, SIGKILL to those left after stop_timeout_s.
stop_all() {
  [[ ${#alive[@]} -gt 0 ]] || return 0
  local names=()
  for p in "${alive[@]}"; do names+=("${service_of[$p]}"); done
  say "stopping ${names[*]} (SIGTERM)"
  for p in "${alive[@]}"; do stopped_by_us[${service_of[$p]}]=1; done
  kill -TERM "${alive[@]}" 2>/dev/null
  local deadline=$((SECONDS + ${stop_timeout_s%.*}))
  reap_exited
  while [[ ${#alive[@]} -gt 0 && $SECONDS -lt $deadline ]]; do
    sleep "$poll_s"
    reap_exited
  done
  if [[ ${#alive[@]} -gt 0 ]]; then
    names=()
    for p in "${alive[@]}"; do names+=("${service_of[$p]}"); done
    say "${names[*]} still running after ${stop_timeout_s} s: SIGKILL"
    kill -KILL "${alive[@]}" 2>/dev/null
    while [[ ${#alive[@]} -gt 0 ]]; do
      sleep "$poll_s"
      reap_exited
    done
  fi
}

on_signal() { interrupted=1; }
trap on_signal INT TERM

server_pid=""
# The discovery server stops on SIGINT only (fast-discovery-server of fastdds-tools).
stop_server() {
  [[ -n $server_pid ]] || return 0
  kill -INT "$server_pid" 2>/dev/null
  wait "$server_pid" 2>/dev/null
  server_pid=""
}
if [[ -n $server_address ]]; then
  # shellcheck disable=SC2086
  FCS_RUNTIME_DIR=$out_dir $server_prefix "$repo/deploy/discovery-server.sh" "${server_address%:*}" \
    "${server_address##*:}" 0 >"$out_dir/discovery_server.log" 2>&1 &
  server_pid=$!
  echo "$server_pid" >"$out_dir/discovery_server.pid"
  server_deadline=$(awk -v s="$server_start_timeout_s" -v now="$(date +%s.%N)" 'BEGIN { printf "%.3f", now + s }')
  while awk -v d="$server_deadline" -v now="$(date +%s.%N)" 'BEGIN { exit !(now < d) }'; do
    grep -q "Server is running" "$out_dir/discovery_server.log" && break
    kill -0 "$server_pid" 2>/dev/null || break
    sleep "$poll_s"
  done
  grep -q "Server is running" "$out_dir/discovery_server.log" ||
    die 1 "the discovery server did not start on $server_address: $(tail -n 3 "$out_dir/discovery_server.log")"
  say "discovery server 0 at $server_address"
fi

recorder_pid=""
# Closes the recording: SIGINT writes the summary and footer.
stop_recorder() {
  [[ -n $recorder_pid ]] || return 0
  kill -INT "$recorder_pid" 2>/dev/null
  local code=0
  wait "$recorder_pid" || code=$?
  recorder_pid=""
  if [[ $code -ne 0 ]]; then
    say "fcs-record exited $code: see $out_dir/record.log"
    return 1
  fi
  say "recorded $record ($(grep -h -E 'messages in [0-9]+ chunks' "$out_dir/record.log" | tail -n 1 | sed 's/^fcs-record: [^:]*: //'))"
}
if [[ -n $record ]]; then
  [[ -x $bin_dir/fcs-record ]] || die 1 "$bin_dir/fcs-record not found (build first, or set FCS_BIN_DIR)"
  mkdir -p "$(dirname "$record")"
  record_args=(-o "$record" -q)
  [[ -n $keystore ]] && record_args+=(--keystore "$keystore")
  [[ -n $domain ]] && record_args+=(--domain "$domain")
  [[ -n $services_config ]] && record_args+=(--services-config "$services_config")
  on_host fcs-record "$bin_dir/fcs-record" "${record_args[@]}" --run "$run" >"$out_dir/record.log" 2>&1 &
  recorder_pid=$!
  for _ in $(seq 100); do
    grep -q "fcs-record: recording" "$out_dir/record.log" && break
    kill -0 "$recorder_pid" 2>/dev/null || break
    sleep "$poll_s"
  done
  grep -q "fcs-record: recording" "$out_dir/record.log" || die 1 "fcs-record did not start: $(tail -n 3 "$out_dir/record.log")"
  say "recording the bus to $record"
fi

say "${#run_services[@]} services$([[ $standby -eq 1 ]] && echo " (with the hot-standby controller)"), $mode mode, run $run, logs and results in $out_dir"
for s in "${start_order[@]}"; do
  args=("${common_args[@]}")
  [[ $s == plant ]] && args+=(--out "$out_dir")
  [[ $s == controller_standby ]] && args+=(--standby)
  on_host "$s" "$(binary_of "$s")" "${args[@]}" --run "$run" >"$out_dir/$s.log" 2>&1 &
  pid_of[$s]=$!
  service_of[$!]=$s
  echo "$!" >"$out_dir/$s.pid"
  alive+=("$!")
  [[ $start_gap_ms -gt 0 ]] && sleep "$(awk -v ms="$start_gap_ms" 'BEGIN { print ms / 1000 }')"
done
say "started (in this order) ${start_order[*]}"

announced_ready=0
plant_exit_time=""
while [[ ${#alive[@]} -gt 0 ]]; do
  if [[ $interrupted -eq 1 ]]; then
    say "interrupted"
    stop_all
    stop_recorder
    stop_server
    exit 130
  fi
  sleep "$poll_s"
  reap_exited
  if [[ $announced_ready -eq 0 ]] && grep -q "all five services READY" "$out_dir/plant.log" 2>/dev/null; then
    say "all five services matched and READY; running"
    announced_ready=1
  fi
  if [[ $failed -eq 1 ]]; then
    stop_all
    break
  fi
  if [[ -z $plant_exit_time && -n ${exit_of[plant]:-} ]]; then plant_exit_time=$SECONDS; fi
  if [[ -n $plant_exit_time && ${#alive[@]} -gt 0 && $((SECONDS - plant_exit_time)) -ge ${exit_timeout_s%.*} ]]; then
    say "services still running ${exit_timeout_s} s after the plant exited"
    failed=1
    stop_all
  fi
done

record_failed=0
stop_recorder || record_failed=1
stop_server
summary=""
for s in "${run_services[@]}"; do summary+=" $s=${exit_of[$s]:-?}"; done
say "exit status:$summary"
if [[ $failed -eq 0 ]]; then
  grep -h "steps (.* s sim) in" "$out_dir/plant.log" | sed 's/^.* plant: /launch: /' >&2
  say "wrote $out_dir/trace.csv and $out_dir/metrics.json"
  [[ -z $tolerated_loss ]] || say "$tolerated_loss was lost during the run; $(twin_of "$tolerated_loss") carried it (hot standby)"
  [[ $record_failed -eq 0 ]] || die 1 "failed: fcs-record; see $out_dir/record.log"
  exit 0
fi

# The cause: the first service that failed on its own (not stopped by us, not exit 4 = "another
# service failed"); else one that exited 4, the plant first (its log names the cause); else whoever
# we stopped.
culprit=""
for s in "${exit_order[@]}"; do
  code=${exit_of[$s]}
  if [[ $code -ne 0 && $code -ne 4 && -z ${stopped_by_us[$s]:-} ]]; then culprit=$s; break; fi
done
if [[ -z $culprit ]]; then
  # The plant conducts the run: its account of another service's failure comes first.
  for s in plant "${exit_order[@]}"; do [[ ${exit_of[$s]:-0} -eq 4 ]] && { culprit=$s; break; }; done
fi
if [[ -z $culprit ]]; then
  for s in "${exit_order[@]}"; do [[ -n ${stopped_by_us[$s]:-} ]] && { culprit=$s; break; }; done
fi
code=${exit_of[$culprit]}
why=$(grep -E ' (error|critical): ' "$out_dir/$culprit.log" | tail -n 1 | sed 's/^.* \(error\|critical\): //')
[[ -n ${stopped_by_us[$culprit]:-} ]] && why="did not exit on its own after the run; stopped"
case $code in
  2 | 3) ;;
  *) code=1 ;;
esac
die "$code" "failed: $culprit (exit ${exit_of[$culprit]})${why:+: $why}; see $out_dir/$culprit.log"
