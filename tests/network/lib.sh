# shellcheck shell=bash disable=SC2034 # the variables are for the tests that source this
# Shared by the network tests (sourced). Environment from tests/network/CMakeLists.txt:
# FCS_SOURCE_DIR (the repository). Each test makes its own namespaces with the prefix fcsn<pid>
# and removes them on exit, whatever the outcome; it touches no other namespace.
: "${FCS_SOURCE_DIR:?}"
netns=$FCS_SOURCE_DIR/deploy/netns.sh
netfault=$FCS_SOURCE_DIR/deploy/netfault.sh
harness_tag=net harness_kill_signal=KILL
source "$FCS_SOURCE_DIR/tests/harness.sh"
prefix=fcsn$$
extra_namespaces=()  # made by the test itself, not by netns.sh
used_prefixes=()     # every prefix given to netns_up, taken down on exit
remove_namespaces() {
  local ns p
  for ns in "${extra_namespaces[@]+"${extra_namespaces[@]}"}"; do ip netns del "$ns" 2>/dev/null; done
  for p in "${used_prefixes[@]+"${used_prefixes[@]}"}"; do "$netns" down --prefix "$p" >/dev/null 2>&1; done
}
cleanup_steps+=(remove_namespaces)

# Namespaces of a test that was killed outright (a ctest timeout: SIGKILL, no trap runs): prefixes
# fcsn<pid> whose process is gone.
remove_stale_prefixes() {
  local f p pid
  for f in /run/fcs-netns/fcsn*.state; do
    [[ -f $f ]] || continue
    p=$(basename "$f" .state)
    [[ $p =~ ^fcsn([0-9]+)$ ]] || continue
    pid=${BASH_REMATCH[1]}
    if ! kill -0 "$pid" 2>/dev/null; then
      note "removing $p, left by test process $pid, which is gone"
      "$netns" down --prefix "$p" >/dev/null 2>&1
    fi
  done
}

require_root() {
  [[ $(id -u) -eq 0 ]] || skip "needs root (network namespaces)"
  local probe=fcsn$$probe
  ip netns add "$probe" 2>/dev/null || skip "cannot make a network namespace here (no CAP_SYS_ADMIN/CAP_NET_ADMIN?)"
  ip netns del "$probe"
  remove_stale_prefixes
}
# netns_up PREFIX ARGS...: deploy/netns.sh up ARGS --prefix PREFIX, remembered for the cleanup.
netns_up() {
  local p=$1
  shift
  used_prefixes+=("$p")
  "$netns" up "$@" --prefix "$p"
}
require_command() { command -v "$1" >/dev/null || fail "$1 not found: install $2 (deploy/install-deps.sh)"; }

# A /24 in 10.211.0.0/16 that nothing in the root namespace uses, from a start that depends on the
# pid, so that tests of different processes rarely try the same one. Prints A.B.C.
free_subnet() {
  local k c
  for ((k = 0; k < 200; k++)); do
    c=$((($$ + k) % 200 + 20))
    if [[ -z $(ip -4 -o addr show to "10.211.$c.0/24") && -z $(ip -4 route show exact "10.211.$c.0/24") ]]; then
      echo "10.211.$c"
      return 0
    fi
  done
  fail "no free /24 in 10.211.20-219"
}

# ping_loss NS ADDRESS [COUNT]: a ping flood, COUNT (200) echo requests 2 ms apart (root may); sets loss to
# the percentage of requests without a reply. -W 1: after the last request, wait 1 s for replies.
# Not in $(...): a failure must end the test itself.
ping_loss() {
  local ns=$1 address=$2 count=${3:-200} summary sent received
  summary=$(ip netns exec "$ns" ping -n -i 0.002 -c "$count" -q -W 1 "$address" 2>&1 | grep 'packets transmitted')
  [[ $summary =~ ^([0-9]+)\ packets\ transmitted,\ ([0-9]+)\ received ]] ||
    fail "ping from $ns to $address printed no summary: '$summary'"
  sent=${BASH_REMATCH[1]} received=${BASH_REMATCH[2]}
  [[ $sent -eq $count ]] || fail "ping from $ns sent $sent of $count requests"
  loss=$(awk -v s="$sent" -v r="$received" 'BEGIN { printf "%.1f", 100 * (s - r) / s }')
}

# assert_between NAME VALUE MIN MAX (floating point)
assert_between() {
  awk -v v="$2" -v lo="$3" -v hi="$4" 'BEGIN { exit !(v >= lo && v <= hi) }' || fail "$1 = $2, expected $3 to $4"
}

# expect_failure CODE MESSAGE_PART command...: the command exits CODE (any non-zero for '!') and
# its stderr names MESSAGE_PART.
expect_failure() {
  local code=$1 part=$2 got
  shift 2
  "$@" >"$work/stdout" 2>"$work/stderr"
  got=$?
  if [[ $code == '!' ]]; then
    [[ $got -ne 0 ]] || fail "'$*' exited 0, expected a failure"
  else
    [[ $got -eq $code ]] || fail "'$*' exited $got, expected $code; stderr: $(cat "$work/stderr")"
  fi
  grep -qF -- "$part" "$work/stderr" || fail "'$*': stderr does not name '$part': $(cat "$work/stderr")"
}
