#!/usr/bin/python3
"""fcs_dictionary.json as built: every topic of the bus (fcs-config bus --format topics) with its
producer, QoS profiles and the fields of its IDL type, units where the IDL or the field's name gives
one; every event id and surface condition; the fault parameters of the scenario schema.
usage: test_dictionary.py DICTIONARY FCS_CONFIG"""
import json
import subprocess
import sys

d = json.load(open(sys.argv[1]))
topics = subprocess.run([sys.argv[2], "bus", "--format", "topics"], check=True, capture_output=True,
                        text=True).stdout.split()
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


check([t["name"] for t in d["topics"]] == topics, f"topics {[t['name'] for t in d['topics']]} != bus {topics}")
by_name = {t["name"]: t for t in d["topics"]}
for t in d["topics"]:
    check(t["producer"] and t["type"].startswith("fcs::msg::"), f"{t['name']}: producer/type")
    for role in ("writer", "reader"):
        for mode in ("lockstep", "realtime"):
            check(t["qos"][role][mode].startswith("fcs_"), f"{t['name']}: {role} {mode} profile")
    check(len(t["fields"]) > 0, f"{t['name']}: no fields")
fields = {f["path"]: f for f in by_name["fcs/aircraft_state"]["fields"]}
check([fields[f"x[{i}]"]["unit"] for i in range(5)] == ["rad", "rad", "rad/s", "rad/s", "rad/s"],
      f"aircraft_state x units {[fields[f'x[{i}]']['unit'] for i in range(5)]}")
check(fields["sim_time_s"]["unit"] == "s", "aircraft_state sim_time_s unit")
state = {f["path"]: f for f in by_name["fcs/surface_state"]["fields"]}
check(state["gamma[4]"]["unit"] == "rad" and state["fixed_position_rad[0]"]["unit"] == "rad", "surface_state units")
event = {f["path"]: f for f in by_name["fcs/event"]["fields"]}
# The IDL's EventId is the node's EventId, name for name and in order: services cast one to the other.
check(event["id"]["type"] == "enum" and
      [v.lower().removeprefix("event_") for v in event["id"]["values"]] == d["event_ids"],
      f"IDL EventId {event['id']['values']} != the node's {d['event_ids']}")
check([v.lower().removeprefix("severity_") for v in event["severity"]["values"]] ==
      ["info", "warning", "error", "critical"], f"IDL EventSeverity {event['severity']['values']}")
check("fault_detected" in d["event_ids"] and "failsafe_entered" in d["event_ids"], "event ids")
check(d["surface_conditions"][0] == "healthy" and "stuck" in d["surface_conditions"], "surface conditions")
check(len(by_name["fcs/surface_diagnosis"]["fields"]) == 2 + 9 * 5 + 1, "surface_diagnosis fields")
keys = {k["key"]: k for k in d["fault_parameters"]}
check("stuck" in keys["type"]["values"] and keys["at_s"]["unit"] == "s", "fault parameters")
check("fdir" in d["services"], "services")
# What an fdir watch table may name (config/fdir/*.yaml watches): fields of three topics, not the adapter's stamp.
check(fields["x[0]"]["watchable"] and not fields["publish_time_ns"]["watchable"], "aircraft_state watchable fields")
check(all(not f["watchable"] for f in by_name["fcs/surface_health"]["fields"]), "surface_health is not watchable")
check([f["unit"] for f in state.values() if f["path"].startswith("r[")] == ["rad", "rad", "rad/s"],
      "surface_state r units")
check(d["watch_comparisons"] == ["gt", "ge", "lt", "le", "abs_gt"], "watch comparisons")
check({"watch_fired", "watch_cleared", "watch_stale"} <= set(d["event_ids"]), "watch event ids")
for f in failures:
    print("FAIL:", f, file=sys.stderr)
if failures:
    sys.exit(1)
print(f"test_dictionary: {len(d['topics'])} topics, {sum(len(t['fields']) for t in d['topics'])} fields, "
      f"{len(d['event_ids'])} event ids")
