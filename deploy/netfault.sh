#!/usr/bin/env bash
# deploy/netfault.sh: network faults on one network namespace's veth, with nftables inside that
# namespace (docs/DEPLOY.md). No netem needed.
#   netfault.sh loss NS PERCENT [in|out|both]   drop PERCENT % (0-100) of the packets on the way
#                                               in, out, or both (default): each packet that
#                                               crosses the veth in a faulted direction is dropped
#                                               with that probability, independently
#   netfault.sh partition NS                    drop every packet to and from the veth
#   netfault.sh heal NS                         remove the fault
#   netfault.sh show NS                         print the fault in place
# Only the namespace's veth interfaces are faulted, never lo: processes inside the namespace still
# talk to each other. The rules live in their own table, inet fcs_netfault (IPv4 and IPv6), so heal
# removes ours only; a new loss or partition replaces the previous one atomically. ARP is not IP
# and is not dropped. Every command prints the resulting state, one line:
#   NS none | NS loss PERCENT DIRECTION IFACE[,IFACE...] | NS partition IFACE[,IFACE...]
# Needs root and nft (Debian nftables). Exit status: 0 done; 1 the namespace or nft failed; 2 bad usage.
set -euo pipefail

readonly table=(inet fcs_netfault)

# shellcheck source=script-lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/script-lib.sh"
usage() { header_usage; }

[[ $# -gt 0 ]] || { usage >&2; die 2 "expected a command: loss, partition, heal or show"; }
cmd=$1
shift
case $cmd in
  -h | --help) usage; exit 0 ;;
  loss) [[ $# -eq 2 || $# -eq 3 ]] || die 2 "usage: netfault.sh loss NS PERCENT [in|out|both]" ;;
  partition | heal | show) [[ $# -eq 1 ]] || die 2 "usage: netfault.sh $cmd NS" ;;
  *) usage >&2; die 2 "unknown command '$cmd' (expected loss, partition, heal or show)" ;;
esac
ns=$1
percent="" direction=both
if [[ $cmd == loss ]]; then
  percent=$2
  direction=${3:-both}
  [[ $percent =~ ^[0-9]+$ && $((10#$percent)) -le 100 ]] ||
    die 2 "loss: PERCENT must be a whole number from 0 to 100, got '$percent'"
  percent=$((10#$percent))
  [[ $direction == in || $direction == out || $direction == both ]] ||
    die 2 "loss: direction must be in, out or both, got '$direction'"
fi

[[ $(id -u) -eq 0 ]] || die 1 "$cmd needs root (nftables in another network namespace)"
command -v ip >/dev/null || die 1 "ip not found: install iproute2 (deploy/install-deps.sh)"
command -v nft >/dev/null || die 1 "nft not found: install nftables (deploy/install-deps.sh)"
ip netns list | awk -v ns="$ns" '$1 == ns { found = 1 } END { exit !found }' ||
  die 1 "no network namespace '$ns' (ip netns list; deploy/netns.sh up makes them)"

in_ns() { ip netns exec "$ns" "$@"; }

# The namespace's veth interfaces (deploy/netns.sh makes one, eth0).
mapfile -t veths < <(ip -n "$ns" -o link show type veth | awk -F': ' '{ sub(/@.*/, "", $2); print $2 }')
[[ ${#veths[@]} -gt 0 ]] || die 1 "namespace '$ns' has no veth interface to fault"
ifaces=$(IFS=,; echo "${veths[*]}")
# nft's anonymous set of interface names: { "eth0", "eth1" }
ifname_set="{ $(printf '"%s", ' "${veths[@]}" | sed 's/, $//') }"

# The fault in place, from the table's comment (written below with the rules): "loss 50 both",
# "partition", or nothing.
current() {
  local listing
  if ! listing=$(in_ns nft list table "${table[@]}" 2>/dev/null); then
    echo "$ns none"
    return
  fi
  local what
  what=$(sed -n 's/^[[:space:]]*comment "fcs-netfault \(.*\)"$/\1/p; T; q' <<<"$listing")
  [[ -n $what ]] || what="unknown (table ${table[*]} exists without our comment)"
  echo "$ns $what"
}

# Replaces our table in one transaction: a fault never lapses between the old and the new rules.
# The chains hook before conntrack (raw priority), so a dropped packet leaves no state behind.
apply() {
  local description=$1 input_rule=$2 output_rule=$3
  in_ns nft -f - <<EOF
table ${table[*]} {}
delete table ${table[*]}
table ${table[*]} {
  comment "fcs-netfault $description"
  chain input {
    type filter hook input priority raw; policy accept;
    $input_rule
  }
  chain output {
    type filter hook output priority raw; policy accept;
    $output_rule
  }
}
EOF
}

case $cmd in
  loss)
    drop="numgen random mod 100 < $percent drop"
    input_rule="" output_rule=""
    [[ $direction == out ]] || input_rule="iifname $ifname_set $drop"
    [[ $direction == in ]] || output_rule="oifname $ifname_set $drop"
    apply "loss $percent $direction $ifaces" "$input_rule" "$output_rule" ||
      die 1 "nft refused the loss rules in namespace '$ns'"
    ;;
  partition)
    apply "partition $ifaces" "iifname $ifname_set drop" "oifname $ifname_set drop" ||
      die 1 "nft refused the partition rules in namespace '$ns'"
    ;;
  heal)
    if in_ns nft list table "${table[@]}" >/dev/null 2>&1; then
      in_ns nft delete table "${table[@]}" || die 1 "nft could not delete table ${table[*]} in namespace '$ns'"
    fi
    ;;
  show) ;;
esac
current
