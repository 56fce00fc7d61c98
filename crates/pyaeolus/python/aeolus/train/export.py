"""The trained actor as a safetensors file that the Rust `policy` controller runs natively:
the MLP's weights, the observation-normalisation statistics and the observation layout
version it was trained on."""

from __future__ import annotations

import os

import numpy as np
import torch
from safetensors.torch import load_file, save_file
from safetensors import safe_open

from .. import LAYOUT_VERSION
from .model import OBS_CLIP, ActorCritic, RunningMeanStd

__all__ = ["export_policy", "load_policy"]


def export_policy(
    model: ActorCritic,
    obs_rms: RunningMeanStd,
    path: str | os.PathLike[str],
    scene: str | None = None,
    ppo: str | None = None,
) -> None:
    """Writes `layer.{k}.weight` / `layer.{k}.bias` for every linear layer of the actor (in
    order; SiLU between them), `obs_mean`, `obs_var` and the policy's `log_std` (float32;
    the last for fine-tuning, the deterministic controller ignores it), with metadata
    `format = aeolus-mlp-v1`, `activation = silu`, `squash` (`clip` or `tanh`: how the last
    layer's output becomes the mean action), `layout_version`, `obs_clip` and, when
    given, `scene` (the training scene's configuration as JSON, whose sonar, radar,
    observation and decision period the native policy controller adopts) and `ppo` (the
    hyperparameters as JSON)."""
    tensors: dict[str, torch.Tensor] = {}
    linear = [m for m in model.actor if isinstance(m, torch.nn.Linear)]
    for k, layer in enumerate(linear):
        tensors[f"layer.{k}.weight"] = layer.weight.detach().float().contiguous()
        tensors[f"layer.{k}.bias"] = layer.bias.detach().float().contiguous()
    tensors["obs_mean"] = torch.tensor(obs_rms.mean, dtype=torch.float32)
    tensors["obs_var"] = torch.tensor(obs_rms.var, dtype=torch.float32)
    tensors["log_std"] = model.log_std.detach().float().contiguous()
    metadata = {
        "format": "aeolus-mlp-v1",
        "activation": "silu",
        "layers": str(len(linear)),
        "squash": model.squash,
        "layout_version": str(LAYOUT_VERSION),
        "obs_clip": repr(OBS_CLIP),
    }
    if scene is not None:
        metadata["scene"] = scene
    if ppo is not None:
        metadata["ppo"] = ppo
    save_file(tensors, os.fspath(path), metadata=metadata)


def load_policy(path: str | os.PathLike[str]) -> tuple[ActorCritic, RunningMeanStd]:
    """The actor (critic untrained), its log-std when the file has one, and the
    normalisation of an exported policy."""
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
    rms = RunningMeanStd(weights[0].shape[1])
    rms.mean = tensors["obs_mean"].double().numpy()
    rms.var = tensors["obs_var"].double().numpy()
    return model, rms
