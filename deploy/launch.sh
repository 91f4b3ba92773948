#!/usr/bin/env bash
# deploy/launch.sh: one scenario across the five FCS service processes (SPEC §2, §8).
#   launch.sh --scenario FILE [--mode lockstep|realtime] [--domain N] [--out DIR]
#             [--record FILE.mcap | --await-recorder] [--services-config FILE] [--order ORDER]
#             [--start-gap-ms MS] [--standby-controller] [--run ID] [--hosts FILE] [--secure KEYSTORE]
#             [--no-restart]
# Starts fcs-plant, fcs-guidance, fcs-controller, fcs-allocator and fcs-actuator-bank, and fcs-fdir
# when the scenario names an fdir preset (any order works: the plant starts step 0 only once all are
# READY), waits for the run, and stops
# everything (SIGTERM, then SIGKILL after launch.stop_timeout_s) on completion, on a failure, or on
# SIGINT (Ctrl-C) or SIGTERM to the launcher. DIR gets every service's log (<service>.log) plus
# trace.csv and metrics.json, and <service>.pid while the service runs. --record starts fcs-record
# first (log: DIR/record.log) with the run's scenario, mode, services config and run id, so that the
# recording starts with the run manifest (docs/RECORDING.md), makes every service wait for it
# (--await-recorder) so the recording holds the run from step 0, and closes the recording (SIGINT)
# once the services have stopped.
# --await-recorder makes them wait for an fcs-record started by someone else.
# Supervision (realtime): a service other than the plant that dies during the run is restarted, up to
# launch.restart_limit times per service, the first time launch.restart_backoff_ms after its death
# and each further time twice as long after; it rejoins the loop at the current step, as under
# systemd, and the summary says when it was lost, restarted and rejoined. --no-restart turns that off:
# a lost service then stops the run. In lockstep a lost service always stops the run.
# --standby-controller (realtime only) also starts a hot-standby fcs-controller (--standby, log
# DIR/controller_standby.log) right after the controller: the run survives losing either one of the
# two (exit 0), not both; the two controllers are not restarted.
# --hosts FILE spreads the run over the hosts of an inventory (docs/DEPLOY.md, `fcs-config hosts`):
# each service runs through its host's command prefix (`ip netns exec NS`, `ssh HOST`) with
# --interface set to the host's address and either --peers (every host's address) or
# --discovery-server (the inventory's server, which the launcher starts with deploy/discovery-server.sh
# and stops with SIGINT). fcs-record runs on the inventory's recorder host. Logs still come to DIR.
# --secure KEYSTORE runs the loop with DDS-Security (docs/SECURITY.md): every service, and fcs-record
# with --record, takes --keystore KEYSTORE and acts as its own enclave (fcs-record as recorder).
# Not with a discovery server (Fast DDS 2.9 has no secure one): use static peers.
# Every run has an identity (--run ID, else FCS_RUN, else one made from host, time and pid -- under
# --secure "secure-", time and pid; written to DIR/run_id): its services and recorder publish in the DDS
# partition fcs.run.ID, so that a second loop on the same domain cannot disturb this one (and refuses
# to start: exit 2).
# Exit status: 0 when every service exited 0; 2 for a missing or malformed scenario, config or
# option; 3 when the run stalled; 1 for any other failure; 130 after SIGINT, 143 after SIGTERM.
# A failure names the service that caused it: services that stop because another one failed exit 4
# and are not blamed, and a frozen service (stopped by a signal) that stalls the run is blamed itself.
# Binaries come from build/bin of this repository, or FCS_BIN_DIR; launch.* of the services config
# comes from `fcs-config get services` (docs/CONFIG.md).
set -uo pipefail

