#!/usr/bin/env bash
# Parameter requests from a Cyclone DDS writer to the Fast DDS services, in a lockstep run
# (docs/PARAMETERS.md, docs/INTEROP.md). fcs-cyclone-param publishes, once the four services that own
# parameters have matched its writer (they do before step 0), requests fcs-param would have refused
# itself:
#   2001 controller.k9 = 2: no such key;
#   2002 controller.k1 = the name "fast": not of the key's type;
#   2003 controller.k1 = -1: out of range;
#   2004 step_s = 0.002: not tunable at run time;
#   2005 controller.k1 = NaN: not finite;
#   2006 controller.k1 = 1.5 in "deg": not the key's unit;
# and one it would send, 2007 controller.k1 = 3.5 from step 15000 of 20000 (the Cyclone participant
# matches a few thousand steps into a lockstep run). Asserted:
#   1. each of 2001-2006 answered once, refused, with a reason naming its key; 2007 scheduled for
#      step 15000, then applied from it;
#   2. trace.csv is fcs-sim's of the scenario with {step: 15000, key: controller.k1, value: 3.5} in its
#      parameter_changes, byte for byte: the refused requests changed nothing.
# usage: test_cyclone_param.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
clean_shm_leftovers
scenario=$(short_scenario paper-deadzone 20)
changed=${scenario%.yaml}-k1.yaml
cp "$scenario" "$changed"
echo "parameter_changes: [{step: 15000, key: controller.k1, value: 3.5}]" >>"$changed"
run_sim "$changed" "$work/sim"

"$FCS_BIN_DIR/fcs-cyclone-param" --domain "$domain" --timeout-s 100 \
  --request id=2001,key=controller.k9,type=number,value=2 \
  --request id=2002,key=controller.k1,type=name,name=fast \
  --request id=2003,key=controller.k1,type=number,value=-1 \
  --request id=2004,key=step_s,type=number,value=0.002 \
  --request id=2005,key=controller.k1,type=number,value=nan \
  --request id=2006,key=controller.k1,type=number,value=1.5,unit=deg \
  --request id=2007,key=controller.k1,type=number,value=3.5,at_step=15000 \
  >"$work/param.out" 2>"$work/param.err" &
param_pid=$!
background_pids+=("$param_pid")
"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$work/dds" \
  2>"$work/launch.err" || { cat "$work/launch.err" >&2; fail "launch.sh exited non-zero (logs in $work/dds)"; }
wait_after_run "$param_pid" param
cat "$work/param.out"
assert_cyclone_accepted_everything "$work/param.err"

# 1. The answers.
for id_key in 2001:controller.k9 2002:controller.k1 2003:controller.k1 2004:step_s 2005:controller.k1 2006:controller.k1; do
  id=${id_key%:*} key=${id_key#*:}
  answers=$(grep -c "^ack request_id=$id " "$work/param.out" || true)
  [[ $answers -eq 1 ]] || fail "request $id ($key) answered $answers times"
  ack=$(grep "^ack request_id=$id " "$work/param.out")
  [[ $ack == *" outcome=refused "*"reason="*"$key"* ]] || fail "request $id was not refused naming $key: $ack"
done
grep -q "^ack request_id=2007 service=controller key=controller.k1 outcome=scheduled step=15000 " "$work/param.out" ||
  fail "request 2007 was not scheduled for step 15000"
grep -q "^ack request_id=2007 service=controller key=controller.k1 outcome=applied step=15000 " "$work/param.out" ||
  fail "request 2007 was not applied from step 15000"
note "requests 2001-2006 refused with the reason naming the key, 2007 scheduled and applied from step 15000"

# 2. The refused ones changed nothing; the valid one flew as the scenario's own change.
cmp "$work/sim/trace.csv" "$work/dds/trace.csv" ||
  fail "trace.csv differs from fcs-sim's run with the change in parameter_changes"
note "trace.csv identical to fcs-sim's with {step: 15000, controller.k1: 3.5}: the refused requests changed nothing"
