#!/usr/bin/env bash
# `mpirun -np N pushgn evalplan` gives the single process's per-task outcomes and figures, timings
# aside (docs/cluster.md, "Evaluation"): N = 2 and 3, a box family and the shapes family.
# Usage: mpi_evalplan.sh PUSHGN MPIEXEC PYTHON (from the source tree: it reads weights/)
set -euo pipefail
pushgn=$1
mpiexec=$2
python=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
same_without_timings() {
  "$python" - "$1" "$2" << 'PY'
import json, sys
def strip(d):
    if isinstance(d, dict):
        return {k: strip(v) for k, v in d.items() if k not in ("ms", "plan_ms_mean", "plan_ms_median")}
    if isinstance(d, list):
        return [strip(v) for v in d]
    return d
a, b = (json.load(open(p)) for p in sys.argv[1:])
sys.exit(0 if strip(a) == strip(b) and len(a["rows"]) == a["tasks"] else 1)
PY
}
run() {
  local out=$1
  shift
  "$@" --json "$out.json" --threads 1 | grep -v "^model\|^physics\|^heuristic" > "$out.txt"
}
families=("--family basic --tasks 5 --seed 3 --heuristic --weights weights/pushgn-general-v3.pgnw"
          "--family shapes --tasks 3 --seed 1 --weights weights/pushgn-general-v4-preview.pgnw")
for k in "${!families[@]}"; do
  read -r -a args <<< "${families[$k]}"
  run "$work/one-$k" "$pushgn" evalplan "${args[@]}" --candidates 50
  for n in 2 3; do
    run "$work/ranks$n-$k" "$mpiexec" --oversubscribe -np "$n" "$pushgn" evalplan "${args[@]}" --candidates 50
    cmp "$work/one-$k.txt" "$work/ranks$n-$k.txt"
    same_without_timings "$work/one-$k.json" "$work/ranks$n-$k.json" || {
      echo "rank count $n: other outcomes than one process (${families[$k]})" >&2
      exit 1
    }
  done
done
echo "mpi_evalplan: the same outcomes for 2 and 3 ranks"
