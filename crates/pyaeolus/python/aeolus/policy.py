"""Trained policies from Python: `load_policy("builtin:colav")` (the shipped one) or
`load_policy("runs/colav/policy.safetensors")` (one of yours), run by the native MLP.

The loaded policy is a callable from one observation (or a batch) of the layout it was
trained on to its deterministic action in [-1, 1]: (thrust, yaw), or for a policy trained
with `[action] steering = "course"` (`LoadedPolicy.steering`) (thrust, course offset from
the waypoint's bearing over the course range), which a heading loop turns into a yaw;
`aeolus.eval.evaluate` runs it natively, cases in parallel, with the sensors and the
steering it was trained with. A residual policy (`LoadedPolicy.base`, trained with
`[ppo] base`) takes its base controller's action (thrust, yaw) behind the observation and
gives the correction added to it; the base's decisions need the simulator's state, so it
steers a vessel natively only (`aeolus.eval.evaluate`, a scenario's `policy` controller).
"""

from __future__ import annotations

import atexit
import json
import os
import tempfile
from typing import Any

import numpy as np
import numpy.typing as npt

from ._aeolus import Policy, builtin_policies, builtin_policy
from .config import steering

__all__ = ["LoadedPolicy", "builtin_policies", "load_policy", "policy_file"]

BUILTIN = "builtin:"

# The builtin policies written to files by `policy_file`, one file a name for the process,
# removed when it exits.
_written: dict[str, str] = {}


def _remove_written() -> None:
    for path in _written.values():
        try:
            os.remove(path)
        except OSError:
            pass
    _written.clear()


atexit.register(_remove_written)


class LoadedPolicy:
    """An exported policy (`aeolus-mlp-v1`): call it on observations for actions."""

    def __init__(self, source: str | os.PathLike[str]) -> None:
        self.source = os.fspath(source)
        """The built-in name or the file it was loaded from."""
        self.native = Policy(self.source)
        self.observation_length: int = self.native.observation_length

    @property
    def scene(self) -> dict[str, Any] | None:
        """The training scene's configuration the file records (its sensors, rewards,
        encounters...), or None for a file written before it was recorded."""
        text = self.native.scene_json
        return None if text is None else json.loads(text)

    @property
    def base(self) -> dict[str, Any] | None:
        """The controller its actions are added to (`{"kind": "sbmpc", "stand_on_range":
        190.0}`) for a residual policy, or None for one that steers alone."""
        text = self.native.base_json
        return None if text is None else json.loads(text)

    @property
    def steering(self) -> str:
        """What its second action commands: `"yaw"` (the paper's, and every file that does
        not say) or `"course"` (an offset from the waypoint's bearing)."""
        return steering(self.scene)

    def __call__(self, observations: npt.ArrayLike) -> np.ndarray:
        """The action (2,) for one observation, or the actions (n, 2) for n."""
        obs = np.asarray(observations, dtype=np.float32)
        if obs.ndim == 1:
            return self.native.act(obs[None, :])[0]
        return self.native.act(obs)

    def __repr__(self) -> str:
        return f"LoadedPolicy({self.source!r})"


def load_policy(source: str | os.PathLike[str]) -> LoadedPolicy:
    """The policy `source` names: `builtin:NAME` (see `builtin_policies()`) or the path of
    an exported `policy.safetensors`. Raises `aeolus.AssetError` for a missing or broken
    file or an unknown name."""
    return LoadedPolicy(source)


def policy_file(source: str | os.PathLike[str]) -> str:
    """A path to the file `source` names: the path itself, or for `builtin:NAME` the
    shipped policy's bytes written to a temporary file (for readers that want a file,
    such as the trainer's fine-tuning), once a name for the process and removed when it
    exits."""
    text = os.fspath(source)
    if not text.startswith(BUILTIN):
        return text
    name = text[len(BUILTIN) :]
    path = _written.get(name)
    if path is not None and os.path.exists(path):
        return path
    data = builtin_policy(name)
    fd, path = tempfile.mkstemp(prefix="aeolus-", suffix=".safetensors")
    with os.fdopen(fd, "wb") as f:
        f.write(data)
    _written[name] = path
    return path
