#!/usr/bin/env bash
# `mpirun -np N pushgn eval` prints the single-process output byte for byte (docs/cluster.md,
# "Evaluation"), for N = 2 and 3, as JSON and as the table; a rank's error stops the job.
# Usage: mpi_eval.sh PUSHGN MPIEXEC (from the source tree: it reads weights/ and tests/data/)
set -euo pipefail
pushgn=$1
mpiexec=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cases=("--json" "--split test --mirror-average" "--json --bf16 --boxes base")
for k in "${!cases[@]}"; do
  read -r -a extra <<< "${cases[$k]}"
  args=(eval --weights weights/pushgn-general-v3.pgnw --data tests/data/regression-general-v2.pgnd "${extra[@]}")
  "$pushgn" "${args[@]}" > "$work/one-$k"
  for n in 2 3; do
    "$mpiexec" --oversubscribe -np "$n" "$pushgn" "${args[@]}" > "$work/ranks$n-$k"
    cmp "$work/one-$k" "$work/ranks$n-$k"
  done
done
# A model trained on 1-5 boxes refuses these 1-10-box scenes: the job stops with the error, no hang.
rc=0
timeout 120 "$mpiexec" --oversubscribe -np 2 "$pushgn" eval --weights weights/pushgn-paper-v2.pgnw \
  --data tests/data/regression-general-v2.pgnd > /dev/null 2> "$work/err" || rc=$?
[ "$rc" -ne 0 ] || { echo "a refused scene passed under MPI" >&2; exit 1; }
[ "$rc" -ne 124 ] || { echo "the job hung after a rank's error" >&2; exit 1; }
grep -q "objects" "$work/err" || { cat "$work/err" >&2; exit 1; }
echo "mpi_eval: identical output for 2 and 3 ranks"
