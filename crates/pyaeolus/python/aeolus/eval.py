"""`aeolus.eval`: the COLREG benchmark from Python.

`evaluate(own, suite)` runs an encounter suite (`"paper"`, `"imazu"`, or a suite TOML file
written by `aeolus suite random`) with the own ship under a controller and returns the
report `aeolus eval` writes to `report.json`, as a dict: per case its success, collisions,
score and route, and per encounter every metric (closest point of approach, passing side,
first manoeuvre, course and speed changes) with the verdict of its rule; and the tallies per
family. `to_dataframe(report)` flattens the encounters into a pandas DataFrame.
"""

from __future__ import annotations

import json
import os
from typing import Any

import time

import numpy as np

from ._aeolus import Encounter, evaluate_json
from .policy import LoadedPolicy

__all__ = ["evaluate", "to_dataframe"]


def _own_name(own: Any) -> str:
    if isinstance(own, LoadedPolicy):
        return f"policy:{own.source}"
    if isinstance(own, os.PathLike) or (
        isinstance(own, str) and own.endswith(".safetensors") and not own.startswith("policy:")
    ):
        return f"policy:{os.fspath(own)}"
    if isinstance(own, str):
        return own
    raise TypeError(
        "own: expected 'autopilot', 'velocity_obstacle[:truth]', 'sbmpc[:truth]', "
        f"'policy:PATH' or the path of an exported policy, not {type(own).__name__}"
    )


def evaluate(
    own: Any = "autopilot",
    suite: str | os.PathLike = "imazu",
    repeat: int = 1,
    seed: int = 0,
    config: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Runs every case of `suite` `repeat` times (each repeat on another sea seed) with
    the own ship under `own` and returns the report.

    `own` is a controller name (`"autopilot"`, `"velocity_obstacle[:truth]"`,
    `"sbmpc[:truth]"`, `"policy:builtin:colav"`), the path of a policy exported by
    `python -m aeolus.train` or one loaded by `aeolus.load_policy` (these run natively,
    cases in parallel, with the policy's own sensors and held to the suite's own-ship
    speed), or another callable from the paper's observation (float32,
    the training scene's layout; `config` sets its sensors as `TrainingSpec` keys) to an
    action (thrust, yaw) in [-1, 1], called every decision, the cases one after another.
    Raises `aeolus.ConfigError` for a bad suite or controller and `aeolus.AssetError` for
    a missing policy."""
    if callable(own) and not isinstance(own, LoadedPolicy):
        return _evaluate_callable(own, os.fspath(suite), int(repeat), int(seed), config)
    return json.loads(evaluate_json(os.fspath(suite), _own_name(own), int(repeat), int(seed)))


def _evaluate_callable(own, suite: str, repeat: int, seed: int, config) -> dict[str, Any]:
    env = Encounter(suite, json.dumps(config or {}))
    start = time.perf_counter()
    for case in range(len(env.case_names())):
        for r in range(repeat):
            obs = env.reset(case, seed + r)
            while not env.finished():
                action = np.asarray(own(obs), dtype=np.float64).reshape(2)
                out = env.step((float(action[0]), float(action[1])))
                obs = out["observation"]
                if out["outcome"] == "time_limit":
                    break
            env.record(r)
    name = getattr(own, "__name__", type(own).__name__)
    return json.loads(env.suite_report_json(f"callable:{name}", time.perf_counter() - start))


def to_dataframe(report: dict[str, Any]):
    """One row per encounter: the case, its success and score, the target, the expected
    and classified situation, the verdict and the main metrics. Needs pandas."""
    import pandas as pd

    rows = []
    for case in report["cases"]:
        for e in case["encounters"]:
            m, v = e["metrics"], e["verdict"]
            rows.append(
                {
                    "case": case["case"],
                    "family": case["family"],
                    "repeat": case["repeat"],
                    "success": case["success"],
                    "case_score": case["score"],
                    "target": e["target"],
                    "expected": e["expected"],
                    "situation": m["situation"],
                    "rule": v["rule"],
                    "passed": v["passed"],
                    "score": v["score"],
                    "collision": m["collision"],
                    "min_distance_m": m["min_distance"],
                    "t_cpa_s": m["t_cpa"],
                    "passing": m["passing"],
                    "max_starboard_deg": m["max_starboard_deg"],
                    "max_port_deg": m["max_port_deg"],
                    # Ranges of the own ship's and the target's first evident manoeuvres
                    # (None: none), which decide a stand-on verdict (Rule 17(a)(ii)).
                    "manoeuvre_range_m": (m["manoeuvre"] or {}).get("range"),
                    "target_manoeuvre_range_m": (m["target_manoeuvre"] or {}).get("range"),
                    "failures": "; ".join(v["failures"]),
                }
            )
    return pd.DataFrame(rows)
