"""Snakemake script: run `rootsweep bench` with the rule's threads, write its JSON atomically."""
import os
import subprocess
import sys
from pathlib import Path

sm = snakemake  # noqa: F821 (injected by Snakemake)
out = Path(sm.output[0])
env = dict(os.environ, NUMBA_NUM_THREADS=str(sm.threads))
cmd = [sys.executable, "-m", "rootsweep.cli", "bench", "--particles", sm.wildcards.particles,
       "--steps", str(sm.params.steps), "--threads", str(sm.threads), "--json"]
with open(sm.log[0], "w") as log:
    r = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=log, text=True, check=True)
tmp = out.with_suffix(".tmp")
tmp.write_text(r.stdout)
os.replace(tmp, out)
