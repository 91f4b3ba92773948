#!/usr/bin/env bash
# deploy/slurm-campaign.sh on a one-node Slurm cluster this test starts itself (its own munged, slurmctld
# and slurmd, config and ports in a scratch directory, stopped at the end): the job array's shards
# merged by the dependent job equal a single-process campaign byte for byte.
set -euo pipefail

src=${FCS_SOURCE_DIR:?FCS_SOURCE_DIR is not set}
bin=${FCS_BIN_DIR:?FCS_BIN_DIR is not set}
tmp=$(mktemp -d)
export SLURM_CONF=$tmp/slurm/slurm.conf

stop() {  # the daemons this test started, by their pid files
  for p in "$tmp"/slurm/slurmd.pid "$tmp"/slurm/slurmctld.pid "$tmp"/munge/munged.pid; do
    if [[ -s $p ]]; then kill "$(cat "$p")" 2>/dev/null || true; fi
  done
  sleep 0.5
  rm -rf "$tmp"
}
trap stop EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$tmp"/slurm/log/*.log "$tmp"/out/slurm/*.log; do
    [[ -f $f ]] && { echo "--- $f" >&2; tail -n 20 "$f" >&2; }
  done
  exit 1
}
for exe in munged slurmctld slurmd sbatch sinfo; do
  command -v $exe >/dev/null || fail "$exe is not installed (deploy/install-deps.sh installs slurm-wlm and munge)"
done

# munge: a private key and socket.
mkdir -p "$tmp/munge" "$tmp/slurm/state" "$tmp/slurm/spool" "$tmp/slurm/log"
chmod 700 "$tmp/munge"
head -c 1024 /dev/urandom >"$tmp/munge/munge.key"
chmod 400 "$tmp/munge/munge.key"
munged --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.sock" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/slurm/log/munged.log" --seed-file="$tmp/munge/seed" ||
  fail "munged did not start"

# Two free ports on loopback.
port=$((20000 + ($$ % 20000)))
while ss -ltnH | grep -qE ":($port|$((port + 1)))\b"; do port=$((port + 2)); done
node=$(hostname)
cat >"$SLURM_CONF" <<EOF
ClusterName=fcs-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.sock
CredType=cred/munge
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
StateSaveLocation=$tmp/slurm/state
SlurmdSpoolDir=$tmp/slurm/spool
SlurmctldPidFile=$tmp/slurm/slurmctld.pid
SlurmdPidFile=$tmp/slurm/slurmd.pid
SlurmctldLogFile=$tmp/slurm/log/slurmctld.log
SlurmdLogFile=$tmp/slurm/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=fcs Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" -N "$node" || fail "slurmd did not start"
for _ in $(seq 1 100); do
  [[ $(sinfo -h -o %t 2>/dev/null) == idle ]] && break
  sleep 0.2
done
[[ $(sinfo -h -o %t) == idle ]] || fail "the node is not idle: $(sinfo -h -o %t)"

cp -r "$src/config" "$tmp/config"
cp "$src"/tests/campaign/campaigns/*.yaml "$tmp/config/campaigns/"
ci=$tmp/config/campaigns/ci-deadzone.yaml

echo "== 4 array tasks and a dependent merge"
bash "$src/deploy/slurm-campaign.sh" --campaign "$ci" --runs 24 --seed 11 --shards 4 --out "$tmp/out" \
  --bin "$bin" --wait || fail "the Slurm campaign failed"
for i in 0 1 2 3; do
  [[ -f $tmp/out/shards/$i/shard.json ]] || fail "array task $i wrote no shard"
done
"$bin/fcs-campaign" --campaign "$ci" --runs 24 --seed 11 --threads 2 --out "$tmp/one" --quiet --no-plots
for f in runs.csv envelope.csv shard.json summary.json; do
  cmp -s "$tmp/out/$f" "$tmp/one/$f" || fail "$f of the Slurm campaign differs from the single process's"
done
diff -r "$tmp/out/worst" "$tmp/one/worst" >/dev/null || fail "worst/ differs"
[[ -s $tmp/out/plots/rms-histograms.png ]] || fail "the merge job drew no plots"

echo "== a failed shard: the merge job does not run"
# An fcs-campaign that fails every shard, and leaves a mark where a merge would run it.
mkdir -p "$tmp/failing"
# shellcheck disable=SC2016  # $1 is the fake's argument
printf '#!/bin/sh\n[ "$1" = merge ] && touch "%s/merged"\nexit 3\n' "$tmp/failing" >"$tmp/failing/fcs-campaign"
chmod +x "$tmp/failing/fcs-campaign"
set +e
bash "$src/deploy/slurm-campaign.sh" --campaign "$ci" --runs 4 --seed 1 --shards 2 --out "$tmp/broken" \
  --bin "$tmp/failing" --wait >/dev/null 2>&1
rc=$?
set -e
[[ $rc -ne 0 && ! -e $tmp/failing/merged ]] || fail "the merge ran after its shards failed (exit $rc)"

echo "== bad arguments exit 2"
set +e
out=$(bash "$src/deploy/slurm-campaign.sh" --campaign "$ci" --runs 4 --seed 1 --shards 5 --out "$tmp/bad" 2>&1)
rc=$?
set -e
[[ $rc -eq 2 && $out == *"--shards: expected 1 to --runs (4), got 5"* ]] || fail "5 shards of 4 runs: exit $rc, '$out'"
echo PASS
