"""`python -m aeolus.bench`: agent-steps per second of `VecEnv.step` from Python on the
32-agent scene, next to the bare Rust `Scene.step` of the same scene, and the share of the
step time the Python layer costs."""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from . import VecEnv

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m aeolus.bench", description=__doc__)
    p.add_argument("--steps", type=int, default=200, help="decisions to time")
    p.add_argument("--config", help="training-scene TOML [default: the paper's 32 agents]")
    a = p.parse_args(argv)
    env = VecEnv(a.config)
    n = env.num_envs
    period = env.scene.decision_period
    actions = np.tile(np.array([[0.7, 0.2]]), (n, 1))
    # Interleaved, so that both see the same state of the machine.
    env.reset(seed=0)
    for _ in range(5):
        env.step(actions)
    t_env = t_scene = 0.0
    for _ in range(a.steps):
        t0 = time.perf_counter()
        env.step(actions)
        t1 = time.perf_counter()
        env.scene.step(actions)
        t2 = time.perf_counter()
        t_env += t1 - t0
        t_scene += t2 - t1
    per = a.steps * n * period
    report = {
        "agents": n,
        "decisions": a.steps,
        "vecenv_agent_steps_per_s": per / t_env,
        "scene_agent_steps_per_s": per / t_scene,
        "python_layer_share": max(0.0, (t_env - t_scene) / t_env),
    }
    print(json.dumps(report, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
