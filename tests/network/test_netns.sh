#!/usr/bin/env bash
# deploy/netns.sh: up 3 makes three namespaces on one bridge that reach each other by unicast and
# multicast; up refuses what is in the way without touching it; down removes everything, and a
# second down is fine; bad input exits 2 with the reason.
# shellcheck source=tests/network/lib.sh
source "$(dirname "$0")/lib.sh"
require_root
require_command ping iputils-ping
require_command python3 python3

subnet=$(free_subnet)
note "prefix $prefix, subnet $subnet.0/24"

# --- up 3: the output, one "NAME ADDRESS" line per host, and nothing else on stdout.
netns_up "$prefix" 3 --subnet "$subnet" >"$work/up.out" 2>"$work/up.err" || fail "up 3 failed: $(cat "$work/up.err")"
expected=$(printf '%s\n' "${prefix}1 $subnet.1" "${prefix}2 $subnet.2" "${prefix}3 $subnet.3")
[[ $(cat "$work/up.out") == "$expected" ]] || fail "up 3 printed '$(cat "$work/up.out")', expected '$expected'"

for i in 1 2 3; do
  ns=$prefix$i
  ip netns list | awk '{ print $1 }' | grep -qx "$ns" || fail "namespace $ns missing"
  ip -n "$ns" -4 -o addr show dev eth0 | grep -q " $subnet.$i/24 " || fail "$ns: eth0 has no $subnet.$i/24"
  ip -n "$ns" link show lo | grep -q 'UP' || fail "$ns: lo is not up"
  ip -n "$ns" route show 224.0.0.0/4 | grep -q 'dev eth0' || fail "$ns: no multicast route out of eth0"
  ip link show "${prefix}v$i" | grep -q "master ${prefix}br" || fail "${prefix}v$i is not on ${prefix}br"
done
ip -4 -o addr show dev "${prefix}br" | grep -q " $subnet.254/24 " || fail "${prefix}br has no $subnet.254/24"
ip -d link show "${prefix}br" | grep -q 'mcast_snooping 0' || fail "${prefix}br snoops multicast"

# --- every namespace pings every other one.
for i in 1 2 3; do
  for j in 1 2 3; do
    [[ $i -ne $j ]] || continue
    ip netns exec "$prefix$i" ping -n -q -c 2 -W 2 "$subnet.$j" >/dev/null ||
      fail "$prefix$i cannot ping $prefix$j ($subnet.$j)"
  done
done
note "each namespace pings the other two"

# --- multicast across the bridge (DDS discovery): one datagram from host 1 to a group that hosts
# 2 and 3 joined on their eth0. Receivers print what they got; they give up after 5 s.
group=239.255.42.$((RANDOM % 250 + 1)) port=$((20000 + RANDOM % 10000))
receiver='
import socket, struct, sys
group, port, address = sys.argv[1], int(sys.argv[2]), sys.argv[3]
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
s.bind((group, port))
s.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, socket.inet_aton(group) + socket.inet_aton(address))
print("joined", flush=True)
s.settimeout(5)
print(s.recv(100).decode(), flush=True)
'
for i in 2 3; do
  ip netns exec "$prefix$i" python3 -c "$receiver" "$group" "$port" "$subnet.$i" >"$work/mc$i.out" 2>&1 &
  background_pids+=($!)
done
for _ in $(seq 50); do
  grep -q joined "$work/mc2.out" && grep -q joined "$work/mc3.out" && break
  sleep 0.1
done
# Sent without choosing an interface: the namespace's multicast route picks eth0.
ip netns exec "${prefix}1" python3 -c '
import socket, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 1)
for _ in range(3):
    s.sendto(b"hello from host 1", (sys.argv[1], int(sys.argv[2])))
' "$group" "$port" || fail "multicast send from ${prefix}1 failed"
wait "${background_pids[@]}"
for i in 2 3; do
  grep -q 'hello from host 1' "$work/mc$i.out" || fail "$prefix$i got no multicast from ${prefix}1: $(cat "$work/mc$i.out")"
