#!/usr/bin/env bash
# One way to fail, over every tool of tools/ (docs/USAGE.md, Errors): a bad option or value exits 2
# with one line naming the option (and, for a value, what the option expects); an unknown surface,
# fault type, preset or scenario name lists the valid names or the file meant; an option that does
# not apply is refused; an environment variable that points the wrong way is named; Fast DDS's own
# complaints come as our lines, not its coloured ones. Nothing here joins a bus (DOMAIN is only given
# where a tool insists on one).
# usage: test_tool_errors.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
bin=$FCS_BIN_DIR
tools_dir=$FCS_SOURCE_DIR/tools
scenario=$FCS_SOURCE_DIR/config/scenarios/paper-deadzone.yaml
mcap=$work/empty.mcap
: >"$mcap"

# expect CODE 'PATTERN...' -- COMMAND...: COMMAND exits CODE and its stderr matches every PATTERN
# (extended regular expressions); a C++ tool's every line is its own ("<tool>: ..."), uncoloured (Fast
# DDS's lines come through our logger), and the reason is one line.
checked=0
expect() {
  local code=$1 patterns=() rc=0 out p tool
  shift
  while [[ $1 != -- ]]; do patterns+=("$1"); shift; done
  shift
  tool=$(basename "$1")
  out=$("$@" 2>&1 >/dev/null) || rc=$?
  [[ $rc -eq $code ]] || fail "$tool ${*:2}: exit $rc, expected $code: $out"
  for p in "${patterns[@]}"; do
    grep -qE -- "$p" <<<"$out" || fail "$tool ${*:2}: no '$p' in: $out"
  done
  ! grep -q $'\e\[' <<<"$out" || fail "$tool ${*:2}: coloured output (Fast DDS's own consumer): $out"
  if [[ $1 == "$bin"/* ]]; then
    ! grep -v "^$tool: " <<<"$out" | grep -q . || fail "$tool ${*:2}: lines not its own: $out"
    [[ -n ${FASTRTPS_DEFAULT_PROFILES_FILE:-} || $(grep -c . <<<"$out") -eq 1 ]] ||
      fail "$tool ${*:2}: more than one line: $out"
  fi
  checked=$((checked + 1))
}

# ---- a bad option: exit 2, naming it, for every tool
for t in fcs-sim fcs-config fcs-campaign fcs-dictionary fcs-export fcs-refly fcs-record fcs-replay fcs-fault \
  fcs-monitor fcs-bridge; do
  expect 2 "--no-such-option" -- "$bin/$t" --no-such-option
done
# (argparse, with the arguments they require)
expect 2 "unrecognized arguments: --no-such-option" -- "$tools_dir/fcs-plot/fcs-plot" "$work/run" --out "$work/figs" --no-such-option
expect 2 "unrecognized arguments: --no-such-option" -- "$tools_dir/fcs-campaign/fcs-campaign-plot" "$work/c" --no-such-option
for t in make-results make-faults make-campaigns; do
  expect 2 "unrecognized arguments: --no-such-option" -- "$tools_dir/$t" --no-such-option
done

# ---- a bad value: exit 2, naming the option and what it expects (CLI11's 105/106/109 no more)
expect 2 "--rate" "expects --rate FLOAT" -- "$bin/fcs-replay" "$mcap" --rate -1
expect 2 "--start-s" "expects --start-s" -- "$bin/fcs-replay" "$mcap" --start-s abc
expect 2 "--domain" "expects --domain INT in \[0 - 232\]" -- "$bin/fcs-record" -o "$work/x.mcap" --domain 500
expect 2 "--batch-ms" "expects --batch-ms" -- "$bin/fcs-record" -o "$work/x.mcap" --batch-ms x
expect 2 "--topics" -- "$bin/fcs-export" "$mcap" --out "$work/export" --topics
expect 2 "--port" "expects --port INT in \[0 - 65535\]" -- "$bin/fcs-bridge" --port 70000
expect 2 "--domain" "expects --domain" -- "$bin/fcs-monitor" --domain 900
expect 2 "--runs" "expects --runs INT" -- "$bin/fcs-campaign" --campaign x.yaml --runs many --out "$work/c"
expect 2 "--timeout-s" -- "$bin/fcs-fault" inject --surface left_elevon --type stuck --timeout-s soon
expect 2 "--scenario" -- "$bin/fcs-sim" --scenario
expect 2 "--jobs" -- "$tools_dir/make-faults" --jobs many

# ---- fcs-replay joins no secured bus: --keystore is not offered, and refused with the reason
replay_help=$("$bin/fcs-replay" --help)
grep -q -- "--keystore" <<<"$replay_help" && fail "fcs-replay --help offers --keystore"
expect 2 "fcs-replay does not join a secured bus" -- "$bin/fcs-replay" "$mcap" --keystore "$work"
FCS_KEYSTORE=$work expect 2 "--keystore \(FCS_KEYSTORE\)" -- "$bin/fcs-replay" "$mcap"

# ---- unknown names: the valid ones listed
surfaces="left_elevon, right_elevon, pitch_flap, left_amt, right_amt"
expect 2 "unknown surface 'left_elevn' \(the surfaces: $surfaces\)" -- \
  "$bin/fcs-fault" inject --surface left_elevn --type stuck
expect 2 "unknown surface 'left_wing' \(the surfaces: $surfaces\)" -- "$bin/fcs-fault" clear --surface left_wing
expect 2 "unknown fault type 'melted' \(the types: stuck, hardover, float, loss_of_effectiveness, bias, rate_degradation, deadzone_growth, backlash_growth, oscillation\)" -- \
  "$bin/fcs-fault" inject --surface left_elevon --type melted
mkdir -p "$work/config/scenarios"
for d in aircraft actuators allocators controllers fdir qos; do ln -s "$FCS_SOURCE_DIR/config/$d" "$work/config/$d"; done
ln -s "$FCS_SOURCE_DIR/config/services.yaml" "$work/config/services.yaml"
sed 's/^allocator: .*/allocator: wlss/' "$scenario" >"$work/config/scenarios/bad-preset.yaml"
known=$(cd "$FCS_SOURCE_DIR/config/allocators" && printf '%s\n' * | sed 's/\.yaml$//' | sort | paste -sd, |
  sed 's/,/, /g')
expect 2 "unknown allocators preset 'wlss' .*known: $known\)" -- "$bin/fcs-sim" --scenario "$work/config/scenarios/bad-preset.yaml" --out "$work/sim"
expect 2 "unknown allocators preset 'wlss'" -- \
  "$bin/fcs-fault" inject --scenario "$work/config/scenarios/bad-preset.yaml" --surface left_elevon --type float
# A scenario's name where its file is meant: the file named.
for t in fcs-sim fcs-fault fcs-bridge; do
  args=(--scenario paper-deadzone)
  [[ $t == fcs-sim ]] && args+=(--out "$work/sim")
  [[ $t == fcs-fault ]] && args=(list "${args[@]}")
  expect 2 "paper-deadzone: cannot open file.*config/scenarios/paper-deadzone.yaml" -- "$bin/$t" "${args[@]}"
done

# ---- options that do not apply: refused, naming them
expect 2 "--factor does not apply to a stuck fault \(stuck takes --angle-deg\)" -- \
  "$bin/fcs-fault" inject --surface left_elevon --type stuck --factor 0.5
expect 2 "--direction does not apply to a float fault \(float takes no parameter\)" -- \
  "$bin/fcs-fault" inject --surface left_elevon --type float --direction upper
expect 2 "--angle-deg does not apply to a bias fault \(bias takes --bias-deg\)" -- \
  "$bin/fcs-fault" inject --surface left_elevon --type bias --bias-deg 1 --angle-deg 2

# ---- the environment: a stale FASTRTPS_DEFAULT_PROFILES_FILE named, with Fast DDS's reason as our line
cat >"$work/other_profiles.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="someone_elses"><rtps/></participant>
  </profiles>
</dds>
XML
for t in fcs-monitor fcs-record; do
  args=(--domain "$domain")
  [[ $t == fcs-record ]] && args+=(-o "$work/x.mcap")
  FASTRTPS_DEFAULT_PROFILES_FILE=$work/other_profiles.xml expect 2 \
    "no <participant> profile named 'fcs_participant' \(FASTRTPS_DEFAULT_PROFILES_FILE names this file instead of" -- \
    "$bin/$t" "${args[@]}"
done
printf '<dds><profiles>\n' >"$work/broken_profiles.xml"
FASTRTPS_DEFAULT_PROFILES_FILE=$work/broken_profiles.xml expect 2 "FASTRTPS_DEFAULT_PROFILES_FILE" -- \
  "$bin/fcs-monitor" --domain "$domain"
note "$checked refusals: each one line, exit 2, naming what is wrong"
