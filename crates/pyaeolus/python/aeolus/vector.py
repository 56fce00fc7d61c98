"""`aeolus.VecEnv`: the training scene as a Gymnasium vector environment, one
sub-environment per agent."""

from __future__ import annotations

import json
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ._aeolus import OUTCOMES, Scene
from ._guard import EnvGuard
from .config import load_config

__all__ = ["VecEnv", "make_spaces"]

# Outcome codes of `Scene.step` to their names, as an array to index with the codes.
_OUTCOME_NAMES = np.array(OUTCOMES)


def make_spaces(scene: Scene) -> tuple[gym.spaces.Box, gym.spaces.Box]:
    """The single-agent observation and action spaces of `scene`, from the layout the
    Rust side exports."""
    low, high = scene.observation_bounds()
    observation = gym.spaces.Box(low=low, high=high, dtype=np.float32)
    action = gym.spaces.Box(low=-1.0, high=1.0, shape=(2,), dtype=np.float32)
    return observation, action


class VecEnv(VectorEnv):
    """The agents of one training scene as a `gymnasium.vector.VectorEnv`.

    Episodes end and restart inside the scene (autoreset mode `SAME_STEP`): an agent whose
    episode ended this step returns the first observation of its next episode, with the
    last one in `info["final_obs"]` (mask `info["_final_obs"]`). `info` also carries every
    named reward term (summed over the decision period), `outcome` (per agent, one of
    `aeolus.OUTCOMES`: "running", or how the episode just ended: "reached", "collided",
    "time_limit"), `collision` and `nearest_target_m` per agent.

    Args:
        config: a TOML file, a dict of `TrainingSpec` keys, or None for the defaults (the
            paper's 4 × 4 areas with 2 agents each).
        **overrides: keys that replace those of `config`.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(self, config: Any = None, **overrides: Any) -> None:
        text, base = load_config(config, **overrides)
        self.scene = Scene(text, base)
        self.num_envs = self.scene.num_agents
        self.single_observation_space, self.single_action_space = make_spaces(self.scene)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.layout = json.loads(self.scene.layout_json())
        self.config = json.loads(self.scene.config_json())
        self._seed = self.config["seed"]
        self._guard = EnvGuard(type(self).__name__)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Starts every agent's episode afresh (with `seed`, else the last one given, else
        the configuration's) and returns the first observations. The compiled scene is
        reused: the islands stay those of the configuration's seed; `seed` draws the sea,
        the spawns and the waypoints."""
        if seed is not None:
            # Checked before it is kept: a seed out of range must not poison later resets.
            if not 0 <= int(seed) < 2**64:
                raise ValueError(f"seed {seed}: allowed 0 to 2**64 - 1")
        with self._guard.call("reset"):
            if seed is not None:
                self._seed = int(seed)
            self.action_space.seed(seed)
            obs = self.scene.reset(self._seed)
        return obs, {}

    def step(self, actions):
        """One decision of every agent; `actions` of shape (num_envs, 2) in [−1, 1]."""
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != (self.num_envs, 2):
            raise ValueError(f"actions of shape {a.shape}: expected ({self.num_envs}, 2), one [thrust, yaw] per agent")
        with self._guard.call("step"):
            out = self.scene.step(np.ascontiguousarray(a))
        done = out["terminated"] | out["truncated"]
        info: dict[str, Any] = dict(out["terms"])
        info["outcome"] = _OUTCOME_NAMES[out["outcome"]]
        info["collision"] = out["collision"]
        info["nearest_target_m"] = out["nearest_target_m"]
        if done.any():
            info["final_obs"] = out["final_observations"]
            info["_final_obs"] = done
        return out["observations"], out["rewards"], out["terminated"], out["truncated"], info

    def close_extras(self, **kwargs: Any) -> None:
        """Marks the environment closed: later calls raise `ClosedEnvironmentError`."""
        self._guard.close()

    def stats(self) -> list[dict[str, Any]]:
        """Per-agent totals since the last reset."""
        return json.loads(self.scene.stats_json())
