#!/usr/bin/env bash
# A missing or malformed scenario makes each service and the launcher exit 2 with the reason; so does a
# bad fdir watch table (a field its topic's IDL type does not have), naming the file and key. The
# launcher's own refusals (a scenario given by name, a bad --order, an option without its value, an
# inventory whose namespace is not there) exit 2 having created nothing; with --await-recorder and no
# recorder it says what the services wait for while they wait.
# usage: test_bad_scenario.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1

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

# The launcher's refusals: exit 2, the reason, nothing created (no DIR, no run_id).
good=$(short_scenario paper-deadzone 1)
refused() {  # reason-fragment launch-args...
  local reason=$1 out rc=0
  shift
  rm -rf "$work/refused"
  out=$("$launch" --out "$work/refused" "$@" 2>&1) || rc=$?
  [[ $rc -eq 2 ]] || fail "launch.sh $*: exit $rc, expected 2: $out"
  grep -qF -- "$reason" <<<"$out" || fail "launch.sh $*: no '$reason' in: $out"
  [[ ! -e $work/refused ]] || fail "launch.sh $* created $work/refused for a refused run"
}
(cd "$FCS_SOURCE_DIR" && refused "--scenario paper-deadzone: cannot open file (a file is expected; the scenario of that name is config/scenarios/paper-deadzone.yaml)" --scenario paper-deadzone)
refused "--order: expected each of plant guidance controller allocator actuator_bank once, got 'plant,guidance'" \
  --scenario "$good" --order plant,guidance
refused "--mode: expects a value: lockstep or realtime" --scenario "$good" --mode
refused "unknown argument '--fast'" --scenario "$good" --fast
cat >"$work/no-netns-hosts.yaml" <<'YAML'
hosts:
  - {name: a, address: 10.254.1.1, prefix: ip netns exec fcs-no-such-namespace, services: [plant, guidance, controller, allocator, actuator_bank]}
YAML
refused "host a runs through 'ip netns exec fcs-no-such-namespace', but there is no network namespace fcs-no-such-namespace (create the inventory's namespaces first, e.g. deploy/netns.sh up 3)" \
  --scenario "$good" --hosts "$work/no-netns-hosts.yaml"
note "the launcher's refusals: exit 2, the reason, nothing created"

# --await-recorder and no recorder: said at once, and again while the services wait (a 2 s match
# timeout, a report every second), then the run fails naming what they waited for.
rm "$work/config/services.yaml"
sed -e 's/^match_timeout_s: .*/match_timeout_s: 2/' -e 's/^  waiting_report_period_s: .*/  waiting_report_period_s: 1/' \
  "$FCS_SOURCE_DIR/config/services.yaml" >"$work/config/services.yaml"
rc=0
"$launch" --scenario "$good" --domain "$domain" --await-recorder --out "$work/await" 2>"$work/await.err" || rc=$?
[[ $rc -eq 3 ]] || fail "--await-recorder without a recorder: exit $rc, expected 3: $(cat "$work/await.err")"
grep -q "^launch: --await-recorder: the services report READY only once an fcs-record of run .* reads their topics; start it now (fcs-record -o FILE.mcap --domain $domain --run " \
  "$work/await.err" || fail "the launcher did not say what --await-recorder waits for: $(cat "$work/await.err")"
grep -q "^launch: not every service READY after 1 s .*; with --await-recorder they wait for an fcs-record of run" \
  "$work/await.err" || fail "the launcher was silent while the services waited: $(cat "$work/await.err")"
grep -q "^launch: failed: .*endpoints not matched after 2 s: .*fcs-record" "$work/await.err" ||
  fail "the failure does not name fcs-record: $(tail -n 2 "$work/await.err")"
note "--await-recorder without a recorder: said at once, while waiting, and in the failure"
