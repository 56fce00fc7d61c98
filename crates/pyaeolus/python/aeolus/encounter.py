"""`aeolus/Encounter-v0`: the encounters of a COLREG suite as a Gymnasium environment.

Each reset starts a case of the suite — the next one in order, or `options={"case": k}` —
with the agent as the own ship, heading for its waypoint while the targets move as the case
says (the Imazu targets hold course and speed). The observation, action, reward and episode
ends are the training scene's (`aeolus.VecEnv`), so a policy trained there can be evaluated
here encounter by encounter; `info["outcome"]` says how the episode ended and
`info["is_success"]` whether the waypoint was reached.
"""

from __future__ import annotations

import json
from typing import Any

import gymnasium as gym
import numpy as np

from ._aeolus import Encounter
from ._guard import EnvGuard
from ._options import check_render_mode

__all__ = ["EncounterEnv"]


class EncounterEnv(gym.Env):
    """The cases of `suite` (`"imazu"`, `"paper"` or a suite file) one after another.

    Args:
        suite: the suite.
        config: a dict of `TrainingSpec` keys for the sensors, observation, rewards and
            actions (a policy's `LoadedPolicy.scene`, so that a course-steering policy's
            actions, `[action] steering = "course"`, are held by the heading loop it was
            trained with).
        render_mode: None (an encounter has no picture while it runs; `aeolus eval`
            draws each case's tracks when it ends).
    """

    metadata = {"render_modes": []}

    def __init__(
        self, suite: str = "imazu", config: dict[str, Any] | None = None, render_mode: str | None = None
    ) -> None:
        self.render_mode = check_render_mode(render_mode, self.metadata["render_modes"])
        self.encounter = Encounter(suite, json.dumps(config or {}))
        self.cases = self.encounter.case_names()
        low, high = self.encounter.observation_bounds()
        self.observation_space = gym.spaces.Box(low=low, high=high, dtype=np.float32)
        self.action_space = gym.spaces.Box(low=-1.0, high=1.0, shape=(2,), dtype=np.float32)
        self._next = 0
        self.case: str | None = None
        self._guard = EnvGuard(type(self).__name__)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Starts the next case (the first after a seed), or `options["case"]`; the sea's
        seed comes from the environment's random stream, which a seed restarts."""
        super().reset(seed=seed)
        if seed is not None:
            self._next = 0
        k = int(options["case"]) if options and "case" in options else self._next
        self._next = (k + 1) % len(self.cases)
        sea_seed = int(self.np_random.integers(0, 2**31 - 1))
        with self._guard.call("reset"):
            obs = self.encounter.reset(k, sea_seed)
        self.case = self.cases[k]
        return obs.copy(), {"case": self.case}

    def step(self, action):
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (2,):
            raise ValueError(f"action of shape {a.shape}: expected (2,), [thrust, yaw] in [-1, 1]")
        a = np.clip(a, -1.0, 1.0)
        with self._guard.call("step"):
            out = self.encounter.step((float(a[0]), float(a[1])))
        outcome = out["outcome"]
        info = dict(out["terms"])
        info.update(outcome=outcome, collision=out["collision"], case=self.case, is_success=outcome == "reached")
        terminated = outcome in ("reached", "collided")
        truncated = outcome == "time_limit"
        return out["observation"].copy(), float(out["reward"]), terminated, truncated, info

    def close(self) -> None:
        """Marks the environment closed: later calls raise `ClosedEnvironmentError`."""
        self._guard.close()
