"""The scene's named reward terms and outcomes as RLlib metrics (under `env_runners` in
each iteration's results, and so in TensorBoard): `aeolus/reward/<term>` is the mean per
agent decision of each term (as `aeolus.train` logs `Reward/<term>`), and
`aeolus/success_rate`, `aeolus/collision_rate`, `aeolus/time_limit_rate` the shares of the
agents' episodes that ended so, `aeolus/episode_decisions` and `aeolus/episode_return`
their mean length and return (each agent's own, as `aeolus.train` counts them)."""

from __future__ import annotations

from typing import Any

import numpy as np
from ray.rllib.callbacks.callbacks import RLlibCallback

__all__ = ["AeolusCallbacks", "REWARD_TERMS"]

#: The reward terms every decision's info carries (eq. 48-63; `aeolus.OUTCOMES` for the
#: outcomes); extra shaping terms a configuration turns on are logged too.
REWARD_TERMS = ("r_n", "r_s", "r_d", "r_x", "r_c", "r_col")

_RATES = (("reached", "success_rate"), ("collided", "collision_rate"), ("time_limit", "time_limit_rate"))
_NOT_TERMS = {"outcome", "is_success", "collision", "nearest_target_m", "case"}


class AeolusCallbacks(RLlibCallback):
    """Logs, at every env step, the mean over the agents that acted of each numeric
    reward term of their infos, and one 0/1 sample per agent episode that ended of
    reached / collided / time limit."""

    def on_episode_step(self, *, episode, metrics_logger=None, **kwargs: Any) -> None:
        if metrics_logger is None:
            return
        # The agents that acted in this env step: those whose own step count grew.
        # (Per agent, not `episode.get_rewards(-1)` by env step, which fails for
        # agents that left earlier.) `custom_data` goes on with the episode's chunks.
        seen = episode.custom_data.setdefault("aeolus_t", {})
        returns = episode.custom_data.setdefault("aeolus_returns", {})
        last: dict[Any, dict[str, Any]] = {}
        for aid, agent in episode.agent_episodes.items():
            if agent.t > seen.get(aid, 0) and len(agent) > 0:
                seen[aid] = agent.t
                last[aid] = agent.get_infos(-1)
                # Each agent's own return: RLlib logs whole multi-agent episodes'.
                returns[aid] = returns.get(aid, 0.0) + float(agent.get_rewards(-1))
        infos = [i for i in last.values() if i]
        if not infos:
            return
        for name in infos[0]:
            if name in _NOT_TERMS or not isinstance(infos[0][name], float):
                continue
            metrics_logger.log_value(f"aeolus/reward/{name}", float(np.mean([i[name] for i in infos])), reduce="mean")
        for aid, info in last.items():
            outcome = info.get("outcome")
            if outcome in ("reached", "collided", "time_limit"):
                for name, rate in _RATES:
                    metrics_logger.log_value(f"aeolus/{rate}", float(outcome == name), reduce="mean")
                metrics_logger.log_value("aeolus/episode_decisions", float(seen[aid]), reduce="mean")
                metrics_logger.log_value("aeolus/episode_return", returns.pop(aid, 0.0), reduce="mean")
