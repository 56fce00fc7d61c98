"""The training loop of `python -m aeolus.rllib_train`: RLlib's PPO iterations until the
decision budget is spent, with `aeolus.train`'s TensorBoard curves, checkpoints that
`--resume` goes on from, and the exported `policy.safetensors`."""

from __future__ import annotations

import dataclasses
import json
import os
import sys
import time
from typing import Any, Callable

import numpy as np

from ..train.ppo_config import PPOConfig
from ..train.interrupt import DeferredInterrupt
from ..train.trainer import initial_network
from .algorithm import Cluster, export, rllib_config, start_from
from .env import AeolusMultiAgentEnv

__all__ = ["train", "iteration_record"]

_PROGRESS = "progress.json"


def iteration_record(result: dict[str, Any], steps_done: int, max_decisions: float) -> dict[str, Any]:
    """One iteration's statistics under `aeolus.train`'s names (`mean_return`,
    `mean_length_ratio`, `success_rate`, `reward/<term>`, the losses), from RLlib's result
    dict; `max_decisions` is T_max in decisions (the length ratio's denominator)."""
    runners = result.get("env_runners", {})
    learner = result.get("learners", {}).get("shared", {})
    sampled = runners.get("num_agent_steps_sampled", {})
    record: dict[str, Any] = {
        "iteration": int(result.get("training_iteration", 0)),
        "steps": steps_done,
        # NaN for an agent that did not act in the iteration (it waited, its episode over).
        "decisions": int(np.nansum(list(sampled.values()))) if isinstance(sampled, dict) else int(sampled or 0),
    }
    # Where the iteration's time went: sampling on the env runners, the update on the
    # learner (what bounds the speed-up of more runners).
    timers = result.get("timers", {})
    for key, name in (("env_runner_sampling_timer", "sample_s"), ("learner_update_timer", "update_s")):
        if isinstance(timers.get(key), (int, float)):
            record[name] = float(timers[key])
    # Decisions per second of the whole iteration (sampling and the update), as
    # `aeolus.train` reports them.
    record["steps_per_s"] = record["decisions"] / max(float(result.get("time_this_iter_s", float("nan"))), 1e-9)
    if "aeolus/episode_return" in runners:
        record["mean_return"] = float(runners["aeolus/episode_return"])
    if "aeolus/episode_decisions" in runners:
        record["mean_length_ratio"] = float(runners["aeolus/episode_decisions"]) / max_decisions
    for key, value in runners.items():
        if key.startswith("aeolus/reward/"):
            record[f"reward/{key[len('aeolus/reward/'):]}"] = float(value)
        elif key in ("aeolus/success_rate", "aeolus/collision_rate", "aeolus/time_limit_rate"):
            record[key[len("aeolus/"):]] = float(value)
    for key in ("policy_loss", "vf_loss", "entropy", "mean_kl_loss", "vf_explained_var"):
        if key in learner:
            record[key] = float(learner[key])
    evaluation = result.get("evaluation", {}).get("env_runners", {})
    for key in ("aeolus/success_rate", "aeolus/collision_rate"):
        if key in evaluation:
            record[f"eval/{key[len('aeolus/'):]}"] = float(evaluation[key])
    return record


def _write_tensorboard(writer, record: dict[str, Any]) -> None:
    # The tags of `aeolus.train`, so that both trainers' runs overlay in TensorBoard.
    steps = record["steps"]
    tags = {
        "mean_return": "Environment/Cumulative Reward",
        "mean_length_ratio": "Environment/Episode Length Ratio",
        "success_rate": "Environment/Waypoint Success Rate",
        "collision_rate": "Environment/Collision Rate",
        "policy_loss": "Losses/policy_loss",
        "vf_loss": "Losses/value_loss",
        "entropy": "Losses/entropy",
        "eval/success_rate": "Evaluation/Success Rate",
        "eval/collision_rate": "Evaluation/Collision Rate",
    }
    for key, tag in tags.items():
        if key in record and np.isfinite(record[key]):
            writer.add_scalar(tag, record[key], steps)
    for key, value in record.items():
        if key.startswith("reward/"):
            writer.add_scalar(f"Reward/{key[7:]}", value, steps)
    if np.isfinite(record["steps_per_s"]):
        writer.add_scalar("Throughput/steps_per_s", record["steps_per_s"], steps)


