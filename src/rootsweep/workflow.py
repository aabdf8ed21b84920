"""The one glue module of the Snakemake scripts (workflow/scripts import only this and the
package's own functions): run a `rootsweep` command inside a rule's job, named inputs and
params, logging, and the exact `key~value` file names.

``run_cli`` sets NUMBA_NUM_THREADS from the rule's ``threads`` before Numba is imported
(every ``script:`` job is a fresh interpreter), sends the command's output to the rule's
log, and fails the job with a message pointing at the log when the command fails. In the
package, not beside the scripts: Snakemake runs a copy of each script from
.snakemake/scripts/, so a module next to the script would not be importable.
"""

import contextlib
import logging
import os
import sys
import tempfile

import yaml


def fmt(x):
    """Canonical wildcard spelling of a planned number: the value to 12 significant digits
    (the noise of the float arithmetic that made it taken off: 1.8 x 6.8 -> 12.24), spelled
    exactly (``exact``), so the run reads back the value the plan meant (15.912, not 15.91)."""
    return exact(float(f"{float(x):.12g}"))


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


def named(namedlist, name, default=None):
    """A named input/output/param of a Snakemake rule, or default when the rule has none."""
    try:
        return getattr(namedlist, name)
    except AttributeError:
        return default


def as_list(v):
    if v is None:
        return []
    if isinstance(v, (str, bytes)) or not hasattr(v, "__iter__"):
        return [v]
    return list(v)


@contextlib.contextmanager
def logged(sm):
    """Send logging, stdout and stderr to snakemake.log[0]; log any exception, then re-raise."""
    path = sm.log[0] if len(sm.log) else None
    if path is None:
        yield logging.getLogger("rootsweep")
        return
    with open(path, "a") as fh, contextlib.redirect_stdout(fh), contextlib.redirect_stderr(fh):
        handler = logging.StreamHandler(fh)
        handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
        root = logging.getLogger()
        root.addHandler(handler)
        root.setLevel(logging.INFO)
        logging.captureWarnings(True)
        try:
            yield logging.getLogger("rootsweep")
        except BaseException:
            logging.getLogger("rootsweep").exception("failed")
            raise
        finally:
            root.removeHandler(handler)
            handler.flush()
