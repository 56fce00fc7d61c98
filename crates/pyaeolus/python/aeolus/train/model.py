"""The actor-critic network (the paper: 3 hidden layers of 1024 Swish units) and the
running observation normalisation."""

from __future__ import annotations

import numpy as np
import torch
from torch import nn

__all__ = ["ActorCritic", "RunningMeanStd", "OBS_CLIP"]

#: Normalised observations are clipped to ±OBS_CLIP (as ML-Agents does).
OBS_CLIP = 5.0


class RunningMeanStd:
    """Running mean and variance of observations (Chan et al.'s parallel update)."""

    def __init__(self, size: int) -> None:
        self.mean = np.zeros(size, dtype=np.float64)
        self.var = np.ones(size, dtype=np.float64)
        self.count = 1e-4

    def update(self, batch: np.ndarray) -> None:
        self.merge(batch.mean(axis=0), batch.var(axis=0), batch.shape[0])

    def merge(self, mean: np.ndarray, var: np.ndarray, n: float) -> None:
        """Adds the statistics of `n` samples of mean `mean` and (population) variance
        `var`: afterwards these are the statistics of the union."""
        delta = mean - self.mean
        total = self.count + n
        self.mean = self.mean + delta * n / total
        self.var = (self.var * self.count + var * n + delta**2 * self.count * n / total) / total
        self.count = total

    def normalise(self, obs: np.ndarray) -> np.ndarray:
        """(obs − mean)/√(var + 1e-8), clipped to ±OBS_CLIP, float32."""
        z = (obs - self.mean) / np.sqrt(self.var + 1e-8)
        return np.clip(z, -OBS_CLIP, OBS_CLIP).astype(np.float32)

    def state_dict(self) -> dict:
        return {"mean": self.mean, "var": self.var, "count": self.count}

    def load_state_dict(self, d: dict) -> None:
        self.mean, self.var, self.count = np.asarray(d["mean"]), np.asarray(d["var"]), float(d["count"])


def mlp(inputs: int, hidden: list[int], outputs: int) -> nn.Sequential:
    layers: list[nn.Module] = []
    width = inputs
    for h in hidden:
        layers += [nn.Linear(width, h), nn.SiLU()]
        width = h
    layers.append(nn.Linear(width, outputs))
    return nn.Sequential(*layers)


#: How the actor's output becomes the Gaussian's mean (`PPOConfig.squash`): itself, clipped
#: to the bounds where actions are taken, or its tanh.
SQUASHES = ("clip", "tanh")


class ActorCritic(nn.Module):
    """A Gaussian policy (mean from an MLP, state-independent log-std) and a value MLP,
    separate networks of the same hidden sizes with SiLU (Swish) activations; `squash`
    ("clip" or "tanh", see `mean`) says how the actor's output becomes the mean."""

    def __init__(self, observations: int, actions: int, hidden: list[int], squash: str = "clip") -> None:
        super().__init__()
        if squash not in SQUASHES:
            raise ValueError(f"squash {squash!r}: allowed one of {SQUASHES}")
        self.squash = squash
        self.hidden = list(hidden)
        self.actor = mlp(observations, hidden, actions)
        self.critic = mlp(observations, hidden, 1)
        self.log_std = nn.Parameter(torch.full((actions,), -0.5))
        # Small last layers: near-zero initial actions and values.
        for net, gain in ((self.actor, 0.01), (self.critic, 1.0)):
            last = net[-1]
            assert isinstance(last, nn.Linear)
            nn.init.orthogonal_(last.weight, gain=gain)
            nn.init.zeros_(last.bias)

    def mean(self, obs: torch.Tensor) -> torch.Tensor:
        """The Gaussian's mean: the actor's output ("clip"), or its tanh ("tanh"). Why tanh:
        the actions are clipped to [−1, 1] where they are taken, so that a mean beyond a
        bound has most of its samples clipped to the same action and the surrogate almost
        no gradient to bring it back; a tanh mean stays inside, and the samples around it
        still differ. (The samples are not squashed: the log-probabilities stay those of a
        Gaussian, as with "clip".)"""
        out = self.actor(obs)
        return torch.tanh(out) if self.squash == "tanh" else out

    def distribution(self, obs: torch.Tensor) -> torch.distributions.Normal:
        return torch.distributions.Normal(self.mean(obs), self.log_std.exp())

    def value(self, obs: torch.Tensor) -> torch.Tensor:
        return self.critic(obs).squeeze(-1)

    def act(self, obs: torch.Tensor) -> torch.Tensor:
        """The deterministic action the exported policy takes: the mean, clipped to [−1, 1]."""
        return torch.clamp(self.mean(obs), -1.0, 1.0)
