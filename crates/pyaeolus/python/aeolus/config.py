"""Scene configuration: the TOML keys of `aeolus train-scene --config`, from a file and/or
keyword overrides, checked by the Rust side (unknown keys and bad values are errors that
name the key)."""

from __future__ import annotations

import json
import os
import math
import tomllib
from typing import Any, Mapping

from ._aeolus import ConfigError

__all__ = ["load_config", "configured_seed", "steering"]


def _check_finite(table: Mapping[str, Any], prefix: str = "") -> None:
    """Every number must be finite: JSON has no NaN or infinity, so the Rust side would
    only see a malformed document; the error names the key here instead."""
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            _check_finite(value, f"{name}.")
        elif isinstance(value, float) and not math.isfinite(value):
            error = ConfigError(f"invalid `{name}`: {value}: allowed a finite number")
            error.key = name
            raise error


def _merge(base: dict[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for key, value in overrides.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = _merge(dict(out[key]), value)
        else:
            out[key] = value
    return out


def load_config(config: str | os.PathLike[str] | Mapping[str, Any] | None = None, **overrides: Any) -> tuple[str, str]:
    """The configuration as (JSON text, base directory for vessel files).

    `config` is a TOML file, a mapping of keys, or None (every default); `overrides` replace
    keys of it (nested tables as dicts). A file's `[ppo]` table holds the trainer's
    hyperparameters (`python -m aeolus.train`), not the scene's, and is left out."""
    base = "."
    if config is None:
        table: dict[str, Any] = {}
    elif isinstance(config, Mapping):
        table = dict(config)
    else:
        path = os.fspath(config)
        with open(path, "rb") as f:
            table = tomllib.load(f)
        table.pop("ppo", None)
        base = os.path.dirname(os.path.abspath(path))
    table = _merge(table, overrides)
    _check_finite(table)
    return json.dumps(table, allow_nan=False), base


def configured_seed(text: str) -> int | None:
    """The `seed` the configuration (JSON text from `load_config`) gives, if it gives one."""
    seed = json.loads(text).get("seed")
    return None if seed is None else int(seed)


def steering(scene: Mapping[str, Any] | None) -> str:
    """What a training scene's second action commands (its `[action] steering`): `"yaw"`
    (the paper's, and every scene or policy file that does not say) or `"course"`."""
    return str((scene or {}).get("action", {}).get("steering", "yaw"))
