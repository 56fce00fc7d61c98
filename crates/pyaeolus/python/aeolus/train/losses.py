"""The advantage and loss computations of PPO, as pure functions (Schulman et al. 2017;
GAE: Schulman et al. 2016)."""

from __future__ import annotations

from collections.abc import Sequence

import torch

__all__ = ["gae", "imitation_loss", "ppo_losses"]


def gae(
    rewards: torch.Tensor,
    values: torch.Tensor,
    dones: torch.Tensor,
    last_values: torch.Tensor,
    gamma: float,
    lam: float,
    final_values: torch.Tensor | None = None,
) -> tuple[torch.Tensor, torch.Tensor]:
    """Generalised advantage estimates and returns.

    Shapes (T, N) for `rewards`, `values`, `dones` (1 where the episode ended *at* step t)
    and (N,) for `last_values` (the value of the observation after the last step).
    `final_values` (T, N), optional: the value of the final observation of an episode that
    was *truncated* at step t, bootstrapped instead of zero (a terminated one bootstraps 0;
    pass those as 0 here).

    δ_t = r_t + γ·V_{t+1}·(1 − d_t) + γ·F_t·d_t − V_t,  A_t = δ_t + γ·λ·(1 − d_t)·A_{t+1}.
    Returns (advantages, returns = advantages + values).
    """
    steps = rewards.shape[0]
    advantages = torch.zeros_like(rewards)
    next_adv = torch.zeros_like(last_values)
    next_values = last_values
    for t in reversed(range(steps)):
        not_done = 1.0 - dones[t]
        boot = next_values * not_done
        if final_values is not None:
            boot = boot + final_values[t] * dones[t]
        delta = rewards[t] + gamma * boot - values[t]
        next_adv = delta + gamma * lam * not_done * next_adv
        advantages[t] = next_adv
        next_values = values[t]
    return advantages, advantages + values


def ppo_losses(
    new_log_prob: torch.Tensor,
    old_log_prob: torch.Tensor,
    advantages: torch.Tensor,
    new_values: torch.Tensor,
    old_values: torch.Tensor,
    returns: torch.Tensor,
    entropy: torch.Tensor,
    clip: float,
    value_clip: float | None,
    entropy_coef: float,
    value_coef: float = 0.5,
    mean: torch.Tensor | None = None,
    bound_coef: float | Sequence[float] = 0.0,
    policy_coef: float = 1.0,
) -> dict[str, torch.Tensor]:
    """The clipped surrogate objective, the (optionally clipped) value loss and the entropy
    bonus, and diagnostics.

    policy loss = −E[min(ρ·A, clip(ρ, 1 − ε, 1 + ε)·A)], ρ = exp(log π − log π_old);
    value loss = ½·E[max((V − R)², (V_old + clip(V − V_old, ±ε_v) − R)²)] (or without the
    clip); bound loss = E[Σ_k c_k·max(|μ_k| − 1, 0)²] over the action means `mean` (N, K),
    c_k = `bound_coef` (one number for every action, or one per action), 0 without means;
    total = policy_coef·policy + value_coef·value − entropy_coef·entropy + bound.
    """
    ratio = torch.exp(new_log_prob - old_log_prob)
    unclipped = ratio * advantages
    clipped = torch.clamp(ratio, 1.0 - clip, 1.0 + clip) * advantages
    policy = -torch.min(unclipped, clipped).mean()
    value_error = (new_values - returns) ** 2
    if value_clip is not None:
        v_clipped = old_values + torch.clamp(new_values - old_values, -value_clip, value_clip)
        value_error = torch.max(value_error, (v_clipped - returns) ** 2)
    value = 0.5 * value_error.mean()
    ent = entropy.mean()
    if mean is None:
        bound = torch.zeros(())
    else:
        weight = torch.as_tensor(bound_coef, dtype=mean.dtype)
        bound = (weight * torch.relu(mean.abs() - 1.0) ** 2).sum(-1).mean()
    total = policy_coef * policy + value_coef * value - entropy_coef * ent + bound
    with torch.no_grad():
        log_ratio = new_log_prob - old_log_prob
        approx_kl = ((ratio - 1.0) - log_ratio).mean()
        clip_fraction = ((ratio - 1.0).abs() > clip).float().mean()
    return {
        "loss": total,
        "policy_loss": policy,
        "value_loss": value,
        "entropy": ent,
        "bound_loss": bound,
        "approx_kl": approx_kl,
        "clip_fraction": clip_fraction,
    }


def imitation_loss(
    mean: torch.Tensor, target: torch.Tensor, mask: torch.Tensor, coef: float | Sequence[float]
) -> torch.Tensor:
    """The expert's pull on the policy's mean: Σ_k c_k·E_mask[(μ_k − a_k)²] over the
    action means `mean` (N, K), the expert's actions `target` (N, K) and the decisions
    `mask` (N,) where its advice counts; c_k = `coef` (one number for every action, or one
    per action). 0 where the mask is empty."""
    weight = torch.as_tensor(coef, dtype=mean.dtype)
    m = mask.to(mean.dtype)
    counted = m.sum()
    if counted == 0:
        return torch.zeros((), dtype=mean.dtype)
    squared = (weight * (mean - target) ** 2).sum(-1)
    return (squared * m).sum() / counted
