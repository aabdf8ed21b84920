"""Glue for the Snakemake scripts: run a `rootsweep` command inside a rule's job.

Sets NUMBA_NUM_THREADS from the rule's ``threads`` before Numba is imported (every
``script:`` job is a fresh interpreter), sends the command's output to the rule's log, and
fails the job with a message pointing at the log when the command fails.
"""

import contextlib
import os
import sys
import tempfile

import yaml


def fmt(x):
    """Canonical wildcard spelling of a number (4 significant digits, no trailing zeros)."""
    return f"{float(x):.4g}"


def exact(x):
    """Exact spelling of a number in a `key~value` file name: the shortest repr that reads
    back as the same float, without a trailing ".0" (5 -> "5", 6.8 -> "6.8", 1e-05 kept)."""
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def name_values(path):
    """The `key~value` pairs of a file name (`mode~growth_walls~fixed_width~5.h5` ->
    {"mode": "growth", "walls": "fixed", "width": "5"}); a value may hold "_" (the next
    pair starts at the next "_<key>~")."""
    stem = os.path.basename(str(path))
    if stem.endswith(".h5"):
        stem = stem[:-3]
    parts = stem.split("~")
    if len(parts) < 2:
        raise ValueError(f"{path}: not a key~value file name")
    out, key = {}, parts[0]
    for i, part in enumerate(parts[1:], start=1):
        if i == len(parts) - 1:
            value, nxt = part, None
        else:
            value, _, nxt = part.rpartition("_")
            if not value:
                raise ValueError(f"{path}: empty value for key {key!r}")
        if key in out:
            raise ValueError(f"{path}: key {key!r} twice")
        out[key] = value
        key = nxt
    return out


def run_cli(sm, argv):
    os.environ["NUMBA_NUM_THREADS"] = str(sm.threads)
    from .cli import main
    with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), \
            contextlib.redirect_stderr(log):
        print("rootsweep " + " ".join(argv), flush=True)
        rc = main(argv)
    if rc:
        sys.exit(f"rootsweep {argv[0]} failed (exit code {rc}); see {sm.log[0]}")


@contextlib.contextmanager
def config_file(cfg):
    """A temporary YAML file holding `cfg`."""
    fd, path = tempfile.mkstemp(suffix=".yaml", prefix="rootsweep-")
    try:
        with os.fdopen(fd, "w") as f:
            yaml.safe_dump(cfg, f)
        yield path
    finally:
        os.unlink(path)
