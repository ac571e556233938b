#!/usr/bin/env bash
# scripts/grid/backends/merge-existing.sh ICGRID MERGED STATS LIST SHARD...:
# the merge job of a Slurm run (backends/slurm.sh), which runs after every
# pass-1 task whatever became of them: merges the shards that exist and
# verify, leaves out the others with a message naming the keyframe (a
# failed task's shard is missing, a damaged one does not verify), writes
# the checksums of the shards merged and of MERGED to LIST (as
# lib/common.sh's merge_record does), and fails only when no shard is left.
set -euo pipefail
icgrid=$1 merged=$2 stats=$3 list=$4
shift 4
good=() left_out=0
for shard in "$@"; do
    name=$(basename "$shard")
    if [[ ! -s $shard ]]; then
        echo "merge: $name is missing (its pass-1 task failed or was cancelled): left out" >&2
        left_out=$((left_out + 1))
    elif ! why=$("$icgrid" cache verify "$shard" 2>&1 >/dev/null); then
        echo "merge: $name does not verify, left out: $why" >&2
        left_out=$((left_out + 1))
    else
        good+=("$shard")
    fi
done
if ((${#good[@]} == 0)); then
    echo "merge: none of the $# shards is there to merge; see the pass-1 logs" >&2
    exit 1
fi
"$icgrid" merge -o "$merged" --stats "$stats" "${good[@]}"
{
    (cd "$(dirname "${good[0]}")" && sha256sum -- "${good[@]##*/}")
    (cd "$(dirname "$merged")" && sha256sum -- "$(basename "$merged")")
} >"$list.tmp.$$"
mv -f "$list.tmp.$$" "$list"
echo "merge: ${#good[@]} of $# shards merged, $left_out left out"
