#!/bin/bash
# Submit a sweep as a job array of SHARDS tasks and a merge job that waits for it:
#   sweeps/slurm/submit.sh SWEEP.toml SHARDS OUT [extra sbatch options for both jobs...]
#   CPUS=2 TIME=00:30:00 sweeps/slurm/submit.sh sweeps/fan_rigid_blade.toml 8 runs/fan --partition=short
# Environment (defaults in brackets): CPUS, the CPUs of each array task [8]; TIME, each task's
# time limit [04:00:00]; HHC, the binary [target/release/hhc]; JOBS, cases at once in a task [one
# per CPU]; HHC_BACKEND [cpu]. A task's CPUs must fit the partition's nodes, or the array pends
# (or is refused under EnforcePartLimits): on 2-CPU nodes give CPUS=2.
# The merge job runs once every task has ended with exit 0 (a task with failed cases still ends
# 0; bad input, a missing binary or a kill does not); if a task fails, Slurm cancels the merge
# (--kill-on-invalid-dep). To redo one shard K and merge again:
#   SWEEP=... SHARDS=N OUT=... sbatch --array=K sweeps/slurm/sweep_array.sh      (resumes shard K)
#   target/release/hhc merge OUT/shard_* --out OUT/all
# The merged summary.csv, report.md and plots are in OUT/all.
set -euo pipefail
usage="usage: submit.sh SWEEP.toml SHARDS OUT [sbatch options...]"
SWEEP=${1:?$usage}
SHARDS=${2:?$usage}
OUT=${3:?$usage}
shift 3
case "$SHARDS" in
    ''|*[!0-9]*|0) echo "submit.sh: SHARDS = '$SHARDS' must be a whole number >= 1" >&2; exit 2 ;;
esac
[ -f "$SWEEP" ] || { echo "submit.sh: sweep file '$SWEEP' not found" >&2; exit 2; }
HHC=${HHC:-target/release/hhc}
command -v "$HHC" >/dev/null || { echo "submit.sh: HHC = '$HHC' is not an executable (cargo build --release, or set HHC)" >&2; exit 2; }
CPUS=${CPUS:-8}
TIME=${TIME:-04:00:00}
array=$(SWEEP="$SWEEP" SHARDS="$SHARDS" OUT="$OUT" HHC="$HHC" \
    sbatch --parsable --array="1-$SHARDS" --cpus-per-task="$CPUS" --time="$TIME" "$@" \
    "$(dirname "$0")/sweep_array.sh")
array=${array%%;*}
shards=$(for k in $(seq 1 "$SHARDS"); do printf '%s ' "$OUT/shard_$k"; done)
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
    --job-name=hhc-merge --time=00:30:00 "$@" \
    --wrap "$HHC merge $shards--out $OUT/all")
merge=${merge%%;*}
echo "array job $array (shards 1-$SHARDS, $CPUS CPUs and $TIME each), merge job $merge -> $OUT/all"
