"""RLlib's PPO learner with `aeolus.train`'s gradient clipping: the actor (with its
log-std) and the critic are clipped apart, each to `grad_clip`."""

from __future__ import annotations

import torch
from ray.rllib.algorithms.ppo.torch.ppo_torch_learner import PPOTorchLearner

__all__ = ["AeolusPPOLearner"]


class AeolusPPOLearner(PPOTorchLearner):
    """Two Adam optimisers per module, `actor` (the policy MLP and log-std) and `critic`:
    RLlib clips the global norm per optimiser, so this is `aeolus.train`'s clipping (the
    value loss, in squared returns, would otherwise own the joint norm and starve the
    policy's gradient). Adam being per parameter, two optimisers step as one would."""

    def configure_optimizers_for_module(self, module_id, config=None) -> None:
        assert self._module is not None
        net = self._module[module_id].net  # type: ignore[attr-defined]  # an AeolusPPOModule
        groups = {"actor": [*net.actor.parameters(), net.log_std], "critic": list(net.critic.parameters())}
        for name, params in groups.items():
            self.register_optimizer(
                module_id=module_id,
                optimizer_name=name,
                optimizer=torch.optim.Adam(params, eps=1e-5),
                params=params,
                lr_or_lr_schedule=config.lr,
            )
