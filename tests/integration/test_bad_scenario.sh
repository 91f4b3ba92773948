#!/usr/bin/env bash
# A missing or malformed scenario makes each service and the launcher exit 2 with the reason; so does a
# bad fdir watch table (a field its topic's IDL type does not have), naming the file and key.
source "$(dirname "$0")/lib.sh"

missing=$work/no-such-scenario.yaml
malformed=$(short_scenario paper-deadzone 1)
sed -i 's/^step_s: .*/step_s: fast/' "$malformed"
unknown_key=$work/config/scenarios/unknown-key.yaml
sed 's/^duration_s:/duraton_s:/' "$FCS_SOURCE_DIR/config/scenarios/paper-none.yaml" >"$unknown_key"

expect_2() {  # what scenario reason-fragment command...
  local what=$1 scenario=$2 reason=$3
  shift 3
  local out rc
  out=$("$@" --scenario "$scenario" 2>&1)
  rc=$?
  [[ $rc -eq 2 ]] || fail "$what on $(basename "$scenario"): exit $rc, expected 2 ($out)"
  grep -qF -- "$reason" <<<"$out" || fail "$what on $(basename "$scenario"): no reason '$reason' in: $out"
}
for b in fcs-plant fcs-guidance fcs-controller fcs-allocator fcs-actuator-bank; do
  args=()
  [[ $b == fcs-plant ]] && args=(--out "$work/out")
  expect_2 "$b" "$missing" "$missing: cannot open file" "$FCS_BIN_DIR/$b" "${args[@]}"
  expect_2 "$b" "$malformed" "key 'step_s'" "$FCS_BIN_DIR/$b" "${args[@]}"
  expect_2 "$b" "$unknown_key" "duraton_s" "$FCS_BIN_DIR/$b" "${args[@]}"
done
expect_2 launch.sh "$missing" "cannot open file" "$launch" --out "$work/out"
expect_2 launch.sh "$malformed" "key 'step_s'" "$launch" --out "$work/out"
expect_2 launch.sh "$unknown_key" "duraton_s" "$launch" --out "$work/out"
# An FDIR scenario over an inventory that places no fdir (loopback addresses, no prefix).
cat >"$work/no-fdir-hosts.yaml" <<'YAML'
hosts:
  - {name: a, address: 127.0.0.1, services: [plant, guidance, controller, allocator, actuator_bank]}
YAML
expect_2 "launch.sh --hosts" "$FCS_SOURCE_DIR/config/scenarios/fault-stuck-left-elevon-wls-detected.yaml" \
  "the run has fdir but no host lists it" "$launch" --out "$work/out" --hosts "$work/no-fdir-hosts.yaml"
# fcs-fdir on a scenario without FDIR.
expect_2 fcs-fdir "$FCS_SOURCE_DIR/config/scenarios/paper-none.yaml" "names no fdir preset" "$FCS_BIN_DIR/fcs-fdir"
# A watch table naming a field aircraft_state does not have.
bad_table=$work/bad-table
mkdir -p "$bad_table/scenarios" "$bad_table/fdir"
for d in aircraft actuators allocators controllers qos; do ln -s "$FCS_SOURCE_DIR/config/$d" "$bad_table/$d"; done
cp "$FCS_SOURCE_DIR/config/fdir/"*.yaml "$bad_table/fdir/"
sed -i 's/field: "x\[2\]"/field: "p"/' "$bad_table/fdir/limit-watches.yaml"
cp "$FCS_SOURCE_DIR/config/scenarios/fault-float-right-elevon-watches.yaml" "$bad_table/scenarios/"
watches=$bad_table/scenarios/fault-float-right-elevon-watches.yaml
reason="$bad_table/fdir/limit-watches.yaml: key 'watches[1].field': expected a field of fcs/aircraft_state"
expect_2 fcs-fdir "$watches" "$reason" "$FCS_BIN_DIR/fcs-fdir"
expect_2 fcs-allocator "$watches" "$reason" "$FCS_BIN_DIR/fcs-allocator"
expect_2 launch.sh "$watches" "$reason" "$launch" --out "$work/out"
[[ ! -e $work/out/plant.log ]] || fail "launch.sh started services for a bad scenario"
note "every service and the launcher exit 2 naming the problem"
