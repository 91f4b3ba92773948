#!/usr/bin/env bash
# A campaign on a Slurm cluster (docs/CAMPAIGNS.md): a job array with one shard per task, then a merge
# job that runs once every task has succeeded (afterok). The merged output is what one process writes.
#
#   deploy/slurm-campaign.sh --campaign FILE --runs N --seed S --shards K --out DIR
#                            [--cpus-per-task C] [--bin DIR] [--wait] [-- SBATCH_ARGS...]
#
# Shard i goes to DIR/shards/i, Slurm's logs to DIR/slurm/. FILE, DIR and --bin (default: build/bin
# of this checkout) must be at the same path on every node (a shared file system). --wait returns
# when the merge job ends: 0 if it completed, 1 if it failed or was cancelled (a shard failed).
# Prints the array's and the merge's job ids.
set -euo pipefail

usage() {
  sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
fail() {
  echo "slurm-campaign: $*" >&2
  exit 2
}

# Inside a job: `task shard|merge BIN CAMPAIGN RUNS SEED SHARDS OUT` (sbatch runs this script so).
if [[ ${1:-} == task ]]; then
  what=$2 bin=$3 campaign=$4 runs=$5 seed=$6 shards=$7 out=$8
  if [[ $what == shard ]]; then
    i=${SLURM_ARRAY_TASK_ID:?not run as a Slurm array task}
    exec "$bin/fcs-campaign" --campaign "$campaign" --runs "$runs" --seed "$seed" --shard "$i/$shards" \
      --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$out/shards/$i" --quiet --no-plots
  fi
  dirs=()
  for ((i = 0; i < shards; i++)); do dirs+=("$out/shards/$i"); done
  exec "$bin/fcs-campaign" merge "${dirs[@]}" --out "$out" --quiet
fi

campaign='' runs='' seed='' shards='' out='' cpus=1 wait=0
bin=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build/bin
extra=()
while [[ $# -gt 0 ]]; do
  case $1 in
  --campaign) campaign=${2:?}; shift 2 ;;
  --runs) runs=${2:?}; shift 2 ;;
  --seed) seed=${2:?}; shift 2 ;;
  --shards) shards=${2:?}; shift 2 ;;
  --out) out=${2:?}; shift 2 ;;
  --cpus-per-task) cpus=${2:?}; shift 2 ;;
  --bin) bin=${2:?}; shift 2 ;;
  --wait) wait=1; shift ;;
  --) shift; extra=("$@"); break ;;
  -h | --help) usage ;;
  *) fail "unknown argument '$1' (see --help)" ;;
  esac
done
[[ -n $campaign && -n $runs && -n $seed && -n $shards && -n $out ]] ||
  fail "--campaign, --runs, --seed, --shards and --out are required"
for n in runs seed shards cpus; do
  [[ ${!n} =~ ^[0-9]+$ ]] || fail "--${n/cpus/cpus-per-task}: expected a whole number, got '${!n}'"
done
((shards >= 1 && shards <= runs)) || fail "--shards: expected 1 to --runs ($runs), got $shards"
((cpus >= 1)) || fail "--cpus-per-task: expected at least 1"
[[ -f $campaign ]] || fail "--campaign: no file $campaign"
[[ -x $bin/fcs-campaign ]] || fail "--bin: no fcs-campaign in $bin (build it: cmake --build build --target fcs-campaign)"
{ command -v sbatch && command -v scontrol; } >/dev/null || fail "sbatch and scontrol are not on PATH (a Slurm client is needed)"

campaign=$(realpath "$campaign")
bin=$(realpath "$bin")
mkdir -p "$out/slurm"
out=$(realpath "$out")
self=$(realpath "${BASH_SOURCE[0]}")
args=("$bin" "$campaign" "$runs" "$seed" "$shards" "$out")
name=fcs-campaign-$(basename "$campaign" .yaml)

array=$(sbatch --parsable --job-name="$name" --array="0-$((shards - 1))" --cpus-per-task="$cpus" \
  --output="$out/slurm/shard-%a.log" "${extra[@]}" "$self" task shard "${args[@]}")
array=${array%%;*}
merge_args=(--parsable --job-name="$name-merge" --dependency="afterok:$array" --kill-on-invalid-dep=yes
  --output="$out/slurm/merge.log")
merge=$(sbatch "${merge_args[@]}" "${extra[@]}" "$self" task merge "${args[@]}")
merge=${merge%%;*}
echo "array $array ($shards shards), merge $merge -> $out"
((wait)) || exit 0
# The merge job's state, polled each second (sbatch --wait returns 0 for a job cancelled because a
# shard failed, and sleeps up to 10 s between its own polls).
while :; do
  state=$(scontrol show job "$merge" -o 2>/dev/null | grep -o 'JobState=[A-Z_]*' || true)
  case ${state#JobState=} in
  COMPLETED) exit 0 ;;
  PENDING | CONFIGURING | RUNNING | COMPLETING | SUSPENDED | REQUEUED | RESIZING) sleep 1 ;;
  *)
    echo "slurm-campaign: the merge job $merge ended ${state:-in an unknown state} (logs: $out/slurm/)" >&2
    exit 1
    ;;
  esac
done
