#!/usr/bin/env bash
# What the governance's protection kinds leave on the wire, captured with tcpdump on loopback while
# test_secure_bus's operator -> actuator_bank case runs: under SIGN the fault command's surface name
# (payload) and its type name (endpoint discovery) are readable, under ENCRYPT neither is.
# Needs root and tcpdump; skipped (77) without them.
# test_wire.sh SECURE_BUS_TEST
set -uo pipefail
secure_bus=$1
fail() {
  echo "FAIL (test_wire): $*" >&2
  exit 1
}
if [[ $(id -u) -ne 0 ]] || ! command -v tcpdump >/dev/null; then
  echo "test_wire: skipped (needs root and tcpdump)"
  exit 77
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/fcs_wire_XXXXXX")
tcpdump_pid=""
cleanup() {
  [[ -n $tcpdump_pid ]] && kill "$tcpdump_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT

# capture NAME DOMAIN GTEST_FILTER: the domain's UDP traffic while the test case runs, in NAME.pcap.
# tcpdump takes a while to see packets after it starts, and filters nothing reliably on every
# kernel: it captures everything, a probe datagram marks the start and the end, and the domain's
# ports (7400 + 250 * DOMAIN + 0..249) are picked afterwards.
capture() {
  local name=$1 domain=$2 filter=$3 raw=$work/$1.raw.pcap
  local lo=$((7400 + 250 * domain)) probe=$((7400 + 250 * domain + 249))
  tcpdump -i any -U -w "$raw" >"$work/$name.tcpdump.log" 2>&1 &
  tcpdump_pid=$!
  mark() {  # mark WORD: sends WORD to the probe port until tcpdump has it
    local _
    for _ in $(seq 100); do
      printf 'fcs-wire-%s' "$1" >/dev/udp/127.0.0.1/$probe
      grep -q -a -F "fcs-wire-$1" "$raw" 2>/dev/null && return 0
      sleep 0.1
    done
    fail "$name: tcpdump captured no probe within 10 s ($(cat "$work/$name.tcpdump.log"))"
  }
  mark start
  "$secure_bus" --gtest_filter="$filter" >"$work/$name.test.log" 2>&1 || fail "$filter failed: $(tail -20 "$work/$name.test.log")"
  mark end
  kill -INT "$tcpdump_pid"
  wait "$tcpdump_pid"
  tcpdump_pid=""
  tcpdump -r "$raw" -w "$work/$name.pcap" "udp and portrange $lo-$((probe - 1))" 2>/dev/null
  [[ $(tcpdump -r "$work/$name.pcap" -nn 2>/dev/null | wc -l) -gt 20 ]] || fail "$name: hardly any traffic captured"
}
seen() { grep -c -a -F "$2" "$work/$1.pcap"; }

capture sign 181 '*OperatorFaultCommandReachesActuatorBank/Sign'
capture encrypt 180 '*OperatorFaultCommandReachesActuatorBank/Encrypt'
[[ $(seen sign left_elevon) -gt 0 ]] || fail "SIGN: the fault command's payload is not readable on the wire (was it sent?)"
[[ $(seen sign fcs::msg::FaultCommand) -gt 0 ]] || fail "SIGN: the endpoint discovery is not readable on the wire"
[[ $(seen encrypt left_elevon) -eq 0 ]] || fail "ENCRYPT: the fault command's payload is readable on the wire"
[[ $(seen encrypt fcs::msg::FaultCommand) -eq 0 ]] || fail "ENCRYPT: the endpoint discovery is readable on the wire"
echo "test_wire: ok (SIGN: surface name $(seen sign left_elevon)x, type name $(seen sign fcs::msg::FaultCommand)x;" \
  "ENCRYPT: none, in $(tcpdump -r "$work/encrypt.pcap" -nn 2>/dev/null | wc -l) datagrams)"
