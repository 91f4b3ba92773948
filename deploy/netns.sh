#!/usr/bin/env bash
# deploy/netns.sh: a few "hosts" on one machine, as network namespaces on a Linux bridge (docs/DEPLOY.md).
#   netns.sh up N [--prefix P] [--subnet A.B.C]
#   netns.sh down [--prefix P]
# up makes namespaces P1..PN (default prefix fcs), each with loopback up and a veth (eth0 inside,
# Pv<i> in the root namespace) on the bridge Pbr in the root namespace. Host i has A.B.C.i/24
# (default subnet 10.210.0), the bridge A.B.C.254/24, and multicast goes out eth0. It checks that
# P1 and every other namespace reach each other (a ping each) and prints one line per host,
# "NAME ADDRESS"; on any failure it removes what it made. Run a program on a host with `ip netns exec P1 PROGRAM ...`.
# down removes the namespaces, veths and bridge of prefix P that up made (and the iptables rule up
# may have added); nothing there is fine. What up made is recorded in /run/fcs-netns/P.state.
# Needs root. Exit status: 0 done; 1 a system command failed or something is in the way; 2 bad usage.
set -euo pipefail

readonly state_dir=/run/fcs-netns
readonly max_hosts=253   # .1 to .253: .254 is the bridge, .255 the broadcast address
readonly ifname_max=15   # Linux interface names: IFNAMSIZ 16 with the terminating NUL

# shellcheck source=script-lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/script-lib.sh"
usage() { header_usage; }

[[ $# -gt 0 ]] || { usage >&2; die 2 "expected a command: up or down"; }
cmd=$1
shift
case $cmd in
  -h | --help) usage; exit 0 ;;
  up | down) ;;
  *) usage >&2; die 2 "unknown command '$cmd' (expected up or down)" ;;
esac

