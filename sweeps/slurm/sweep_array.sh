#!/bin/bash
# Run a sweep as a Slurm job array: one shard per array task, then one merge job.
#
# Submit (from the repository root, with `hhc` built: cargo build --release):
#   SWEEP=sweeps/fan_rigid_blade.toml SHARDS=8 OUT=runs/fan sbatch --array=1-8 sweeps/slurm/sweep_array.sh
# then, to join the shards once every task has finished:
#   sbatch --dependency=afterok:<array job id> --wrap "target/release/hhc merge runs/fan/shard_* --out runs/fan/all"
# (or submit both at once with sweeps/slurm/submit.sh).
#
# Each task runs `hhc run --shard K/N` into its own folder, with --resume, so a task that is
# requeued (preempted, node failure: #SBATCH --requeue) continues where it stopped: finished cases
# are kept and every case ends up in exactly one shard's summary. The cases of a task share its
# CPUs: --threads is the task's CPU count and --jobs the cases run at once (default: one case per
# CPU; set JOBS lower for kinds that parallelize inside a case, such as the wake). The CPU count
# and time limit below are defaults: `sbatch --cpus-per-task=2 --time=00:30:00 ...` (or
# submit.sh's CPUS and TIME) override them. The log is appended to, so a requeued task keeps the
# earlier attempt's lines.
#
#SBATCH --job-name=hhc-sweep
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --output=slurm-%A_%a.out
#SBATCH --open-mode=append
set -euo pipefail
: "${SWEEP:?set SWEEP=path/to/sweep.toml}"
: "${SHARDS:?set SHARDS to the array size N (sbatch --array=1-N)}"
: "${OUT:?set OUT to the output folder}"
HHC=${HHC:-target/release/hhc}
K=${SLURM_ARRAY_TASK_ID:?run under sbatch --array=1-$SHARDS}
THREADS=${SLURM_CPUS_PER_TASK:-1}
JOBS=${JOBS:-$THREADS}
mkdir -p "$OUT"
if ! command -v "$HHC" >/dev/null; then
    echo "sweep_array.sh: HHC = '$HHC' is not an executable (cargo build --release, or set HHC)" >&2
    exit 2
fi
echo "sweep_array.sh: task $K of $SHARDS on ${HOSTNAME:-$(uname -n)}, $THREADS CPUs, $JOBS cases at once, $(date -Is)"
# Exit code 1 (the shard ran, some cases failed: they are rows of the summary) lets the merge run;
# any other failure (2 bad input, 127 no binary, 137 killed, ...) is the task's exit code, which
# cancels the merge job.
set +e
"$HHC" run "$SWEEP" --out "$OUT/shard_$K" --shard "$K/$SHARDS" --resume \
    --threads "$THREADS" --jobs "$JOBS" --backend "${HHC_BACKEND:-cpu}"
rc=$?
set -e
if [ "$rc" -eq 1 ]; then exit 0; fi
exit "$rc"
