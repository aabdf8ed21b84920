"""Configuration: YAML profiles validated against a JSON schema before any compute.

The schema (``schema/config.schema.yaml``, also used by the Snakefile through
``snakemake.utils.validate``) checks keys, types and ranges and fills defaults; the few
rules a schema cannot express (a PSD table's median, the chamber against the grain size)
are checked here. Every error names the key and the allowed range.
"""

import copy
from importlib import resources
from pathlib import Path

import jsonschema
import math

import yaml

from .dem.system import ConfigError

SCHEMA_PATH = Path(str(resources.files("rootsweep") / "schema" / "config.schema.yaml"))


def schema():
    with open(SCHEMA_PATH) as f:
        return yaml.safe_load(f)


def _with_defaults(validator_class):
    validate_props = validator_class.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, sch):
        if isinstance(instance, dict):
            for name, sub in properties.items():
                if "default" in sub and name not in instance:
                    instance[name] = copy.deepcopy(sub["default"])
        yield from validate_props(validator, properties, instance, sch)

    return jsonschema.validators.extend(validator_class, {"properties": set_defaults})


_Validator = _with_defaults(jsonschema.Draft7Validator)


def _describe(err):
    key = ".".join(str(p) for p in err.absolute_path) or "(top level)"
    s = err.schema if isinstance(err.schema, dict) else {}
    rng = []
    if "exclusiveMinimum" in s:
        rng.append(f"> {s['exclusiveMinimum']}")
    if "minimum" in s:
        rng.append(f">= {s['minimum']}")
    if "exclusiveMaximum" in s:
        rng.append(f"< {s['exclusiveMaximum']}")
    if "maximum" in s:
        rng.append(f"<= {s['maximum']}")
    if "enum" in s:
        rng.append(f"one of {s['enum']}")
    allowed = f" (allowed: {', '.join(rng)})" if rng else ""
    return f"config key '{key}': {err.message}{allowed}"


def _check_finite(node, key=""):
    """Every number in a config must be finite: YAML's .nan / .inf pass a schema's bounds
    (NaN compares false with everything) and would fail deep inside the compute."""
    if isinstance(node, dict):
        for k, v in node.items():
            _check_finite(v, f"{key}.{k}" if key else str(k))
    elif isinstance(node, (list, tuple)):
        for i, v in enumerate(node):
            _check_finite(v, f"{key}[{i}]")
    elif isinstance(node, float) and not math.isfinite(node):
        raise ConfigError(f"config key '{key}' = {node}: must be a finite number")


def validate(cfg):
    """Validate a config dict in place (defaults filled); raise ConfigError naming the key."""
    _check_finite(cfg)
    errors = sorted(_Validator(schema()).iter_errors(cfg), key=lambda e: list(e.absolute_path))
    if errors:
        raise ConfigError("; ".join(_describe(e) for e in errors[:5]))
    _check_sample(cfg.get("sample", {}))
    return cfg


def _check_sample(smp):
    if not smp:
        return
    d50 = smp["D50"]
    if smp["D_chamber"] < 3 * d50 * (1 + smp["psd"].get("spread", 0.3)):
        raise ConfigError(f"config key 'sample.D_chamber' = {smp['D_chamber']} m is smaller than "
                          f"3 grains (3 x the largest diameter; allowed: >= "
                          f"{3 * d50 * (1 + smp['psd'].get('spread', 0.3)):.4g} m)")
    psd = smp["psd"]
    if psd["kind"] == "table":
        import numpy as np
        d = np.asarray(psd["diameters"], float)
        p = np.asarray(psd["passing"], float)
        if len(d) != len(p) or len(d) < 2 or np.any(np.diff(d) <= 0) or np.any(np.diff(p) < 0) \
                or p[0] != 0 or p[-1] != 1:
            raise ConfigError("config key 'sample.psd': diameters must increase and passing "
                              "must rise from 0 to 1, with one passing value per diameter")
        med = float(np.interp(0.5, p, d))
        if abs(med - d50) > 1e-6 * d50:
            raise ConfigError(f"config key 'sample.psd': the median diameter of the table is "
                              f"{med:.6g} m, not sample.D50 = {d50:.6g} m")


def load(path):
    """Read and validate a YAML config file."""
    try:
        with open(path) as f:
            cfg = yaml.safe_load(f) or {}
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such config file") from None
    except IsADirectoryError:
        raise ConfigError(f"{path}: is a directory, not a YAML config file") from None
    except yaml.YAMLError as e:
        where = getattr(e, "problem_mark", None)
        at = f" at line {where.line + 1}, column {where.column + 1}" if where else ""
        what = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise ConfigError(f"{path}: not valid YAML{at}: {what}") from None
    if not isinstance(cfg, dict):
        raise ConfigError(f"{path}: the config must be a mapping of keys to values")
    return validate(cfg)


def sample_defaults():
    """The validated default ``sample`` section."""
    return validate({"sample": {}})["sample"]