done
background_pids=()
note "multicast from host 1 reaches hosts 2 and 3"

# --- what is in the way is refused, and left as it was.
expect_failure 1 "already up" "$netns" up 3 --prefix "$prefix" --subnet "$subnet"
expect_failure 1 "subnet $subnet.0/24 already in use" "$netns" up 1 --prefix "${prefix}b" --subnet "$subnet"
clash=${prefix}c
extra_namespaces+=("${clash}2")
ip netns add "${clash}2"
expect_failure 1 "namespace ${clash}2 already exists" "$netns" up 3 --prefix "$clash" --subnet "$(free_subnet)"
ip netns list | awk '{ print $1 }' | grep -qx "${clash}2" || fail "up removed ${clash}2, which it did not make"
! ip netns list | awk '{ print $1 }' | grep -qx "${clash}1" || fail "a refused up made ${clash}1"

# --- down removes everything up made; a second down is fine.
"$netns" down --prefix "$prefix" 2>"$work/down.err" || fail "down failed: $(cat "$work/down.err")"
for i in 1 2 3; do
  ! ip netns list | awk '{ print $1 }' | grep -qx "$prefix$i" || fail "down left namespace $prefix$i"
  ! ip link show "${prefix}v$i" >/dev/null 2>&1 || fail "down left ${prefix}v$i"
done
! ip link show "${prefix}br" >/dev/null 2>&1 || fail "down left ${prefix}br"
[[ ! -e /run/fcs-netns/$prefix.state ]] || fail "down left /run/fcs-netns/$prefix.state"
[[ -z $(ip -4 route show exact "$subnet.0/24") ]] || fail "down left a route to $subnet.0/24"
"$netns" down --prefix "$prefix" 2>"$work/down2.err" || fail "a second down failed: $(cat "$work/down2.err")"
grep -q "nothing to remove" "$work/down2.err" || fail "a second down said: $(cat "$work/down2.err")"
note "down removed the namespaces, veths, bridge and state; a second down is fine"

# --- bad input: exit 2, the reason named.
expect_failure 2 "N must be a whole number from 1 to 253, got '0'" "$netns" up 0 --prefix "$prefix"
expect_failure 2 "got '254'" "$netns" up 254 --prefix "$prefix"
expect_failure 2 "got 'three'" "$netns" up three --prefix "$prefix"
expect_failure 2 "expected the number of hosts" "$netns" up --prefix "$prefix"
expect_failure 2 "bridge name 'abcdefghijklmnbr' would be 16 characters" "$netns" up 2 --prefix abcdefghijklmn
expect_failure 2 "veth name 'abcdefghijklv100' would be 16 characters" "$netns" up 100 --prefix abcdefghijkl
expect_failure 2 "expected a letter then letters, digits or '_'" "$netns" up 2 --prefix "fcs/x"
expect_failure 2 "expected A.B.C" "$netns" up 2 --prefix "$prefix" --subnet 10.1.2.3
expect_failure 2 "300 in '10.300.1' is not 0-255" "$netns" up 2 --prefix "$prefix" --subnet 10.300.1
expect_failure 2 "not a unicast subnet" "$netns" up 2 --prefix "$prefix" --subnet 127.0.0
expect_failure 2 "unknown command 'sideways'" "$netns" sideways
expect_failure 2 "unknown argument '--bogus'" "$netns" up 2 --prefix "$prefix" --bogus
# Not root (nobody, when nobody can read the script): refused before anything is made.
as_nobody=(setpriv --reuid=65534 --regid=65534 --clear-groups)
if command -v setpriv >/dev/null && "${as_nobody[@]}" test -x "$netns"; then
  expect_failure 1 "needs root" "${as_nobody[@]}" "$netns" up 2 --prefix "$prefix"
fi
for ns in "${prefix}1" "${prefix}2"; do
  ! ip netns list | awk '{ print $1 }' | grep -qx "$ns" || fail "a refused up left namespace $ns"
done
note "bad input refused with the reason"
note "passed"
