#!/usr/bin/env bash
# The command line reports a broken config file as the loaders word it (tests/unit/test_config_errors.cpp
# holds the whole table): fcs-sim and a service's --check exit 2 with the file, the key and what was
# expected, and a QoS profile file Fast DDS cannot parse is named too.
source "$(dirname "$0")/lib.sh"

expect_exit_2() {  # what expected-message command...
  local what=$1 expected=$2 out rc
  shift 2
  out=$("$@" 2>&1)
  rc=$?
  [[ $rc -eq 2 ]] || fail "$what: exit $rc, expected 2 ($out)"
  grep -qxF -- "$expected" <<<"$out" || fail "$what: no line '$expected' in: $out"
  note "$what: exit 2, '$expected'"
}

# A key written twice in a scenario.
scenario=$(short_scenario paper-none 1)
sed -i 's/^step_s: .*/&\nstep_s: 0.002/' "$scenario"
expect_exit_2 "fcs-sim, duplicate key" "fcs-sim: $scenario: key 'step_s' appears twice" \
  "$FCS_BIN_DIR/fcs-sim" --scenario "$scenario" --out "$work/sim"
[[ ! -e $work/sim/trace.csv ]] || fail "fcs-sim wrote a trace for a broken scenario"

# A fault that starts after the run ends.
fault=$work/config/scenarios/late-fault.yaml
sed -e 's/^duration_s: .*/duration_s: 1/' \
  "$FCS_SOURCE_DIR/config/scenarios/fault-stuck-left-elevon.yaml" >"$fault"
expect_exit_2 "fcs-sim, fault after the run" \
  "fcs-sim: $fault: key 'faults[0].at_s': expected a time within the run [0, duration_s), got '8.0'" \
  "$FCS_BIN_DIR/fcs-sim" --scenario "$fault" --out "$work/sim"

# A QoS profile file that is not XML: the services config is fine, Fast DDS refuses the file.
good=$(short_scenario paper-deadzone 1)
rm "$work/config/qos"
mkdir -p "$work/config/qos"
echo "not xml" >"$work/config/qos/fcs_profiles.xml"
expect_exit_2 "fcs-plant --check, QoS file not XML" \
  "fcs-plant: $work/config/qos/fcs_profiles.xml: Fast DDS could not load the QoS profiles (its log says why)" \
  env -u FASTRTPS_DEFAULT_PROFILES_FILE "$FCS_BIN_DIR/fcs-plant" --scenario "$good" --check
