"""Type stubs of the extension module `aeolus._aeolus` (pyo3)."""

from typing import Any

import numpy as np
import numpy.typing as npt

__version__: str
LAYOUT_VERSION: int

class Scene:
    """A batched training scene: every agent of a grid of training areas."""

    def __init__(self, config_json: str = "{}", base: str = ".") -> None:
        """From a JSON object of `TrainingSpec` keys; vessel files relative to `base`.
        Raises ValueError naming a bad or unknown key."""
    @property
    def num_agents(self) -> int: ...
    @property
    def observation_length(self) -> int: ...
    @property
    def max_steps(self) -> int:
        """T_max of eq. (32), physics steps."""
    @property
    def decision_period(self) -> int: ...
    @property
    def time(self) -> float:
        """Simulation time, s."""
    def layout_json(self) -> str:
        """The observation layout (version, named slices with bounds), JSON."""
    def config_json(self) -> str:
        """The whole configuration with defaults filled in, JSON."""
    def observation_bounds(self) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]: ...
    @staticmethod
    def reward_terms() -> list[str]: ...
    def reset(self, seed: int | None = None) -> npt.NDArray[np.float32]:
        """Rebuilds the scene with `seed`; observations (num_agents, observation_length)."""
    def observations(self) -> npt.NDArray[np.float32]: ...
    def step(self, actions: npt.NDArray[np.float64]) -> dict[str, Any]:
        """One decision; `actions` float64 (num_agents, 2). Keys: observations, rewards,
        terminated, truncated, final_observations, collision, nearest_target_m, terms."""
    def stats_json(self) -> str: ...

class Policy:
    """An exported policy (safetensors, `aeolus-mlp-v1`) run by the Rust MLP."""

    def __init__(self, path: str) -> None: ...
    def act(self, observations: npt.NDArray[np.float32]) -> npt.NDArray[np.float64]:
        """Actions (n, 2) for observations (n, observation length)."""

def set_threads(threads: int) -> None:
    """Worker threads of the global pool (once, before building scenes)."""
