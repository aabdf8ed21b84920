#!/usr/bin/env bash
# Old against new core throughput, alternated in one run (issue 15's acceptance):
#   bash benchmarks/ab_bench.sh OLD_REV [ROUNDS]
# checks OLD_REV out in a worktree (/tmp/rootsweep-old), builds the bench packings once
# (untimed, shared cache), then runs `rootsweep bench --steps 500 --threads 2 --json` at
# 20,000 and 50,000 grains, old then new, ROUNDS times (default 2). Run it alone on the
# machine: any other load shifts both numbers.
set -euo pipefail
cd "$(dirname "$0")/.."
OLD=${1:?usage: ab_bench.sh OLD_REV [ROUNDS]}
ROUNDS=${2:-2}
WT=/tmp/rootsweep-old
rm -rf "$WT" && git worktree prune && git worktree add -q --detach "$WT" "$OLD"
. .venv/bin/activate
export ROOTSWEEP_CACHE=${ROOTSWEEP_CACHE:-/tmp/rootsweep-benchcache}
old() { PYTHONPATH="$WT/src" python -m rootsweep.cli bench "$@"; }
for n in 20000 50000; do  # packings and both trees' kernels, untimed
  rootsweep bench --particles $n --steps 5 --repeat 1 --threads 2 --json > /dev/null
  old --particles $n --steps 5 --repeat 1 --threads 2 --json > /dev/null
done
for r in $(seq "$ROUNDS"); do
  for n in 20000 50000; do
    echo "round $r old $n $(old --particles $n --steps 500 --threads 2 --json)"
    echo "round $r new $n $(rootsweep bench --particles $n --steps 500 --threads 2 --json)"
  done
done