# A script that starts `launch.sh &` hands it SIGINT and SIGQUIT ignored (bash does so for background
# commands without job control), and bash cannot trap a signal that was ignored when it started:
# run again with both at their defaults, so that SIGINT stops the run.
sig_ignored=$(awk '/^SigIgn:/ { print $2 }' /proc/$$/status 2>/dev/null)
if [[ -z ${FCS_LAUNCH_SIGNALS_RESET:-} && -n $sig_ignored ]] && ((16#$sig_ignored & 6)); then
  FCS_LAUNCH_SIGNALS_RESET=1 exec env --default-signal=INT,QUIT "$BASH" "${BASH_SOURCE[0]}" "$@"
fi
unset FCS_LAUNCH_SIGNALS_RESET

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin_dir=${FCS_BIN_DIR:-$repo/build/bin}
services=(plant guidance controller allocator actuator_bank)  # and fdir when the scenario names one (below)

usage() {
  header_usage
  cat <<EOF
ORDER is a comma-separated list of the run's services (the five, and fdir when the scenario names an
fdir preset), or 'reverse' or 'random'
(default: actuator_bank,allocator,controller,guidance,plant). MS delays each start.
EOF
}

# shellcheck source=script-lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/script-lib.sh"

# What an option takes, for the message that says it is missing.
expects() {
  case $1 in
    --scenario) echo "a scenario file, e.g. config/scenarios/paper-deadzone.yaml" ;;
    --mode) echo "lockstep or realtime" ;;
    --domain) echo "a DDS domain id, 0-232" ;;
    --out | --secure) echo "a directory" ;;
    --record) echo "a FILE.mcap" ;;
    --services-config | --hosts) echo "a YAML file" ;;
    --order) echo "reverse, random or a comma-separated list of the run's services" ;;
    --start-gap-ms) echo "a whole number of milliseconds" ;;
    --run) echo "1 to 64 characters of A-Z a-z 0-9 . _ -" ;;
  esac
}

scenario="" mode="lockstep" domain="" out_dir="" services_config="" order="" start_gap_ms=0 record=""
await_recorder=0 standby=0 run=${FCS_RUN:-} hosts_file="" keystore="" supervise=1
while [[ $# -gt 0 ]]; do
  case $1 in
    --scenario | --mode | --domain | --out | --record | --services-config | --order | --start-gap-ms | --run | \
      --hosts | --secure)
      [[ $# -ge 2 && -n $2 && $2 != --* ]] || die 2 "$1: expects a value: $(expects "$1") (launch.sh --help lists the options)"
      ;;&
    --scenario) scenario=$2; shift 2 ;;
    --mode) mode=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --out) out_dir=$2; shift 2 ;;
    --record) record=$2; shift 2 ;;
    --await-recorder) await_recorder=1; shift ;;
    --standby-controller) standby=1; shift ;;
    --services-config) services_config=$2; shift 2 ;;
    --order) order=$2; shift 2 ;;
    --start-gap-ms) start_gap_ms=$2; shift 2 ;;
    --run) run=$2; shift 2 ;;
    --hosts) hosts_file=$2; shift 2 ;;
    --secure) keystore=$2; shift 2 ;;
    --no-restart) supervise=0; shift ;;
    -h | --help) usage; exit 0 ;;
    *) die 2 "unknown argument '$1' (launch.sh --help lists the options)" ;;
  esac
done