hosts="" prefix=fcs subnet=10.210.0
if [[ $cmd == up ]]; then
  [[ $# -gt 0 && $1 != -* ]] || die 2 "up: expected the number of hosts N (1-$max_hosts)"
  hosts=$1
  shift
fi
while [[ $# -gt 0 ]]; do
  case $1 in
    --prefix) [[ $# -ge 2 ]] || die 2 "--prefix: expected a value"; prefix=$2; shift 2 ;;
    --subnet)
      [[ $cmd == up ]] || die 2 "down: --subnet is not an option of down (the subnet is in the state file)"
      [[ $# -ge 2 ]] || die 2 "--subnet: expected a value"
      subnet=$2
      shift 2
      ;;
    -h | --help) usage; exit 0 ;;
    *) die 2 "$cmd: unknown argument '$1'" ;;
  esac
done

[[ $prefix =~ ^[A-Za-z][A-Za-z0-9_]*$ ]] ||
  die 2 "--prefix: expected a letter then letters, digits or '_', got '$prefix'"
bridge=${prefix}br
[[ ${#bridge} -le $ifname_max ]] ||
  die 2 "--prefix '$prefix' too long: the bridge name '$bridge' would be ${#bridge} characters (Linux allows $ifname_max)"
# up: the arguments.
if [[ $cmd == up ]]; then
  [[ $hosts =~ ^[1-9][0-9]*$ && $hosts -le $max_hosts ]] ||
    die 2 "up: N must be a whole number from 1 to $max_hosts, got '$hosts'"
  longest=${prefix}v$hosts
  [[ ${#longest} -le $ifname_max ]] ||
    die 2 "--prefix '$prefix' too long for $hosts hosts: the veth name '$longest' would be ${#longest} characters (Linux allows $ifname_max)"
  [[ $subnet =~ ^([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})$ ]] ||
    die 2 "--subnet: expected A.B.C (the first three numbers of a /24), got '$subnet'"
  for octet in "${BASH_REMATCH[@]:1}"; do
    [[ $((10#$octet)) -le 255 ]] || die 2 "--subnet: $octet in '$subnet' is not 0-255"
  done
  first_octet=$((10#${BASH_REMATCH[1]}))
  [[ $first_octet -ne 0 && $first_octet -ne 127 && $first_octet -lt 224 ]] ||
    die 2 "--subnet: '$subnet' is not a unicast subnet (first number 0, 127 or 224 and up)"
  subnet=$((10#${BASH_REMATCH[1]})).$((10#${BASH_REMATCH[2]})).$((10#${BASH_REMATCH[3]}))
fi
[[ $(id -u) -eq 0 ]] || die 1 "$cmd needs root (network namespaces, links and bridges)"
command -v ip >/dev/null || die 1 "ip not found: install iproute2 (deploy/install-deps.sh)"

state_file=$state_dir/$prefix.state
mkdir -p "$state_dir"
# One netns.sh at a time: a concurrent up and down would leave half of each, and two ups could
# both find a name or subnet free. The lock is on the state directory, so it leaves no file.
exec 9<"$state_dir"
flock -w 60 9 || die 1 "another deploy/netns.sh held $state_dir for 60 s"

host_veth() { echo "${prefix}v$1"; }
ns_exists() { ip netns list | awk -v ns="$1" '$1 == ns { found = 1 } END { exit !found }'; }
link_exists() { ip link show "$1" >/dev/null 2>&1; }
# The kernel removes a deleted namespace's veth pair asynchronously: the link may go between the
# look and the delete. Gone is what counts.
remove_link() {
  if link_exists "$1" && ! ip link del "$1" 2>/dev/null && link_exists "$1"; then
    die 1 "cannot delete interface $1"
  fi
}

# The iptables rule that lets bridged traffic through a FORWARD chain which would drop it.
iptables_rule=(FORWARD -i "$bridge" -o "$bridge" -m comment --comment "fcs-netns $bridge" -j ACCEPT)

# Removes what the state file says up made, whatever part of it exists. Idempotent.
teardown() {
  local n=0 ipt=0 i ns pids key value
  while IFS='=' read -r key value; do
    case $key in
      hosts) n=$value ;;
      iptables) ipt=$value ;;
    esac
  done <"$state_file"
  [[ $n =~ ^[0-9]+$ ]] || die 1 "$state_file: 'hosts' is '$n', expected a number: remove the namespaces by hand"
  for ((i = 1; i <= n; i++)); do
    ns=$prefix$i
    if ns_exists "$ns"; then
      pids=$(ip netns pids "$ns" 2>/dev/null | tr '\n' ' ')
      [[ -z $pids ]] || say "warning: processes still in $ns (pids ${pids% }): they are left without a network"
      ip netns del "$ns"
    fi
    # Deleting a namespace deletes its end of the veth and so the pair, unless a process still
    # holds the namespace: then the root end is removed here.
    remove_link "$(host_veth "$i")"
  done
  remove_link "$bridge"
  if [[ $ipt == 1 ]] && command -v iptables >/dev/null; then
    while iptables -w -D "${iptables_rule[@]}" 2>/dev/null; do :; done
  fi
  rm -f "$state_file"
  if [[ $n -gt 1 ]]; then say "removed ${prefix}1..$prefix$n and $bridge"; else say "removed ${prefix}1 and $bridge"; fi
}

if [[ $cmd == down ]]; then
  if [[ ! -f $state_file ]]; then
    if link_exists "$bridge"; then
      die 1 "$bridge exists but $state_file does not: not made by deploy/netns.sh up, not touching it"
    fi
    say "nothing to remove for prefix '$prefix'"
    exit 0
  fi
  teardown
  exit 0
fi

# --- up: what is in the way, before making anything.
[[ ! -f $state_file ]] ||
  die 1 "prefix '$prefix' is already up ($state_file): deploy/netns.sh down --prefix $prefix first"
for ((i = 1; i <= hosts; i++)); do
  ! ns_exists "$prefix$i" || die 1 "namespace $prefix$i already exists: choose another --prefix"
  ! link_exists "$(host_veth "$i")" ||
    die 1 "interface $(host_veth "$i") already exists in the root namespace: choose another --prefix"
done
! link_exists "$bridge" || die 1 "interface $bridge already exists: choose another --prefix"
in_use=$(ip -4 -o addr show to "$subnet.0/24" | awk 'NR == 1 { print $2 " (" $4 ")" }')
[[ -z $in_use ]] || die 1 "subnet $subnet.0/24 already in use in the root namespace on $in_use: choose another --subnet"
route=$(ip -4 route show exact "$subnet.0/24" | awk 'NR == 1')
[[ -z $route ]] || die 1 "subnet $subnet.0/24 already routed in the root namespace ($route): choose another --subnet"

# From here on, a failure removes what was made.
iptables_added=0
write_state() { printf 'hosts=%s\nsubnet=%s\niptables=%s\n' "$hosts" "$subnet" "$iptables_added" >"$state_file"; }
write_state
on_error() {
  local code=$?
  trap - ERR
  say "up failed (exit $code): removing what was made"
  teardown
  exit 1
}
trap on_error ERR
set -o errtrace

ip link add "$bridge" type bridge
# No multicast snooping: without an IGMP querier on the bridge, snooping can stop forwarding a
# group to ports after their memberships age out; DDS discovery and user data use multicast.
ip link set "$bridge" type bridge mcast_snooping 0
ip addr add "$subnet.254/24" dev "$bridge"
ip link set "$bridge" up

# br_netfilter (built in or loaded) passes bridged IPv4 frames through the root namespace's
# FORWARD hooks: an iptables FORWARD chain that drops by default (Docker's) would drop them.
if [[ -e /proc/sys/net/bridge/bridge-nf-call-iptables && $(cat /proc/sys/net/bridge/bridge-nf-call-iptables) == 1 ]] &&
  command -v iptables >/dev/null && [[ $(iptables -w -S FORWARD 2>/dev/null) != "-P FORWARD ACCEPT" ]]; then
  iptables -w -I "${iptables_rule[@]}"
  iptables_added=1
  write_state
  say "br_netfilter is on and iptables FORWARD filters: added '${iptables_rule[*]}'"
fi

for ((i = 1; i <= hosts; i++)); do
  ns=$prefix$i
  veth=$(host_veth "$i")
  ip netns add "$ns"
  ip -n "$ns" link set lo up
  # The namespace's end is created inside it, so it can be eth0 in every namespace.
  ip link add "$veth" type veth peer name eth0 netns "$ns"
  ip link set "$veth" master "$bridge"
  ip link set "$veth" up
  ip -n "$ns" addr add "$subnet.$i/24" dev eth0
  ip -n "$ns" link set eth0 up
  # Multicast (224.0.0.0/4) out of eth0: the namespace has no default route, and a multicast send
  # without a route fails with ENETUNREACH.
  ip -n "$ns" route add 224.0.0.0/4 dev eth0
done

# P1 pings every other namespace across the bridge: each round trip crosses the bridge both ways
# between two of its ports, the path every pair of hosts takes (N - 1 pings, not N^2). Not the
# bridge's own address: that is the root namespace's INPUT chain, not what the hosts need. A miss
# is tried again with three more: right after making a few hundred links, the kernel can be slow.
reaches() {
  ip netns exec "${prefix}1" ping -q -n -c 1 -W 2 "$1" >/dev/null 2>&1 ||
    ip netns exec "${prefix}1" ping -q -n -c 3 -i 0.5 -W 3 "$1" >/dev/null 2>&1
}
if command -v ping >/dev/null; then
  for ((j = 2; j <= hosts; j++)); do
    if ! reaches "$subnet.$j"; then
      say "${prefix}1 and $prefix$j ($subnet.$j) cannot reach each other across $bridge: something in the root namespace drops bridged traffic (br_netfilter: see 'nft list ruleset' or 'iptables -S FORWARD'; accept iifname $bridge oifname $bridge)"
      false
    fi
  done
else
  say "ping not found (iputils-ping): connectivity between the namespaces not checked"
fi
trap - ERR

for ((i = 1; i <= hosts; i++)); do echo "$prefix$i $subnet.$i"; done
