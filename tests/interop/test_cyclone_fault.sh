#!/usr/bin/env bash
# Fault commands from a Cyclone DDS writer to the Fast DDS actuator_bank, in a lockstep run
# (docs/INTEROP.md). fcs-cyclone-fault publishes, before the services start (fcs/fault_command is
# transient-local), four commands of its own:
#   1001 left_elevon stuck at 8 s (where it is then): valid;
#   1002 right_elevon loss of effectiveness, factor 1.5: out of range;
#   1003 pitch_flap stuck at a NaN angle: not finite;
#   1004 left_wing: no such surface (out of range).
# The run, paper-deadzone, has no fault of its own. Asserted:
#   1. Cyclone accepted every Fast DDS endpoint;
#   2. actuator_bank acknowledged 1001 (accepted, before the fault's step) and 1002, 1003 (refused)
#      on fcs/surface_health, as Cyclone decoded them;
#   3. its counters on fcs/service_status, as Cyclone decoded them and as the plant collected them:
#      non_finite=1, out_of_range=2, every other kind 0; its log names each refusal;
#   4. trace.csv is fcs-sim's of fault-stuck-left-elevon (the same fault as a scenario fault), byte
#      for byte: the Cyclone command was applied exactly as the scenario's own, at the same step;
#   5. fcs-record (deploy/launch.sh --record) recorded the run, Cyclone's four commands included, and
#      fcs-export reproduces trace.csv from the recording byte for byte.
# usage: test_cyclone_fault.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
clean_shm_leftovers
duration_s=10
scenario=$(short_scenario paper-deadzone "$duration_s")
expected=$(short_scenario fault-stuck-left-elevon "$duration_s")
run_sim "$expected" "$work/sim"

"$FCS_BIN_DIR/fcs-cyclone-fault" --domain "$domain" --timeout-s 100 \
  --command surface=left_elevon,id=1001,type=stuck,at_s=8 \
  --command surface=right_elevon,id=1002,type=loss_of_effectiveness,factor=1.5,at_s=2 \
  --command surface=pitch_flap,id=1003,type=stuck,angle_rad=nan,at_s=2 \
  --command surface=left_wing,id=1004,type=float,at_s=2 \
  >"$work/fault.out" 2>"$work/fault.err" &
fault_pid=$!
background_pids+=("$fault_pid")
wait_for_line "$work/fault.out" "^published surface=left_wing command_id=1004"

"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$work/dds" --record "$work/run.mcap" \
  2>"$work/launch.err" || { cat "$work/launch.err" >&2; fail "launch.sh exited non-zero (logs in $work/dds)"; }
wait_after_run "$fault_pid" fault
cat "$work/fault.out"
assert_cyclone_accepted_everything "$work/fault.err"

# 2. Acknowledgements.
ack_of() { grep "^ack surface=$1 command_id=$2 " "$work/fault.out" || fail "no acknowledgement of command $2 ($1)"; }
ack=$(ack_of left_elevon 1001)
[[ $ack == *" refused=0 "* ]] || fail "command 1001 was refused: $ack"
ack_step=$(sed -n 's/.* step=\(-\{0,1\}[0-9]*\) .*/\1/p' <<<"$ack")
((ack_step < 8000)) || fail "command 1001 was handled at step $ack_step, after its activation at step 8000"
[[ $(ack_of right_elevon 1002) == *" refused=1 "*"detail=refused fault command 1002: "*"factor"* ]] ||
  fail "1002 was not refused for its factor"
[[ $(ack_of pitch_flap 1003) == *" refused=1 "*"detail=refused fault command 1003: "*"not a finite"* ]] ||
  fail "1003 was not refused for its NaN angle"
! grep -q "command_id=1004 " <(grep '^ack' "$work/fault.out") || fail "an acknowledgement for the unknown surface"
note "1001 accepted at step $ack_step (before its activation), 1002 and 1003 refused, all acknowledged to Cyclone"

# 3. Counters, as Cyclone decoded them and as the plant collected them; the refusals in the log.
want="rejected_non_finite=1 rejected_out_of_range=2 rejected_stale=0 rejected_duplicate=0"
want+=" rejected_out_of_sequence=0 rejected_malformed=0 rejected_unexpected_writer=0"
grep -q "^final actuator_bank state=4 $want\$" "$work/fault.out" ||
  fail "actuator_bank's final status, as Cyclone decoded it, is not FINISHED with $want"
line=$(grep "plant: actuator_bank final: FINISHED" "$work/dds/plant.log") ||
  fail "no final status of actuator_bank at the plant"
for kv in non_finite=1 out_of_range=2 stale=0 duplicate=0 out_of_sequence=0 malformed=0 unexpected_writer=0; do
  got=$(sed -n "s/.*[ (]${kv%=*}=\([0-9]*\).*/\1/p" <<<"$line" | head -n 1)
  [[ $got == "${kv#*=}" ]] || fail "plant's view of actuator_bank: ${kv%=*}=$got, expected ${kv#*=}: $line"
done
for kind_id in out_of_range:1002 non_finite:1003 out_of_range:1004; do
  kind=${kind_id%:*} id=${kind_id#*:}
  grep -q "rejected fcs/fault_command sample ($kind).*fault command $id " "$work/dds/actuator_bank.log" ||
    fail "actuator_bank's log does not show command $id rejected ($kind)"
done
note "actuator_bank counted non_finite=1 out_of_range=2 (Cyclone's and the plant's view of fcs/service_status)"

# 4. Applied exactly as the scenario's own fault.
cmp "$work/sim/trace.csv" "$work/dds/trace.csv" ||
  fail "trace.csv differs from fcs-sim's run of fault-stuck-left-elevon"
note "trace.csv identical to fcs-sim's fault-stuck-left-elevon: the Cyclone command applied at its step"

# 5. The recording.
grep -Eq "fcs/fault_command +4 messages" "$work/dds/record.log" ||
  fail "fcs-record did not record Cyclone's four fault commands: $(cat "$work/dds/record.log")"
"$FCS_BIN_DIR/fcs-export" "$work/run.mcap" --out "$work/export" >"$work/export.log" 2>&1 ||
  fail "fcs-export exited $?: $(cat "$work/export.log")"
cmp "$work/dds/trace.csv" "$work/export/trace.csv" || fail "the recording's trace.csv differs from the run's"
note "fcs-record recorded the run and Cyclone's commands; fcs-export reproduces trace.csv"
