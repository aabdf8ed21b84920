#!/usr/bin/env bash
# rootsweep against Yade 2023.02a on the same packings, in one run (see README.md):
#   bash benchmarks/vs_yade/run.sh [driver.py options]
# Needs `yade` on the PATH (Debian 12: apt-get install yade) and the project's venv.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
if ! command -v yade >/dev/null 2>&1; then
    echo "run.sh: yade not found (Debian 12: apt-get install yade, which is 2023.02a)" >&2
    exit 1
fi
py="${PYTHON:-$root/.venv/bin/python}"
if [ ! -x "$py" ]; then py="$(command -v python3)"; fi
exec "$py" "$here/driver.py" "$@"
