#!/usr/bin/env bash
# On the wire: tcpdump on loopback during a plain and a secure (ENCRYPT) lockstep run of the same
# scenario. The plain capture holds the aircraft states' doubles (the 8 little-endian bytes of
# alpha at steps of the trace), so the check can fail; the secure capture holds none of them. The
# plain announcements name the host the services run on; the secure ones do not.
# Needs root and tcpdump; skipped (77) without them.
# usage: test_secure_run_wire.sh KEYSTORE DOMAIN
source "$FCS_SOURCE_DIR/tests/integration/lib.sh"
keystore=$1 domain=$2
if [[ $(id -u) -ne 0 ]] || ! command -v tcpdump >/dev/null; then
  note "skipped (needs root and tcpdump)"
  exit 77
fi
scenario=$(short_scenario paper-deadzone 2)

# capture_settled FILE: FILE did not grow over the last 0.3 s.
capture_settled() {
  local size
  size=$(stat -c %s "$1")
  sleep 0.3
  [[ $(stat -c %s "$1") -eq $size ]]
}
# run NAME [LAUNCH ARGS...]: a lockstep run captured into NAME.pcap (this domain's ports only).
run() {
  local name=$1 pid _
  shift
  local ports="portrange $((7400 + 250 * domain))-$((7400 + 250 * domain + 249))"
  tcpdump -i lo -U -w "$work/$name.pcap" "udp and $ports" >"$work/$name.tcpdump.log" 2>&1 &
  pid=$!
  for _ in $(seq 50); do
    grep -q "listening on" "$work/$name.tcpdump.log" && break
    sleep 0.1
  done
  "$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$work/$name" "$@" 2>"$work/$name.err" ||
    { kill "$pid"; cat "$work/$name.err" >&2; fail "the $name run failed"; }
  # The last datagrams: until the capture stops growing (tcpdump -U writes each packet at once).
  wait_until 10 capture_settled "$work/$name.pcap"
  kill -INT "$pid"
  wait "$pid"
}
run plain
run secure --secure "$keystore"
cmp -s "$work/plain/trace.csv" "$work/secure/trace.csv" || fail "the plain and secure runs differ"

# found PCAP: how many of 50 alpha values of the trace (steps 100, 130, ...) appear as 8 raw bytes.
found() {
  /usr/bin/python3 - "$work/plain/trace.csv" "$1" <<'PY'
import csv, struct, sys
rows = list(csv.DictReader(open(sys.argv[1])))
values = {struct.pack("<d", float(rows[i]["alpha_rad"])) for i in range(100, 100 + 30 * 50, 30)}
data = open(sys.argv[2], "rb").read()
print(sum(1 for v in values if v in data))
PY
}
plain=$(found "$work/plain.pcap")
secure=$(found "$work/secure.pcap")
[[ $plain -ge 40 ]] || fail "the plain capture holds only $plain of 50 alpha values: the check cannot see samples"
[[ $secure -eq 0 ]] || fail "the secure capture holds $secure of 50 alpha values in clear"
note "alpha values on the wire: plain run $plain of 50, secure run $secure"

# Where the services run: the plain announcements name this host (the fcs.host property, the run id
# made from the host's name), the secure ones nowhere (docs/SECURITY.md).
host=$(uname -n)
host=${host%%.*}
# named PCAP: "PROPERTY NAME_AS_A_STRING RUN_ID_FROM_HOST", how often each appears in the capture.
named() {
  /usr/bin/python3 - "$host" "$1" <<'PY'
import re, struct, sys
host, data = sys.argv[1].encode(), open(sys.argv[2], "rb").read()
as_string = sum(data.count(struct.pack(e, len(host) + 1) + host + b"\0") for e in ("<I", ">I"))
from_host = len(re.findall(re.escape(host) + rb"-20[0-9]{6}T", data))
print(data.count(b"fcs.host"), as_string, from_host)
PY
}
read -r -a plain_named < <(named "$work/plain.pcap")
read -r -a secure_named < <(named "$work/secure.pcap")
[[ ${plain_named[0]} -gt 0 && ${plain_named[1]} -gt 0 && ${plain_named[2]} -gt 0 ]] ||
  fail "the plain capture: fcs.host ${plain_named[0]}, $host as a string ${plain_named[1]}, run ids from it ${plain_named[2]} times: the check cannot see them"
[[ ${secure_named[*]} == "0 0 0" ]] ||
  fail "the secure capture: fcs.host ${secure_named[0]}, $host as a string ${secure_named[1]}, run ids from it ${secure_named[2]} times"
[[ $(cat "$work/secure/run_id") != *"$host"* ]] || fail "the secure run's id $(cat "$work/secure/run_id") names the host"
note "the host on the wire: named in the plain run's announcements (${plain_named[*]}), nowhere in the secure run's"
