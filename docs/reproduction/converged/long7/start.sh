#!/usr/bin/env bash
# Start (or resume, from its checkpoint) one long7 target in the background: a worktree at
# the commit the long7 runs were made at, config.diff applied, the checkout's .venv.
#
#   bash docs/reproduction/converged/long7/start.sh TARGET [WORKTREE]
#
# e.g. TARGET results/runs/growth_r15_c300_q_v1_analytic_sp0.8_m1.h5; WORKTREE defaults to
# /work/gt/long7. The log is WORKTREE/long7.log; DRY=1 prints the job list and starts nothing.
# DIFF=path/to/config.diff applies another rule's diff to a new worktree (../long9/: 9 D_root
# of travel, the 15 quarter's next step); default this folder's config.diff.
set -euo pipefail
COMMIT=e3812af619695d493f783ebd876c317a681f930c
REPO=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
DIFF=$(realpath "${DIFF:-$(dirname "$0")/config.diff}")
TARGET=${1:?give a target, e.g. results/runs/growth_r15_c300_q_v1_analytic_sp0.8_m1.h5}
WT=${2:-/work/gt/long7}
[ -x "$REPO/.venv/bin/snakemake" ] || { echo "no $REPO/.venv: python3 -m venv .venv && .venv/bin/pip install -e '.[test]'" >&2; exit 1; }
if [ ! -d "$WT" ]; then
    git -C "$REPO" worktree add --detach "$WT" "$COMMIT"
    git -C "$WT" apply "$DIFF"
fi
[ "$(git -C "$WT" rev-parse HEAD)" = "$COMMIT" ] || { echo "$WT is not at $COMMIT" >&2; exit 1; }
git -C "$WT" diff --quiet -- config/converged.yaml && { echo "$WT lacks config.diff" >&2; exit 1; }
[ "$(git -C "$WT" diff -- config/converged.yaml | grep '^[-+] ')" = "$(grep '^[-+] ' "$DIFF")" ] || {
    echo "$WT carries another diff than $DIFF" >&2; exit 1; }
cd "$WT"
export PATH="$REPO/.venv/bin:$PATH" PYTHONPATH="$WT/src"
if [ "${DRY:-0}" = 1 ]; then
    exec snakemake -n "$TARGET" --configfile config/converged.yaml
fi
snakemake --unlock --configfile config/converged.yaml > /dev/null
nohup snakemake -j2 "$TARGET" --configfile config/converged.yaml > "$WT/long7.log" 2>&1 &
echo "started (pid $!): tail -f $WT/long7.log"