def train(
    ppo: PPOConfig,
    env_config: dict[str, Any],
    out: str | None = None,
    resume: bool = False,
    cluster: Cluster | None = None,
    log: Callable[[dict[str, Any]], None] | None = None,
) -> dict[str, Any]:
    """Trains `ppo.total_steps` agent decisions on `aeolus/Scene` with RLlib, spread as
    `cluster` says (Ray must be initialised, or is started locally); under `out`:
    TensorBoard logs (`tb/`), the RLlib checkpoint (`rllib/`, with `progress.json`) and
    `policy.safetensors`. Returns the history of per-iteration records and the
    algorithm."""
    # The driver's learner draws the initial network from torch's global generator (each
    # env runner seeds its own from `seed` and its index).
    import torch

    torch.manual_seed(ppo.seed)
    probe = AeolusMultiAgentEnv(env_config)
    scene = probe.scene.config_json()
    max_decisions = probe.scene.max_steps / probe.scene.decision_period
    obs_size = len(probe.scene.observation_bounds()[0])
    learners = len(probe.possible_agents)
    probe.close()
    checkpoint = os.path.abspath(os.path.join(out, "rllib")) if out else None
    resuming = bool(resume and checkpoint and os.path.exists(os.path.join(checkpoint, _PROGRESS)))
    start = None
    if resuming:
        # The checkpoint holds the network: its shape and squash, not the options' (a run
        # begun from `init` took them from there).
        assert checkpoint is not None
        with open(os.path.join(checkpoint, _PROGRESS)) as f:
            saved = json.load(f)
        if "hidden" in saved:
            ppo = dataclasses.replace(ppo, hidden=[int(h) for h in saved["hidden"]], squash=saved.get("squash"))
    elif ppo.init is not None:
        # Fine-tuning: the network of `init`, whose hidden sizes and squash replace
        # `hidden` and `squash` (a resumed run's checkpoint holds its network already).
        start = initial_network(ppo, obs_size)
        ppo = dataclasses.replace(ppo, hidden=list(start[0].hidden), squash=start[0].squash)
    algo = rllib_config(ppo, env_config, cluster, learners=learners).build_algo()
    if start is not None:
        start_from(algo, *start)
    steps_done, writer = 0, None
    if out:
        os.makedirs(out, exist_ok=True)
        if resuming:
            assert checkpoint is not None
            algo.restore_from_path(checkpoint)
            with open(os.path.join(checkpoint, _PROGRESS)) as f:
                steps_done = int(json.load(f)["steps"])
        try:
            from torch.utils.tensorboard import SummaryWriter

            writer = SummaryWriter(os.path.join(out, "tb"), purge_step=steps_done or None)
        except ImportError:  # pragma: no cover - tensorboard comes with the train extra
            writer = None
    bar = _progress(ppo.total_steps, steps_done)
    history: list[dict[str, Any]] = []
    last_save = time.perf_counter()
    interrupted = False

    def save() -> None:
        assert out and checkpoint
        algo.save_to_path(checkpoint)
        with open(os.path.join(checkpoint, _PROGRESS), "w") as f:
            json.dump(
                {"steps": steps_done, "iteration": algo.iteration, "hidden": list(ppo.hidden), "squash": ppo.squash or "clip"},
                f,
            )
        export(algo, os.path.join(out, "policy.safetensors"), scene, ppo)

    # Ctrl-C (or SIGTERM, SIGHUP) stops after the iteration under way (RLlib's own work
    # is not interrupted).
    stop = DeferredInterrupt()
    try:
        with stop:
            while steps_done < ppo.total_steps:
                stop.check()
                result = algo.train()
                record = iteration_record(result, steps_done, max_decisions)
                steps_done += record["decisions"]
                record["steps"] = steps_done
                history.append(record)
                if writer is not None:
                    _write_tensorboard(writer, record)
                if log is not None:
                    log(record)
                if bar is not None:
                    bar.update(record["decisions"])
                    ret, succ = record.get("mean_return", float("nan")), record.get("success_rate", 0.0)
                    bar.set_postfix(ret=f"{ret:.2f}", succ=f"{succ:.2f}")
                due = time.perf_counter() - last_save >= 60.0 * ppo.checkpoint_minutes
                if out and (due or len(history) % ppo.checkpoint_every == 0 or steps_done >= ppo.total_steps):
                    save()
                    last_save = time.perf_counter()
    except KeyboardInterrupt:
        interrupted = True
        if out:
            save()
            print(f"\ninterrupted: checkpoint of {steps_done} decisions in {out} (--resume goes on)", file=sys.stderr)
    finally:
        if bar is not None:
            bar.close()
        if writer is not None:
            writer.close()
    return {"history": history, "algo": algo, "interrupted": interrupted, "scene": scene}


def _progress(total: int, done: int):
    try:
        from tqdm import tqdm

        return tqdm(total=total, initial=done, unit="decision", unit_scale=True, dynamic_ncols=True, file=sys.stderr)
    except ImportError:  # pragma: no cover
        return None
