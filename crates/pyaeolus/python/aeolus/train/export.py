"""The trained actor as a safetensors file that the Rust `policy` controller runs natively:
the MLP's weights, the observation-normalisation statistics and the observation layout
version it was trained on; and the critic beside it, for fine-tuning."""

from __future__ import annotations

import os

import numpy as np
import torch
from safetensors.torch import load_file, save_file
from safetensors import safe_open

from .. import LAYOUT_VERSION
from .model import OBS_CLIP, ActorCritic, RunningMeanStd

__all__ = ["export_policy", "has_critic", "load_policy"]


def export_policy(
    model: ActorCritic,
    obs_rms: RunningMeanStd,
    path: str | os.PathLike[str],
    scene: str | None = None,
    ppo: str | None = None,
    base: str | None = None,
) -> None:
    """Writes `layer.{k}.weight` / `layer.{k}.bias` for every linear layer of the actor (in
    order; SiLU between them), `obs_mean`, `obs_var`, the policy's `log_std` and the
    critic's layers as `critic.{k}.weight` / `critic.{k}.bias` (float32; the last two for
    fine-tuning, which the deterministic controller ignores), with metadata
    `format = aeolus-mlp-v1`, `activation = silu`, `squash` (`clip` or `tanh`: how the last
    layer's output becomes the mean action), `layout_version`, `obs_clip`,
    `critic_layers`, `obs_count` (the samples the normalisation has seen) and, when given, `scene` (the training scene's configuration as JSON,
    whose sonar, radar, observation and decision period the native policy controller
    adopts), `ppo` (the hyperparameters as JSON) and `base` (a residual policy's base
    controller as JSON, `PPOConfig.base`: the native controller adds the actions to it).

    Why the critic: PPO fine-tuning from an actor with an untrained critic begins with
    advantages that are noise, and its first updates undo the policy (`builtin:colav`
    fine-tuned so, without the critic, fell from 0.90 to 0.28 validation success in five
    updates). Why the count: a fine-tuning goes on updating the normalisation, and one
    that began from a count of none replaced the policy's statistics with those of its
    first batch of observations, which undid it as surely."""
    tensors: dict[str, torch.Tensor] = {}
    linear = [m for m in model.actor if isinstance(m, torch.nn.Linear)]
    for k, layer in enumerate(linear):
        tensors[f"layer.{k}.weight"] = layer.weight.detach().float().contiguous()
        tensors[f"layer.{k}.bias"] = layer.bias.detach().float().contiguous()
    tensors["obs_mean"] = torch.tensor(obs_rms.mean, dtype=torch.float32)
    tensors["obs_var"] = torch.tensor(obs_rms.var, dtype=torch.float32)
    tensors["log_std"] = model.log_std.detach().float().contiguous()
    critic = [m for m in model.critic if isinstance(m, torch.nn.Linear)]
    for k, layer in enumerate(critic):
        tensors[f"critic.{k}.weight"] = layer.weight.detach().float().contiguous()
        tensors[f"critic.{k}.bias"] = layer.bias.detach().float().contiguous()
    metadata = {
        "format": "aeolus-mlp-v1",
        "activation": "silu",
        "layers": str(len(linear)),
        "squash": model.squash,
        "layout_version": str(LAYOUT_VERSION),
        "obs_clip": repr(OBS_CLIP),
        "critic_layers": str(len(critic)),
        "obs_count": repr(float(obs_rms.count)),
    }
    if scene is not None:
        metadata["scene"] = scene
    if ppo is not None:
        metadata["ppo"] = ppo
    if base is not None:
        metadata["base"] = base
    save_file(tensors, os.fspath(path), metadata=metadata)


def has_critic(path: str | os.PathLike[str]) -> bool:
    """Whether an exported policy holds its critic (files written before 2026-12-24 do
    not)."""
    with safe_open(os.fspath(path), framework="pt") as f:
        return "critic_layers" in f.metadata()


#: The sample count given to the normalisation of a file that does not record one (written
#: before 2026-12-24): a million decisions, less than any shipped policy trained on, so
#: that a fine-tuning moves the statistics gradually rather than replacing them.
LEGACY_OBS_COUNT = 1e6


def load_policy(path: str | os.PathLike[str]) -> tuple[ActorCritic, RunningMeanStd]:
    """The actor, its log-std when the file has one, the critic when it has one (else
    untrained: see `has_critic`), and the normalisation of an exported policy with its
    sample count (`LEGACY_OBS_COUNT` where the file has none)."""
    tensors = load_file(os.fspath(path))
    with safe_open(os.fspath(path), framework="pt") as f:
        meta = f.metadata()
    layers = int(meta["layers"])
    weights = [tensors[f"layer.{k}.weight"] for k in range(layers)]
    hidden = [w.shape[0] for w in weights[:-1]]
    # Files written before `squash` was recorded are "clip".
    model = ActorCritic(weights[0].shape[1], weights[-1].shape[0], hidden, meta.get("squash", "clip"))
    linear = [m for m in model.actor if isinstance(m, torch.nn.Linear)]
    with torch.no_grad():
        for k, layer in enumerate(linear):
            layer.weight.copy_(tensors[f"layer.{k}.weight"])
            layer.bias.copy_(tensors[f"layer.{k}.bias"])
        if "log_std" in tensors:
            model.log_std.copy_(tensors["log_std"])
        if "critic_layers" in meta:
            critic = [m for m in model.critic if isinstance(m, torch.nn.Linear)]
            if int(meta["critic_layers"]) != len(critic):
                raise ValueError(f"{path}: a critic of {meta['critic_layers']} layers beside an actor of {layers}")
            for k, layer in enumerate(critic):
                layer.weight.copy_(tensors[f"critic.{k}.weight"])
                layer.bias.copy_(tensors[f"critic.{k}.bias"])
    rms = RunningMeanStd(weights[0].shape[1])
    rms.mean = tensors["obs_mean"].double().numpy()
    rms.var = tensors["obs_var"].double().numpy()
    rms.count = float(meta.get("obs_count", LEGACY_OBS_COUNT))
    return model, rms
