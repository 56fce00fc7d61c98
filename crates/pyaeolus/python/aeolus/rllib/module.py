"""`aeolus.train`'s actor-critic as an RLlib RLModule: the same network (separate actor
and critic MLPs with SiLU units, a state-independent log-std, the same initialisation),
so that what RLlib trains exports to the native controller's `policy.safetensors` layer
for layer."""

from __future__ import annotations

from typing import Any

import torch
from ray.rllib.core.columns import Columns
from ray.rllib.core.distribution.torch.torch_distribution import TorchDiagGaussian
from ray.rllib.core.rl_module.apis.value_function_api import ValueFunctionAPI
from ray.rllib.core.rl_module.torch import TorchRLModule

from ..train.model import ActorCritic

__all__ = ["AeolusPPOModule", "deterministic_actions"]


class AeolusPPOModule(TorchRLModule, ValueFunctionAPI):
    """The policy and value networks of `aeolus.train.ActorCritic` (`self.net`).

    `model_config`: `hidden` (the hidden layer sizes, default [128, 128]) and `squash`
    (`ActorCritic`'s, default "clip"). The action
    distribution is a diagonal Gaussian of mean `net.mean(obs)` and std `exp(log_std)`;
    its inputs are [mean, log_std] (RLlib's `TorchDiagGaussian`), its deterministic
    action (evaluation, `forward_inference`) the mean, which the env clips to [−1, 1] as
    the native controller clamps it.
    """

    def setup(self) -> None:
        assert self.observation_space is not None and self.action_space is not None
        shape, actions = self.observation_space.shape, self.action_space.shape
        assert shape is not None and len(shape) == 1, f"a flat observation, not {shape}"
        assert actions is not None
        config = self.model_config if isinstance(self.model_config, dict) else {}
        hidden = list(config.get("hidden", [128, 128]))
        self.net = ActorCritic(int(shape[0]), int(actions[0]), hidden, str(config.get("squash", "clip")))
        self.action_dist_cls = TorchDiagGaussian

    def _forward(self, batch: dict[str, Any], **kwargs: Any) -> dict[str, Any]:
        mean = self.net.mean(batch[Columns.OBS])
        log_std = self.net.log_std.expand_as(mean)
        return {Columns.ACTION_DIST_INPUTS: torch.cat([mean, log_std], dim=-1)}

    def compute_values(self, batch: dict[str, Any], embeddings: Any = None) -> torch.Tensor:
        return self.net.value(batch[Columns.OBS])


def deterministic_actions(module: AeolusPPOModule, normalised: torch.Tensor) -> torch.Tensor:
    """The actions the module takes without exploration on normalised observations, as
    RLlib computes them (`forward_inference`, the distribution's deterministic sample),
    clamped to [−1, 1] as the env applies them."""
    with torch.no_grad():
        out = module.forward_inference({Columns.OBS: normalised})
        dist = module.get_inference_action_dist_cls().from_logits(out[Columns.ACTION_DIST_INPUTS])
        action = dist.to_deterministic().sample()
        assert isinstance(action, torch.Tensor)
        return torch.clamp(action, -1.0, 1.0)
