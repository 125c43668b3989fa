#!/usr/bin/env bash
# One `qcar sweep` study on a Slurm cluster: a job array, one shard per task, and a merge job
# that runs when every task has ended (afterany: a shard that stopped early still leaves its
# rows, and the merge says which runs are missing; rerun the array and merge again).
#
# Submit from a login node (the script submits itself as the array, then the merge):
#
#     SHARDS=16 EXPERIMENT=experiments/sweep_kb_tradeoff.toml \
#     VARY="controller.kb=-15000:-1000:57 road.class=B,C,D" OUTPUT=$SCRATCH/kb_study \
#         bash deploy/slurm/sweep.sbatch
#
# Inside the array, Slurm sets SLURM_ARRAY_TASK_ID (the shard, from 0) and SLURM_ARRAY_TASK_COUNT;
# each task writes $OUTPUT/shard-I/ and the merge job $OUTPUT/merged/. Settings, from the
# environment: SHARDS (default 8), EXPERIMENT, VARY (space-separated NAME=SPEC), OUTPUT,
# SWEEP_ARGS (more `qcar sweep` flags, e.g. "--design lhs --samples 10000 --seed 7"),
# QCAR (the qcar binary, default qcar on PATH). A task uses the CPUs Slurm gives it (--jobs).
#
#SBATCH --job-name=qcar-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=qcar-sweep-%A_%a.log

set -euo pipefail

QCAR=${QCAR:-qcar}
SHARDS=${SHARDS:-8}
: "${EXPERIMENT:?set EXPERIMENT to the experiment file}"
: "${VARY:?set VARY to the NAME=SPEC arguments, space-separated}"
: "${OUTPUT:?set OUTPUT to the study folder (on a file system every node sees)}"
SWEEP_ARGS=${SWEEP_ARGS:-}

vary_flags=()
for spec in $VARY; do
    vary_flags+=(--vary "$spec")
done
# shellcheck disable=SC2206 # SWEEP_ARGS is a list of words on purpose
extra=($SWEEP_ARGS)

if [ "${QCAR_SWEEP_MERGE:-}" = 1 ]; then
    # The merge job: every shard's folder into one table.
    count=${SHARDS}
    folders=()
    for ((i = 0; i < count; i++)); do
        [ -d "$OUTPUT/shard-$i" ] && folders+=("$OUTPUT/shard-$i")
    done
    exec "$QCAR" sweep-merge "${folders[@]}" --output "$OUTPUT/merged"
elif [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
    # One task of the array: its shard.
    count=${SLURM_ARRAY_TASK_COUNT:-$SHARDS}
    shard=$SLURM_ARRAY_TASK_ID
    exec "$QCAR" sweep "$EXPERIMENT" "${vary_flags[@]}" "${extra[@]}" \
        --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$shard/$count" --output "$OUTPUT/shard-$shard"
else
    # On the login node: submit the array, then the merge after it.
    mkdir -p "$OUTPUT"
    array=$(sbatch --parsable --array="0-$((SHARDS - 1))" --export=ALL "$0")
    array=${array%%;*}
    merge=$(sbatch --parsable --dependency="afterany:$array" --cpus-per-task=1 \
        --job-name=qcar-sweep-merge --export=ALL,QCAR_SWEEP_MERGE=1 "$0")
    echo "qcar sweep: array job $array ($SHARDS shards), merge job ${merge%%;*} into $OUTPUT/merged"
fi
