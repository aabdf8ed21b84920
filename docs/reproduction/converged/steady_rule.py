"""The profile's steady rule (config/converged.yaml `steady`) with `--set key=value`
overrides, for the scripts of this folder (verdict.py, saving.py, quarter.py)."""
import sys
from pathlib import Path

import yaml

from rootsweep.analysis.steady_state import SteadyRule

CONFIG = Path(__file__).resolve().parents[3] / "config" / "converged.yaml"


def rule_and_paths(argv, script):
    """(SteadyRule, [paths]) from argv; a bad --set stops with a line naming the key."""
    steady = yaml.safe_load(CONFIG.read_text())["steady"]
    args, paths = list(argv), []
    while args:
        a = args.pop(0)
        if a == "--set":
            item = args.pop(0) if args else ""
            key, _, value = item.partition("=")
            if key not in SteadyRule.__dataclass_fields__:
                sys.exit(f"{script}: --set {item!r}: key must be one of "
                         f"{', '.join(SteadyRule.__dataclass_fields__)}")
            try:
                steady[key] = float(value)
            except ValueError:
                sys.exit(f"{script}: --set {item!r}: the value of {key} must be a number")
        else:
            paths.append(a)
    return SteadyRule(**steady), paths


def rule_and_pairs(argv, script, first, second):
    """(SteadyRule, [(first.h5, second.h5), ...]) from argv; an odd count stops with a line."""
    rule, paths = rule_and_paths(argv, script)
    if not paths or len(paths) % 2:
        sys.exit(f"{script}: give run files in pairs: {first}.h5 {second}.h5 "
                 f"[{first}.h5 {second}.h5 ...]")
    return rule, list(zip(paths[::2], paths[1::2]))
