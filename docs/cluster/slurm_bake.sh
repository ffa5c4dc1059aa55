#!/bin/bash
# Bakes a library of assets on a Slurm cluster: an array of N shards (`boxcast bake LIB/ --shard K/N`,
# K = $SLURM_ARRAY_TASK_ID), then, once every shard has succeeded, one job that joins their indexes
# into PACK/index.json (`boxcast index merge`). LIB/ and PACK/ must be on a file system every node
# mounts at the same path (the index records each asset's absolute path). README.md beside this.
#
#   docs/cluster/slurm_bake.sh LIB/ PACK/ [N]     # on the login node: submits both jobs
#
# Run on the login node (no $SLURM_ARRAY_TASK_ID) it submits itself as the array; each task of the
# array runs it again, and bakes its shard.
#SBATCH --job-name=boxcast-bake
#SBATCH --cpus-per-task=8
#SBATCH --mem=16G
#SBATCH --time=04:00:00
#SBATCH --output=boxcast-bake-%A_%a.log
set -euo pipefail

LIB=${1:?usage: slurm_bake.sh LIB/ PACK/ [N]}
PACK=${2:?usage: slurm_bake.sh LIB/ PACK/ [N]}
N=${3:-16}
BOXCAST=${BOXCAST:-boxcast}  # the binary, on every node's PATH or given by its path
BAKE_FLAGS=${BAKE_FLAGS:-}   # bake's settings for every shard, e.g. "--resolution 512 --representation both"
export BOXCAST BAKE_FLAGS

if [[ -z "${SLURM_ARRAY_TASK_ID:-}" ]]; then
  # The array: task K bakes the files whose place i in the library's sorted list has i % N == K-1.
  array=$(sbatch --parsable --array=1-"$N" "$0" "$LIB" "$PACK" "$N")
  # The merge, after every task of the array succeeded (afterok); a shard that failed leaves it
  # pending (DependencyNeverSatisfied): rerun that task, its packs that baked are up to date.
  indexes=""
  for ((k = 1; k <= N; ++k)); do indexes+=" '$PACK/index.shard-$k-of-$N.json'"; done
  merge=$(sbatch --parsable --dependency=afterok:"$array" --job-name=boxcast-index --cpus-per-task=1 --mem=1G \
    --time=00:10:00 --output=boxcast-index-%j.log \
    --wrap "'$BOXCAST' index merge$indexes -o '$PACK/index.json'")
  echo "submitted the bake array $array (1-$N) and the merge $merge after it"
  exit 0
fi

# One shard, with the cores Slurm gave this task (bake counts the CPUs it may run on).
# shellcheck disable=SC2086  # BAKE_FLAGS is a list of flags
exec "$BOXCAST" bake "$LIB" --shard "$SLURM_ARRAY_TASK_ID/$N" -o "$PACK" $BAKE_FLAGS
