#!/usr/bin/env bash
# fcs-config from the command line, as deploy/launch.sh uses it: validated values one per line,
# exit 2 with the loader's message for a bad file or an unknown key. test_fcs_config_cli.sh FCS_CONFIG SOURCE_DIR
set -uo pipefail
fcs_config=$1 config=$2/config
work=$(mktemp -d "${TMPDIR:-/tmp}/fcs_config_cli_XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() {
  echo "FAIL (test_fcs_config_cli): $*" >&2
  exit 1
}

# expect RC EXPECTED-OUTPUT fcs-config-args...: the exit status and the whole output (stdout and stderr).
expect() {
  local rc=$1 expected=$2 out got
  shift 2
  out=$("$fcs_config" "$@" 2>&1)
  got=$?
  [[ $got -eq $rc ]] || fail "fcs-config $*: exit $got, expected $rc ($out)"
  [[ $out == "$expected" ]] || fail "fcs-config $*: printed '$out', expected '$expected'"
}

expect 0 $'15\n5' get services "$config/services.yaml" launch.exit_timeout_s launch.stop_timeout_s
expect 0 $'0.001\n20' get scenario "$config/scenarios/paper-none.yaml" step_s duration_s
expect 0 "$config/actuators/deadzone.yaml: ok" check actuator "$config/actuators/deadzone.yaml"

# The launcher's timings when the optional monitor section is absent, and when launch is broken.
sed -e '/^monitor:/,$d' "$config/services.yaml" >"$work/services.yaml"
ln -s "$config/qos" "$work/qos"
expect 0 $'3\n500' get services "$work/services.yaml" monitor.discovery_s monitor.refresh_period_ms
sed -i 's/^  stop_timeout_s: .*/  stop_timeout_s: soon/' "$work/services.yaml"
expect 2 "fcs-config: $work/services.yaml: key 'launch.stop_timeout_s': expected a finite number > 0, got 'soon'" \
  get services "$work/services.yaml" launch.exit_timeout_s
unknown="fcs-config: $config/services.yaml: key 'launch.stop_time' is not a key of services files"
expect 2 "$unknown (docs/CONFIG.md lists them)" get services "$config/services.yaml" launch.stop_time
expect 2 "fcs-config: $work/none.yaml: cannot open file" check scenario "$work/none.yaml"

# bridge.yaml, host inventories and campaigns are file kinds of the same schema: checked, read and
# refused the same way.
expect 0 "$config/bridge.yaml: ok" check bridge "$config/bridge.yaml"
expect 0 $'100\n0.05' get bridge "$config/bridge.yaml" dashboard.events_shown dashboard.line_gap_s
expect 0 $'controller allocator fdir\n11811' get hosts "$config/hosts/netns-three-discovery-server.yaml" \
  'hosts[1].services' discovery_server.port
expect 0 $'3\nuniform 0.9 1.35\nnormal 0 1 -3 3' get campaign "$config/campaigns/deadzone.yaml" \
  worst.runs_per_metric dispersions.actuator.slope dispersions.initial_state.alpha_deg
sed 's/^time_period_ms: .*/time_period_ms: -5/' "$config/bridge.yaml" >"$work/bridge.yaml"
expect 2 "fcs-config: $work/bridge.yaml: key 'time_period_ms': expected a finite number > 0, got '-5'" \
  check bridge "$work/bridge.yaml"
sed 's/services: \[actuator_bank\]/services: [actuator_bank, plant]/' "$config/hosts/netns-three.yaml" >"$work/hosts.yaml"
expect 2 "fcs-config: $work/hosts.yaml: key 'hosts[2].services': plant is placed on two hosts" check hosts "$work/hosts.yaml"
mkdir -p "$work/campaigns"
sed 's/runs_per_metric: 3/runs_per_metric: 0/' "$config/campaigns/deadzone.yaml" >"$work/campaigns/deadzone.yaml"
ln -s "$config/scenarios" "$work/scenarios"
expect 2 "fcs-config: $work/campaigns/deadzone.yaml: key 'worst.runs_per_metric': expected a whole number in [1, 100], got '0'" \
  check campaign "$work/campaigns/deadzone.yaml"

# A kind fcs-config does not know, and a missing key argument, are usage errors (exit 2).
"$fcs_config" get nonsense "$config/services.yaml" launch.stop_timeout_s >/dev/null 2>&1
[[ $? -eq 2 ]] || fail "an unknown KIND did not exit 2"
"$fcs_config" get services "$config/services.yaml" >/dev/null 2>&1
[[ $? -eq 2 ]] || fail "get without a KEY did not exit 2"
# The schema's Markdown names every file kind (read whole: grep -q on a pipe would cut the writer short).
markdown=$("$fcs_config" schema) || fail "fcs-config schema exited $?"
for location in services.yaml 'scenarios/*.yaml' 'aircraft/*.yaml' 'actuators/*.yaml' 'allocators/*.yaml' \
  'controllers/*.yaml' 'fdir/*.yaml' bridge.yaml 'hosts/*.yaml' 'campaigns/*.yaml'; do
  grep -qxF "## config/$location" <<<"$markdown" || fail "fcs-config schema has no section config/$location"
done
echo "test_fcs_config_cli: get, check and schema answer as documented, for every file kind"