[[ -n $scenario ]] || die 2 "--scenario FILE is required"
if [[ ! -f $scenario ]]; then
  # A scenario's name instead of its file: say where the file is.
  hint=""
  for candidate in "$repo/config/scenarios/$scenario.yaml" "$repo/config/scenarios/$scenario"; do
    [[ $scenario != */* && -f $candidate ]] && hint=" (a file is expected; the scenario of that name is ${candidate#"$PWD"/})" && break
  done
  die 2 "--scenario $scenario: cannot open file$hint"
fi
[[ $mode == lockstep || $mode == realtime ]] || die 2 "--mode: expected lockstep or realtime, got '$mode'"
[[ -z $domain || $domain =~ ^[0-9]+$ ]] || die 2 "--domain: expected a whole number, got '$domain'"
[[ $start_gap_ms =~ ^[0-9]+$ ]] || die 2 "--start-gap-ms: expected a whole number, got '$start_gap_ms'"
[[ -z $record || $record == *.mcap ]] || die 2 "--record: expected a FILE.mcap, got '$record'"

if [[ -z $run && -n $keystore ]]; then
  # The run id is in every participant's clear announcement: under security it names no host.
  run=secure-$(date +%Y%m%dT%H%M%S)-$$
elif [[ -z $run ]]; then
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
declare -A prefix_of=() net_args_of=()
server_prefix="" server_address="" recorder_host=""
declare -A host_prefix=() host_address=()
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
  # A prefix into a network namespace that is not there (the namespaces of config/hosts/netns-*.yaml
  # come from deploy/netns.sh up N).
  namespaces=$(ip netns list 2>/dev/null | awk '{ print $1 }')
  for h in "${!host_prefix[@]}"; do
    # shellcheck disable=SC2086  # the prefix is words by design
    set -- ${host_prefix[$h]}
    if [[ $# -ge 4 && $1 == ip && $2 == netns && $3 == exec ]] && ! grep -qx -- "$4" <<<"$namespaces"; then
      die 2 "$hosts_file: host $h runs through '${host_prefix[$h]}', but there is no network namespace $4 (create the inventory's namespaces first, e.g. deploy/netns.sh up 3)"
    fi
  done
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
# Only in a subshell (`&` or `$(...)`): it execs, so that the subshell's pid is the program's.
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
launch_keys=(launch.exit_timeout_s launch.stop_timeout_s launch.discovery_server_start_timeout_s
  launch.restart_limit launch.restart_backoff_ms launch.waiting_report_period_s match_timeout_s)
if ! timings=$("$bin_dir/fcs-config" get services "$services_config" "${launch_keys[@]}" 2>&1); then
  echo "$timings" >&2
  exit 2
fi
{
  read -r exit_timeout_s
  read -r stop_timeout_s
  read -r server_start_timeout_s
  read -r restart_limit
  read -r restart_backoff_ms
  read -r waiting_report_period_s
  read -r match_timeout_s
} <<<"$timings"

# The start order, checked before anything is created.
case $order in
  "") start_order=(actuator_bank allocator controller guidance plant) ;;
  reverse) start_order=(plant guidance controller allocator actuator_bank) ;;
esac
# fcs-fdir starts first, or last in reverse.
if [[ ${#services[@]} -gt 5 && (-z $order || $order == reverse) ]]; then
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
[[ $mode == realtime ]] || supervise=0
[[ $restart_limit -gt 0 ]] || supervise=0

if [[ -z $out_dir ]]; then
  out_dir=$repo/out/$(basename "$scenario" .yaml)-$mode
fi
mkdir -p "$out_dir" || die 1 "cannot create $out_dir"
echo "$run" >"$out_dir/run_id"
rm -f "$out_dir"/{trace.csv,metrics.json} "$out_dir"/{plant,guidance,controller,controller_standby,allocator,actuator_bank,fdir}.{log,pid}

# Each process runs under a small bash of its own (spawn) that waits for it and records its exit;
# the launcher's state (exit statuses, pids) lives here, removed at the end.
state=$(mktemp -d "${TMPDIR:-/tmp}/fcs-launch.XXXXXX") || die 1 "cannot create a state directory"

declare -A pid_of=() wrapper_of=() exit_of=() stopped_by_us=() log_offset=() restarts_of=() restart_due=() lost_at=()
declare -A restarted_at=() rejoined_at=() frozen=() exit_of_lost=()
supervision_log=()  # one line per loss and restart, for the summary
alive=()            # the services running now
exit_order=()
failed=0
interrupted=""
run_start=""  # wall clock (s) of step 0: when the plant reported every service READY

# spawn KEY LOG COMMAND...: COMMAND in the background, its output appended to LOG, under a bash that
# waits for it and writes "STATUS WALL_TIME" to $state/KEY.rc. bash reports a child killed by a signal
# ("line N: PID Killed ...") on its own stderr: that bash's stderr is /dev/null, so the launcher's
# output is its own lines. Sets spawned_pid (COMMAND's pid: signals go there).
spawn() {
  local key=$1 log=$2
  shift 2
  rm -f "$state/$key.rc" "$state/$key.pid"
  (
    # Ctrl-C reaches the whole process group: this bash stays to record the exit (a caught signal
    # only interrupts its wait; COMMAND gets the default dispositions back).
    trap : INT TERM QUIT HUP
    "$@" >>"$log" 2>&1 &
    local pid=$! code
    echo "$pid" >"$state/$key.pid"
    while :; do
      wait "$pid"
      code=$?
      kill -0 "$pid" 2>/dev/null || break
    done
    echo "$code $EPOCHREALTIME" >"$state/$key.rc.part"
    mv "$state/$key.rc.part" "$state/$key.rc"
  ) 2>/dev/null &
  wrapper_of[$key]=$!
  until [[ -s $state/$key.pid ]]; do
    kill -0 "${wrapper_of[$key]}" 2>/dev/null || [[ -s $state/$key.pid ]] || die 1 "cannot start $key"
    sleep 0.01
  done
  spawned_pid=$(<"$state/$key.pid")
}
# ended KEY: true when the process of KEY has exited; sets ended_code and ended_time.
ended() {
  [[ -e $state/$1.rc ]] || return 1
  read -r ended_code ended_time <"$state/$1.rc"
  wait "${wrapper_of[$1]}" 2>/dev/null
  return 0
}

# Seconds of the run at wall time T (since step 0), as text.
run_time() {
  if [[ -z $run_start ]]; then echo "before step 0"; else awk -v t="$1" -v s="$run_start" 'BEGIN { printf "%.2f s", t - s }'; fi
}
# What an exit status says.
describe_exit() {
  local code=$1
  if [[ $code -gt 128 && $code -lt 160 ]]; then
    echo "exit $code: $(kill -l $((code - 128)) 2>/dev/null | sed 's/^/SIG/')"
  else
    echo "exit $code"
  fi
}
# The last error a service logged (of its latest instance).
last_error() {
  tail -c +"$((${log_offset[$1]:-0} + 1))" "$out_dir/$1.log" 2>/dev/null | grep -E ' (error|critical): ' |
    tail -n 1 | sed 's/^.* \(error\|critical\): //'
}

# start_service NAME: one instance of a service (a restart appends to its log).
start_service() {
  local s=$1 args=("${common_args[@]}")
  [[ $s == plant ]] && args+=(--out "$out_dir")
  [[ $s == controller_standby ]] && args+=(--standby)
  log_offset[$s]=$(stat -c %s "$out_dir/$s.log" 2>/dev/null || echo 0)
  spawn "$s" "$out_dir/$s.log" on_host "$s" "$(binary_of "$s")" "${args[@]}" --run "$run"
  pid_of[$s]=$spawned_pid
  echo "$spawned_pid" >"$out_dir/$s.pid"
  alive+=("$s")
}

# Whether the run is still on: the plant runs and has not reported the end of the run.
run_on() {
  [[ -n ${pid_of[plant]:-} && -n $run_start ]] || return 1
  ! grep -q " s sim) in " "$out_dir/plant.log" 2>/dev/null
}

# A service that died: restarted (supervision), tolerated (hot standby), or a failure.
on_exit() {
  local s=$1 code=$2 at=$3 why n backoff_s
  if [[ $code -eq 0 ]]; then
    say "$s exited 0"
    return
  fi
  if [[ -n ${stopped_by_us[$s]:-} ]]; then
    say "$s exited $code (stopped by the launcher)"
    return
  fi
  if [[ $standby -eq 1 && ($s == controller || $s == controller_standby) ]] && twin_alive "$s"; then
    # Hot standby: one controller lost, the other carries fcs/virtual_command on.
    say "$s exited $code; $(twin_of "$s") carries on (hot standby)"
    tolerated_loss=$s
    return
  fi
  why=$(last_error "$s")
  n=${restarts_of[$s]:-0}
  if [[ -n ${restarted_at[$s]:-} && -z ${rejoined_at[$s]:-} ]]; then
    supervision_log+=("$s: lost at $(run_time "${lost_at[$s]}") ($(describe_exit "${exit_of_lost[$s]}")), restarted at $(run_time "${restarted_at[$s]}") (restart ${restarts_of[$s]} of $restart_limit), lost again at $(run_time "$at") ($(describe_exit "$code")) before rejoining")
    rejoined_at[$s]=never
  fi
  if [[ $supervise -eq 1 && $s != plant && ($standby -eq 0 || ($s != controller && $s != controller_standby)) &&
    $code -ne 2 && -z $interrupted ]] && run_on; then
    lost_at[$s]=$at
    exit_of_lost[$s]=$code
    if [[ $n -ge $restart_limit ]]; then
      say "$s lost at $(run_time "$at") ($(describe_exit "$code")${why:+: $why}); restart limit reached ($restart_limit, launch.restart_limit): the run goes on without it"
      supervision_log+=("$s: lost at $(run_time "$at") ($(describe_exit "$code")), not restarted again (limit $restart_limit)")
      return
    fi
    backoff_s=$(awk -v ms="$restart_backoff_ms" -v n="$n" 'BEGIN { printf "%.3f", ms / 1000 * 2 ^ n }')
    restart_due[$s]=$(awk -v t="$at" -v b="$backoff_s" 'BEGIN { printf "%.6f", t + b }')
    say "$s lost at $(run_time "$at") ($(describe_exit "$code")${why:+: $why}); restarting it in $backoff_s s (restart $((n + 1)) of $restart_limit)"
    return
  fi
  say "$s exited $code${why:+: $why}"
  failed=1
}

# Records every service that has exited since the last call, in the order they exited.
reap_exited() {
  local s keep=() ended_list=() line code at
  for s in "${alive[@]+"${alive[@]}"}"; do
    if ended "$s"; then
      ended_list+=("$ended_time $s $ended_code")
    else
      keep+=("$s")
    fi
  done
  alive=("${keep[@]+"${keep[@]}"}")
  [[ ${#ended_list[@]} -gt 0 ]] || return 0
  while read -r at s code; do
    exit_of[$s]=$code
    exit_order+=("$s")
    unset "pid_of[$s]"
    rm -f "$out_dir/$s.pid"
    on_exit "$s" "$code" "$at"
  done < <(printf '%s\n' "${ended_list[@]}" | sort -n)
}

# Restarts whose back-off is over; notes restarted services that rejoined the loop.
supervise_restarts() {
  local s now n line stamp t
  now=$EPOCHREALTIME
  for s in "${!restart_due[@]}"; do
    awk -v now="$now" -v due="${restart_due[$s]}" 'BEGIN { exit !(now >= due) }' || continue
    unset "restart_due[$s]"
    if ! run_on; then
      supervision_log+=("$s: lost at $(run_time "${lost_at[$s]}"), not restarted: the run ended first")
      continue
    fi
    n=$((${restarts_of[$s]:-0} + 1))
    restarts_of[$s]=$n
    printf '%s launch: ---- %s restarted (restart %d of %d) ----\n' "$(date '+%Y-%m-%d %H:%M:%S.%3N')" "$s" "$n" \
      "$restart_limit" >>"$out_dir/$s.log"
    start_service "$s"
    restarted_at[$s]=$EPOCHREALTIME
    unset "rejoined_at[$s]"
    say "$s restarted at $(run_time "${restarted_at[$s]}") (restart $n of $restart_limit, pid ${pid_of[$s]})"
  done
  for s in "${!restarted_at[@]}"; do
    [[ -z ${rejoined_at[$s]:-} && -n ${pid_of[$s]:-} ]] || continue
    line=$(tail -c +"$((${log_offset[$s]} + 1))" "$out_dir/$s.log" | grep -m 1 "joining the loop") || continue
    stamp=$(awk '{ print $1 " " $2 }' <<<"$line")
    t=$(date -d "$stamp" +%s.%N 2>/dev/null) || t=$EPOCHREALTIME
    rejoined_at[$s]=$t
    say "$s rejoined the loop at $(run_time "$t")"
    supervision_log+=("$s: lost at $(run_time "${lost_at[$s]}") ($(describe_exit "${exit_of_lost[$s]}")), restarted at $(run_time "${restarted_at[$s]}") (restart ${restarts_of[$s]} of $restart_limit), rejoined at $(run_time "$t")")
  done
}
# A restart not followed by a rejoin before the end, for the summary.
unfinished_restarts() {
  local s
  for s in "${!restarted_at[@]}"; do
    [[ -z ${rejoined_at[$s]:-} ]] || continue
    supervision_log+=("$s: lost at $(run_time "${lost_at[$s]}") ($(describe_exit "${exit_of_lost[$s]}")), restarted at $(run_time "${restarted_at[$s]}") (restart ${restarts_of[$s]} of $restart_limit), did not rejoin before the end")
    rejoined_at[$s]=never
  done
}

# Hot standby: the other controller instance, and whether it is still running.
twin_of() { if [[ $1 == controller ]]; then echo controller_standby; else echo controller; fi; }
twin_alive() { [[ -n ${pid_of[$(twin_of "$1")]:-} ]]; }
tolerated_loss=""

readonly poll_s=0.1  # how often the launcher looks at its children and the plant's log

# The services stopped by a signal (SIGSTOP, a debugger): frozen, not answering.
note_frozen() {
  local s st
  for s in "${alive[@]+"${alive[@]}"}"; do
    st=$(awk '{ print $3 }' "/proc/${pid_of[$s]}/stat" 2>/dev/null)
    [[ $st == T || $st == t ]] && frozen[$s]=1
  done
}

# SIGTERM to every service still running (SIGCONT too: a frozen one must run to stop), SIGKILL to
# those left after stop_timeout_s.
stop_all() {
  [[ ${#alive[@]} -gt 0 ]] || return 0
  local s pids=()
  for s in "${alive[@]}"; do
    pids+=("${pid_of[$s]}")
    stopped_by_us[$s]=1
  done
  say "stopping ${alive[*]} (SIGTERM)"
  kill -TERM "${pids[@]}" 2>/dev/null
  kill -CONT "${pids[@]}" 2>/dev/null
  local deadline=$((SECONDS + ${stop_timeout_s%.*}))
  reap_exited
  while [[ ${#alive[@]} -gt 0 && $SECONDS -lt $deadline ]]; do
    sleep "$poll_s"
    reap_exited
  done
  if [[ ${#alive[@]} -gt 0 ]]; then
    pids=()
    for s in "${alive[@]}"; do pids+=("${pid_of[$s]}"); done
    say "${alive[*]} still running after ${stop_timeout_s} s: SIGKILL"
    kill -KILL "${pids[@]}" 2>/dev/null
    while [[ ${#alive[@]} -gt 0 ]]; do
      sleep "$poll_s"
      reap_exited
    done
  fi
}

server_pid=""
# The discovery server stops on SIGINT only (fast-discovery-server of fastdds-tools).
stop_server() {
  [[ -n $server_pid ]] || return 0
  kill -INT "$server_pid" 2>/dev/null
  until ended discovery_server; do sleep "$poll_s"; done
  server_pid=""
  rm -f "$out_dir/discovery_server.pid"
}

recorder_pid=""
# Closes the recording: SIGINT writes the summary and footer.
stop_recorder() {
  [[ -n $recorder_pid ]] || return 0
  kill -INT "$recorder_pid" 2>/dev/null
  until ended fcs-record; do sleep "$poll_s"; done
  recorder_pid=""
  if [[ $ended_code -ne 0 ]]; then
    say "fcs-record exited $ended_code: see $out_dir/record.log"
    return 1
  fi
  say "recorded $record ($(grep -h -E 'messages in [0-9]+ chunks' "$out_dir/record.log" | tail -n 1 | sed 's/^fcs-record: [^:]*: //'))"
}

# Whatever still runs goes with us; the state directory and the pid files too.
# shellcheck disable=SC2317 # run by the EXIT trap
cleanup() {
  trap '' INT TERM
  stop_all
  stop_recorder
  stop_server
  rm -f "$out_dir"/{plant,guidance,controller,controller_standby,allocator,actuator_bank,fdir,discovery_server}.pid
  rm -rf "$state"
}
trap cleanup EXIT
# shellcheck disable=SC2317 # run by the INT and TERM traps
on_signal() { [[ -n $interrupted ]] || interrupted=$1; }
trap 'on_signal INT' INT
trap 'on_signal TERM' TERM

if [[ -n $server_address ]]; then
  # shellcheck disable=SC2086
  spawn discovery_server "$out_dir/discovery_server.log" env FCS_RUNTIME_DIR="$out_dir" $server_prefix \
    "$repo/deploy/discovery-server.sh" "${server_address%:*}" "${server_address##*:}" 0
  server_pid=$spawned_pid
  echo "$server_pid" >"$out_dir/discovery_server.pid"
  server_deadline=$(awk -v s="$server_start_timeout_s" -v now="$EPOCHREALTIME" 'BEGIN { printf "%.3f", now + s }')
  while awk -v d="$server_deadline" -v now="$EPOCHREALTIME" 'BEGIN { exit !(now < d) }'; do
    grep -q "Server is running" "$out_dir/discovery_server.log" && break
    [[ -e $state/discovery_server.rc ]] && break
    sleep "$poll_s"
  done
  grep -q "Server is running" "$out_dir/discovery_server.log" ||
    die 1 "the discovery server did not start on $server_address: $(tail -n 3 "$out_dir/discovery_server.log")"
  say "discovery server 0 at $server_address"
fi

if [[ -n $record ]]; then
  [[ -x $bin_dir/fcs-record ]] || die 1 "$bin_dir/fcs-record not found (build first, or set FCS_BIN_DIR)"
  mkdir -p "$(dirname "$record")"
  # The run's scenario, mode and services config: the recording starts with its manifest.
  record_args=(-o "$record" -q --scenario "$scenario" --mode "$mode")
  [[ -n $keystore ]] && record_args+=(--keystore "$keystore")
  [[ -n $domain ]] && record_args+=(--domain "$domain")
  [[ -n $services_config ]] && record_args+=(--services-config "$services_config")
  : >"$out_dir/record.log"
  spawn fcs-record "$out_dir/record.log" on_host fcs-record "$bin_dir/fcs-record" "${record_args[@]}" --run "$run"
  recorder_pid=$spawned_pid
  for _ in $(seq 100); do
    grep -q "fcs-record: recording" "$out_dir/record.log" && break
    [[ -e $state/fcs-record.rc ]] && break
    sleep "$poll_s"
  done
  grep -q "fcs-record: recording" "$out_dir/record.log" || die 1 "fcs-record did not start: $(tail -n 3 "$out_dir/record.log")"
  say "recording the bus to $record"
fi

say "${#run_services[@]} services$([[ $standby -eq 1 ]] && echo " (with the hot-standby controller)"), $mode mode, run $run, logs and results in $out_dir"
if [[ $mode == realtime ]]; then
  if [[ $supervise -eq 1 ]]; then
    say "supervision: a service other than the plant that dies is restarted (at most $restart_limit times each, after $restart_backoff_ms ms, doubling); --no-restart turns it off"
  else
    say "supervision off: a service that dies stops the run"
  fi
fi
if [[ $await_recorder -eq 1 && -z $record ]]; then
  say "--await-recorder: the services report READY only once an fcs-record of run $run reads their topics; start it now (fcs-record -o FILE.mcap${domain:+ --domain $domain} --run $run), or they give up after match_timeout_s ($match_timeout_s s)"
fi
for s in "${start_order[@]}"; do
  : >"$out_dir/$s.log"
  start_service "$s"
  [[ $start_gap_ms -gt 0 ]] && sleep "$(awk -v ms="$start_gap_ms" 'BEGIN { print ms / 1000 }')"
done
say "started (in this order) ${start_order[*]}"

started_at=$SECONDS
next_waiting_report=$(awk -v p="$waiting_report_period_s" 'BEGIN { printf "%d", p }')
plant_exit_time=""
while [[ ${#alive[@]} -gt 0 || ${#restart_due[@]} -gt 0 ]]; do
  if [[ -n $interrupted ]]; then
    say "interrupted (SIG$interrupted)"
    stop_all
    stop_recorder
    stop_server
    [[ $interrupted == INT ]] && exit 130
    exit 143
  fi
  sleep "$poll_s"
  reap_exited
  if [[ -z $run_start ]]; then
    ready=$(grep -m 1 "all five services READY" "$out_dir/plant.log" 2>/dev/null)
    if [[ -n $ready ]]; then
      run_start=$(date -d "$(awk '{ print $1 " " $2 }' <<<"$ready")" +%s.%N 2>/dev/null) || run_start=$EPOCHREALTIME
      say "all ${#run_services[@]} services matched and READY (${run_services[*]}); running"
    elif [[ $((SECONDS - started_at)) -ge $next_waiting_report && ${#alive[@]} -gt 0 ]]; then
      waiting="not every service READY after $((SECONDS - started_at)) s (they give up after match_timeout_s, $match_timeout_s s)"
      [[ $await_recorder -eq 1 && -z $record ]] && waiting+="; with --await-recorder they wait for an fcs-record of run $run"
      say "$waiting"
      next_waiting_report=$((next_waiting_report + ${waiting_report_period_s%.*}))
    fi
  fi
  [[ $supervise -eq 1 ]] && supervise_restarts
  if [[ $failed -eq 1 ]]; then
    note_frozen
    stop_all
    break
  fi
  if [[ -z $plant_exit_time && -n ${exit_of[plant]:-} ]]; then
    plant_exit_time=$SECONDS
    # The plant conducts the run: once it has exited, nothing is restarted.
    for s in "${!restart_due[@]}"; do
      supervision_log+=("$s: lost at $(run_time "${lost_at[$s]}"), not restarted: the run ended first")
      unset "restart_due[$s]"
    done
    # A plant that failed (not on completion) leaves nothing to wait for.
    if [[ ${exit_of[plant]} -ne 0 ]]; then
      note_frozen
      failed=1
      stop_all
      break
    fi
  fi
  if [[ -n $plant_exit_time && ${#alive[@]} -gt 0 && $((SECONDS - plant_exit_time)) -ge ${exit_timeout_s%.*} ]]; then
    say "services still running ${exit_timeout_s} s after the plant exited"
    failed=1
    note_frozen
    stop_all
  fi
done

record_failed=0
stop_recorder || record_failed=1
stop_server
unfinished_restarts
summary=""
for s in "${run_services[@]}"; do summary+=" $s=${exit_of[$s]:-?}"; done
say "exit status:$summary"
if [[ ${#supervision_log[@]} -gt 0 ]]; then
  say "supervision (times since step 0):"
  for line in "${supervision_log[@]}"; do say "  $line"; done
fi
if [[ $failed -eq 0 ]]; then
  grep -h "steps (.* s sim) in" "$out_dir/plant.log" | sed 's/^.* plant: /launch: /' >&2
  say "wrote $out_dir/trace.csv and $out_dir/metrics.json"
  [[ -z $tolerated_loss ]] || say "$tolerated_loss was lost during the run; $(twin_of "$tolerated_loss") carried it (hot standby)"
  [[ $record_failed -eq 0 ]] || die 1 "failed: fcs-record; see $out_dir/record.log"
  exit 0
fi

# The cause: the first service that failed on its own (not stopped by us, not exit 4 = "another
# service failed"); else a service that was frozen (it stalled the run; the plant's exit 3 or 4 tells
# how); else the service the plant's exit 4 names; else one that exited 4, the plant first (its log
# names the cause); else whoever we stopped.
culprit="" why=""
for s in "${exit_order[@]}"; do
  code=${exit_of[$s]}
  if [[ $code -ne 0 && $code -ne 4 && -z ${stopped_by_us[$s]:-} && $s != plant ]] ||
    [[ $s == plant && $code -ne 0 && $code -ne 3 && $code -ne 4 && -z ${stopped_by_us[$s]:-} ]]; then
    culprit=$s
    break
  fi
done
plant_why=$(last_error plant)
if [[ -z $culprit ]]; then
  for s in "${run_services[@]}"; do
    if [[ -n ${frozen[$s]:-} ]]; then
      culprit=$s
      why="frozen (stopped by a signal) while the run waited for it${plant_why:+; plant (exit ${exit_of[plant]:-?}): $plant_why}"
      break
    fi
  done
fi
if [[ -z $culprit && ${exit_of[plant]:-0} -eq 4 ]]; then
  # "controller went silent ...", "allocator is FAILED ...": the service the plant names.
  named=$(sed -n 's/^\(plant: \)\{0,1\}\([a-z_]*\) \(went silent\|is FAILED\|is STOPPED\).*/\2/p' <<<"$plant_why")
  for s in "${run_services[@]}"; do
    [[ $s == "$named" ]] && culprit=$s && why="plant (exit 4): $plant_why" && break
  done
fi
if [[ -z $culprit ]]; then
  # The plant conducts the run: its account of another service's failure comes first.
  for s in plant "${exit_order[@]}"; do [[ ${exit_of[$s]:-0} -eq 3 || ${exit_of[$s]:-0} -eq 4 ]] && { culprit=$s; break; }; done
fi
if [[ -z $culprit ]]; then
  for s in "${exit_order[@]}"; do [[ -n ${stopped_by_us[$s]:-} ]] && { culprit=$s; break; }; done
fi
[[ -n $culprit ]] || culprit=plant
code=${exit_of[$culprit]:-1}
how=$(describe_exit "${exit_of[$culprit]:-?}")
[[ -n ${frozen[$culprit]:-} ]] && how="frozen, then stopped by the launcher"
[[ -n $why ]] || why=$(last_error "$culprit")
[[ -n $why || -z ${stopped_by_us[$culprit]:-} ]] || why="did not exit on its own after the run; stopped"
# A stalled run is a stall whoever is blamed.
[[ ${exit_of[plant]:-} == 3 ]] && code=3
case $code in
  2 | 3) ;;
  *) code=1 ;;
esac
die "$code" "failed: $culprit ($how)${why:+: $why}; see $out_dir/$culprit.log"
