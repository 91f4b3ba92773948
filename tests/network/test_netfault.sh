#!/usr/bin/env bash
# deploy/netfault.sh between two namespaces of deploy/netns.sh, measured with a 200-request ping
# flood (2 ms apart) from host 1 to host 2, the faults on host 2:
#   none                 0 % lost
#   loss 50 in           25-75 % (each request dropped with p = 0.5 on its way in; expected 50 %)
#   loss 50 out          25-75 % (each reply dropped on its way out; expected 50 %)
#   loss 50 (both)       60-90 % (a round trip crosses the link twice: 1 - 0.5^2 = 75 % expected)
#   heal                 0 %
#   partition            100 %; host 2's own loopback still answers
#   heal                 0 %
# Bounds are at least 4.9 standard deviations of a 200-sample binomial from the expectation. heal
# removes our table only; show prints the state; bad input exits 2 with the reason.
# shellcheck source=tests/network/lib.sh
source "$(dirname "$0")/lib.sh"
require_root
require_command ping iputils-ping
require_command nft nftables

subnet=$(free_subnet)
note "prefix $prefix, subnet $subnet.0/24"
netns_up "$prefix" 2 --subnet "$subnet" >"$work/up.out" 2>"$work/up.err" || fail "up 2 failed: $(cat "$work/up.err")"
a=${prefix}1 b=${prefix}2 b_address=$subnet.2

# fault EXPECTED_STATE ARGS...: netfault.sh ARGS, which must print EXPECTED_STATE.
fault() {
  local expected=$1 out
  shift
  out=$("$netfault" "$@" 2>"$work/netfault.err") || fail "netfault.sh $* failed: $(cat "$work/netfault.err")"
  [[ $out == "$expected" ]] || fail "netfault.sh $* printed '$out', expected '$expected'"
  out=$("$netfault" show "$b") || fail "netfault.sh show $b failed"
  [[ $out == "$expected" ]] || fail "after netfault.sh $*, show printed '$out', expected '$expected'"
}
# flood NAME MIN MAX: the ping flood's loss within [MIN, MAX] %.
flood() {
  ping_loss "$a" "$b_address"
  note "$1: $loss % lost"
  assert_between "loss with $1" "$loss" "$2" "$3"
}

ip netns exec "$a" ping -n -q -c 1 -W 2 "$b_address" >/dev/null || fail "$a cannot ping $b before any fault"
fault "$b none" show "$b"
flood "no fault" 0 0

fault "$b loss 50 in eth0" loss "$b" 50 in
flood "loss 50 in" 25 75
fault "$b loss 50 out eth0" loss "$b" 50 out
flood "loss 50 out" 25 75
fault "$b loss 50 both eth0" loss "$b" 50
flood "loss 50 both" 60 90
# The rules as documented: numgen on eth0's input and output, lo not named.
rules=$(ip netns exec "$b" nft list table inet fcs_netfault)
grep -q 'iifname "eth0" numgen random mod 100 < 50 drop' <<<"$rules" || fail "no input loss rule: $rules"
grep -q 'oifname "eth0" numgen random mod 100 < 50 drop' <<<"$rules" || fail "no output loss rule: $rules"
! grep -q '"lo"' <<<"$rules" || fail "the rules name lo: $rules"

# heal deletes our table and nothing else in the namespace.
ip netns exec "$b" nft add table inet fcs_test_bystander
fault "$b none" heal "$b"
ip netns exec "$b" nft list table inet fcs_test_bystander >/dev/null 2>&1 || fail "heal deleted another table"
ip netns exec "$b" nft delete table inet fcs_test_bystander
flood "healed" 0 0
fault "$b none" heal "$b"

fault "$b partition eth0" partition "$b"
flood "partition" 100 100
ip netns exec "$b" ping -n -q -c 3 -i 0.1 -W 1 127.0.0.1 >/dev/null || fail "partition cut $b's loopback"
ip netns exec "$a" ping -n -q -c 3 -i 0.1 -W 1 127.0.0.1 >/dev/null || fail "a fault on $b touched $a"
fault "$b none" heal "$b"
flood "healed after the partition" 0 0

# A new fault replaces the old one.
fault "$b partition eth0" partition "$b"
fault "$b loss 0 both eth0" loss "$b" 0
flood "loss 0" 0 0
fault "$b none" heal "$b"

expect_failure 2 "PERCENT must be a whole number from 0 to 100, got '101'" "$netfault" loss "$b" 101
expect_failure 2 "got '12.5'" "$netfault" loss "$b" 12.5
expect_failure 2 "direction must be in, out or both, got 'up'" "$netfault" loss "$b" 10 up
expect_failure 2 "usage: netfault.sh partition NS" "$netfault" partition
expect_failure 2 "unknown command 'jam'" "$netfault" jam "$b"
expect_failure 1 "no network namespace '${prefix}9'" "$netfault" partition "${prefix}9"
lonely=${prefix}lo
extra_namespaces+=("$lonely")
ip netns add "$lonely"
expect_failure 1 "namespace '$lonely' has no veth interface" "$netfault" loss "$lonely" 10
note "bad input refused with the reason"
note "passed"
