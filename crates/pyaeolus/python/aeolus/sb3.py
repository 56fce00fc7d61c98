"""Stable-Baselines3 on the Aeolus scene: `SB3VecEnv` adapts `aeolus.VecEnv` to SB3's
`VecEnv` interface (SB3's vector envs predate Gymnasium's).

```python
from stable_baselines3 import PPO
from aeolus.sb3 import SB3VecEnv

model = PPO("MlpPolicy", SB3VecEnv(grid=2, agents_per_area=1), n_steps=256)
model.learn(100_000)
```
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv as _SB3VecEnv

from .vector import VecEnv

__all__ = ["SB3VecEnv"]


class SB3VecEnv(_SB3VecEnv):
    """`aeolus.VecEnv` with SB3's conventions: `reset()` returns observations only,
    `step` returns `dones` (terminated or truncated) and a list of info dicts carrying
    `terminal_observation` and `TimeLimit.truncated` where an episode ended, plus every
    named reward term."""

    def __init__(self, config: Any = None, **overrides: Any) -> None:
        self.env = VecEnv(config, **overrides)
        super().__init__(self.env.num_envs, self.env.single_observation_space, self.env.single_action_space)
        self._actions: np.ndarray | None = None
        self._seed: int | None = None

    def reset(self):
        obs, _ = self.env.reset(seed=self._seed)
        self._seed = None
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.clip(np.asarray(actions, dtype=np.float64), -1.0, 1.0)

    def step_wait(self):
        obs, rewards, term, trunc, info = self.env.step(self._actions)
        dones = term | trunc
        infos = []
        for i in range(self.num_envs):
            d: dict[str, Any] = {
                k: float(v[i]) for k, v in info.items() if not k.startswith("_") and k not in ("final_obs", "outcome", "is_success")
            }
            d["outcome"] = str(info["outcome"][i])
            if dones[i]:
                # SB3's convention, read by its callbacks at the end of an episode.
                d["is_success"] = bool(info["is_success"][i])
                d["terminal_observation"] = info["final_obs"][i]
                d["TimeLimit.truncated"] = bool(trunc[i] and not term[i])
            infos.append(d)
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        self.env.close()

    def seed(self, seed: int | None = None):
        self._seed = seed
        return [seed] * self.num_envs

    def get_attr(self, attr_name: str, indices=None):
        return [getattr(self.env, attr_name)] * len(self._get_indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        setattr(self.env, attr_name, value)

    def env_method(self, method_name: str, *args, indices=None, **kwargs):
        return [getattr(self.env, method_name)(*args, **kwargs)] * len(self._get_indices(indices))

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False] * len(self._get_indices(indices))

    def _get_indices(self, indices):
        if indices is None:
            return range(self.num_envs)
        if isinstance(indices, int):
            return [indices]
        return indices
