"""The COLREG benchmark while a policy trains: `[ppo] benchmark`.

Every `benchmark_every` updates the policy as it stands is exported and run on a suite by
the native benchmark (`aeolus.eval.evaluate`: its mean action, its own sensors, held to the
suite's own-ship speed, cases in parallel); the suite's tallies go to TensorBoard
(`Benchmark/...`) and the history, and the best policy so far is kept beside the run as
`best.safetensors`, with `best.json` saying when it was written and what it scored.

Why: the training return is not the benchmark's verdict. The curriculum's seventh stage
raised the return while it lowered the benchmark's success, and the same seeded recipe,
run again on a later version of the simulator, ended on a policy that passes far fewer
cases than the stage before it (README, "A trained COLREG agent"); a run that keeps its
best benchmark policy does not depend on where it stops. Select on a suite you do not
report (`aeolus suite random --seed 2`, say), or the selection flatters the figures.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from typing import Any

__all__ = ["BEST_FILE", "BENCHMARK_KEYS", "better", "run_benchmark", "best_so_far"]

#: The kept policy and its record, in the run's folder.
BEST_FILE = "best.safetensors"
BEST_RECORD = "best.json"

#: The suite tallies recorded (the report's overall row), as `benchmark/KEY`.
BENCHMARK_KEYS = (
    "success_rate",
    "collisions",
    "terrain_collisions",
    "colreg_pass_rate",
    "mean_score",
    "median_min_separation",
)


def better(a: dict[str, float], b: dict[str, float] | None) -> bool:
    """Whether tallies `a` beat `b` (None: nothing yet): more successes, then a higher mean
    COLREG score (a success already has no collision and no passing inside the safe
    distance)."""
    if b is None:
        return True
    return (a["success_rate"], a["mean_score"]) > (b["success_rate"], b["mean_score"])


def best_so_far(out: str | None) -> dict[str, Any] | None:
    """The record of the run's kept policy (`--resume` goes on comparing with it), or None."""
    if not out:
        return None
    path = os.path.join(out, BEST_RECORD)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def run_benchmark(
    export,
    suite: str,
    repeat: int,
    out: str | None,
    update: int,
    steps: int,
    best: dict[str, Any] | None,
) -> tuple[dict[str, float], dict[str, Any] | None]:
    """Exports the policy with `export(path)`, runs `suite` on it and returns its tallies
    and the best record, which it updates (and, with `out`, writes with the policy) when
    these tallies are better."""
    from ..eval import evaluate

    with tempfile.TemporaryDirectory(prefix="aeolus-benchmark-") as scratch:
        path = os.path.join(scratch, "policy.safetensors")
        export(path)
        report = evaluate(path, suite, repeat=repeat)
        overall = report["tallies"][-1]
        # None where the suite has nothing to measure (no encounter: no separation).
        tallies = {k: float("nan") if overall[k] is None else float(overall[k]) for k in BENCHMARK_KEYS}
        if better(tallies, None if best is None else best["tallies"]):
            best = {"update": update, "steps": steps, "suite": suite, "repeat": repeat, "tallies": tallies}
            if out:
                shutil.copyfile(path, os.path.join(out, BEST_FILE))
                with open(os.path.join(out, BEST_RECORD), "w") as f:
                    json.dump(best, f, indent=1)
    return tallies, best
