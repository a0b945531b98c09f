#!/usr/bin/env bash
# `mpirun -np N pushgn datagen` writes the bytes of the single-process run (docs/cluster.md), for
# N = 2 and 3 and box-only and v4 settings, and an interrupted MPI run resumes to them too.
# Usage: mpi_datagen.sh PUSHGN MPIEXEC
set -euo pipefail
pushgn=$1
mpiexec=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# CI runs as root; Open MPI refuses root unless told twice.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
run_ranks() { "$mpiexec" --oversubscribe -np "$1" "$pushgn" datagen "${@:2}" --threads 1 > /dev/null; }

common=(--scenes 7 --pushes 15 --seed 5 --objects 1-6)
v4=(--scenes 5 --pushes 12 --seed 41 --objects 1-8 --cylinders 0.4 --lying 0.4 --settle-time 3 --resettle-time 10
    --dr-object-friction log:0.2:1.0 --dr-object-density log:100:3000)
"$pushgn" datagen --out "$work/one.pgnd" "${common[@]}" --threads 2 > /dev/null
"$pushgn" datagen --out "$work/one-v4.pgnd" "${v4[@]}" --threads 2 > /dev/null
for n in 2 3; do
  run_ranks "$n" --out "$work/ranks$n.pgnd" "${common[@]}"
  cmp "$work/one.pgnd" "$work/ranks$n.pgnd"
  run_ranks "$n" --out "$work/ranks$n-v4.pgnd" "${v4[@]}"
  cmp "$work/one-v4.pgnd" "$work/ranks$n-v4.pgnd"
done
ls "$work"/ranks2.pgnd.part-* 2> /dev/null && { echo "parts left behind" >&2; exit 1; }

# A job refuses what would make two ranks write one file, and commands that do not split work.
if "$mpiexec" --oversubscribe -np 2 "$pushgn" datagen --out "$work/x.pgnd" "${common[@]}" --shard 1/2 2> /dev/null; then
  echo "--shard under MPI was accepted" >&2
  exit 1
fi
if "$mpiexec" --oversubscribe -np 2 "$pushgn" info weights/pushgn-general-v3.pgnw > /dev/null 2>&1; then
  echo "info ran under MPI" >&2
  exit 1
fi

# Interrupted (SIGINT to the launcher, as Ctrl-C) and rerun: the same bytes.
long=(--scenes 30 --pushes 40 --seed 3 --objects 1-8)
"$pushgn" datagen --out "$work/long.pgnd" "${long[@]}" --threads 2 > /dev/null
"$mpiexec" --oversubscribe -np 2 "$pushgn" datagen --out "$work/long-ranks.pgnd" "${long[@]}" --threads 1 > /dev/null 2>&1 &
launcher=$!
for _ in $(seq 100); do
  [ -n "$(ls "$work"/long-ranks.pgnd.part-*.partial 2> /dev/null)" ] && break
  sleep 0.1
done
sleep 1
kill -INT "$launcher" 2> /dev/null || true
wait "$launcher" || true
run_ranks 2 --out "$work/long-ranks.pgnd" "${long[@]}"
cmp "$work/long.pgnd" "$work/long-ranks.pgnd"
echo "mpi datagen: identical bytes for 2 and 3 ranks, refusals, resume after an interruption"
