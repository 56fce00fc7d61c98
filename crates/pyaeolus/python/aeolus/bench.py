"""`python -m aeolus.bench`: agent-steps per second of `VecEnv.step` from Python on the
32-agent scene, next to the bare Rust `Scene.step` of the same scene, and the share of the
step time the Python layer costs; and the time to build the scene and to reset it (with a
new seed each time, and with the same seed).

`python -m aeolus.bench --single`: decisions per second of one `gym.make("aeolus/Waypoint-v0")`
on one thread, in the compact sea it uses, in the 256² default sea, and in calm water,
measured in turns (round-robin blocks) so that all three see the same state of the
machine.

`python -m aeolus.bench --rllib 1 2`: decisions per second that Ray RLlib's env runners
sample on the scene (with the policy acting), with one and two runners, next to `VecEnv`
alone."""

from __future__ import annotations

import argparse
import json
import time
from typing import Any

import numpy as np

from . import Scene, VecEnv, load_config

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m aeolus.bench", description=__doc__)
    p.add_argument("--steps", type=int, default=200, help="decisions to time")
    p.add_argument("--config", help="training-scene TOML [default: the paper's 32 agents]")
    p.add_argument("--resets", type=int, default=5, help="resets to time, of each kind")
    p.add_argument("--single", action="store_true", help="time one Waypoint env instead (one thread)")
    p.add_argument(
        "--rllib",
        type=int,
        nargs="+",
        metavar="RUNNERS",
        help="time RLlib's sampling with these numbers of env runners instead, next to VecEnv alone "
        "(needs aeolus-usv[ray])",
    )
    p.add_argument("--hidden", type=int, nargs="+", default=[128, 128], help="the policy network of --rllib")
    a = p.parse_args(argv)
    if a.rllib:
        print(json.dumps(rllib_sampling(a.config, a.rllib, a.steps, a.hidden), indent=2))
        return 0
    if a.single:
        print(json.dumps(single_env(a.steps), indent=2))
        return 0
    reset = reset_times(a.config, a.resets)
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
        **reset,
    }
    print(json.dumps(report, indent=2))
    return 0


def single_env(steps: int, blocks: int = 5) -> dict[str, float]:
    """Decisions per second of one `aeolus/Waypoint-v0` env on one thread in three seas,
    `steps` decisions each, timed in `blocks` turns."""
    import gymnasium as gym

    from . import set_threads

    set_threads(1)
    seas: dict[str, dict[str, Any]] = {
        "compact_waves": {},
        "default_waves_256": {"sea": {"waves": {"grid": 256}}},
        "calm": {"sea": {"calm": {}}},
    }
    envs = {name: gym.make("aeolus/Waypoint-v0", **kw) for name, kw in seas.items()}
    action = np.array([0.7, 0.1])
    elapsed = dict.fromkeys(envs, 0.0)
    for env in envs.values():
        env.reset(seed=0)
    per_block = max(1, steps // blocks)
    for _ in range(blocks):
        for name, env in envs.items():
            t = time.perf_counter()
            for _ in range(per_block):
                _, _, terminated, truncated, _ = env.step(action)
                if terminated or truncated:
                    env.reset()
            elapsed[name] += time.perf_counter() - t
    out = {f"{name}_decisions_per_s": per_block * blocks / t for name, t in elapsed.items()}
    out["threads"] = 1
    return out


def rllib_sampling(config, runner_counts: list[int], steps: int, hidden: list[int], blocks: int = 3) -> dict[str, Any]:
    """Agent decisions per second that RLlib's env runners sample (the policy acting,
    the connectors normalising, the episodes recorded; no update) with each number of
    runners in `runner_counts`, each runner stepping one scene of `config` on cores / runners
    native threads, next to `VecEnv.step` alone (constant actions, every core). Each
    count samples `steps` env steps per runner, in `blocks` timed rounds after one warm-up
    round; the machine's cores are Ray's CPUs."""
    import os

    import ray

    from . import rllib as ar
    from .train.ppo_config import PPOConfig

    cores = os.cpu_count() or 1
    env = VecEnv(config)
    n = env.num_envs
    actions = np.tile(np.array([[0.7, 0.2]]), (n, 1))
    env.reset(seed=0)
    t = time.perf_counter()
    for _ in range(steps):
        env.step(actions)
    report: dict[str, Any] = {
        "agents": n,
        "cores": cores,
        "vecenv_decisions_per_s": steps * n / (time.perf_counter() - t),
    }
    env.close()
    ray.init(num_cpus=max(cores, max(runner_counts)), include_dashboard=False, log_to_driver=False)
    try:
        for runners in runner_counts:
            threads = max(1, cores // runners)
            ppo = PPOConfig(hidden=list(hidden), buffer_size=steps * n, batch_size=n)
            env_config = ar.scene_env_config(config, threads=threads)
            algo = ar.rllib_config(ppo, env_config, ar.Cluster(num_env_runners=runners)).build_algo()
            group = algo.env_runner_group
            assert group is not None

            def sample(k: int) -> int:
                episodes = group.foreach_env_runner(lambda r: r.sample(num_timesteps=k), local_env_runner=False)
                return sum(e.agent_steps() for batch in episodes for e in batch)

            # `num_timesteps` counts env steps, each a decision of every agent.
            sample(10)
            decisions, elapsed = 0, 0.0
            for _ in range(blocks):
                t = time.perf_counter()
                decisions += sample(max(1, steps // blocks))
                elapsed += time.perf_counter() - t
            report[f"rllib_{runners}_runners_decisions_per_s"] = decisions / elapsed
            report[f"rllib_{runners}_runners_threads_each"] = threads
            algo.stop()
    finally:
        ray.shutdown()
    report["agent_steps_per_decision"] = VecEnv(config).scene.decision_period
    return report


def reset_times(config, resets: int) -> dict[str, float]:
    """Seconds to build the scene, and the median of `resets` calls of `Scene.reset` with a
    new seed each and with the same seed."""
    text, base = load_config(config)
    t0 = time.perf_counter()
    scene = Scene(text, base)
    build = time.perf_counter() - t0

    def median_reset(seeds) -> float:
        times = []
        for seed in seeds:
            t = time.perf_counter()
            scene.reset(seed)
            times.append(time.perf_counter() - t)
        return float(np.median(times))

    return {
        "build_s": build,
        "reset_new_seed_s": median_reset(range(1, resets + 1)),
        "reset_same_seed_s": median_reset([resets] * resets),
    }


if __name__ == "__main__":
    raise SystemExit(main())
