"""The observation normalisation of `aeolus.train`, as an RLlib env-to-module connector
shared by every agent and merged across env runners.

RLlib's own `MeanStdFilter` keeps one filter per agent ID in a multi-agent env and divides
by `std + 1e-8`; the exported policy holds one normalisation for every vessel and the
native controller computes (obs − mean)/√(var + 1e-8) clipped to ±OBS_CLIP
(`aeolus.train.RunningMeanStd`). This connector does exactly that, so that what the module
saw in training is what the Rust controller feeds it.
"""

from __future__ import annotations

from typing import Any, Collection

import numpy as np
from ray.rllib.connectors.connector_v2 import ConnectorV2

from ..train.model import RunningMeanStd

__all__ = ["SharedObservationNorm", "combine"]


def combine(stats: list[tuple[np.ndarray, np.ndarray, float]]) -> tuple[np.ndarray, np.ndarray, float]:
    """Mean, variance and count of the union of samples given as (mean, var, count) each
    (`RunningMeanStd.merge`; zero counts are left out)."""
    stats = [s for s in stats if s[2] > 0]
    union = RunningMeanStd(len(stats[0][0]))
    first_mean, first_var, first_count = stats[0]
    union.mean = np.array(first_mean, dtype=np.float64)
    union.var = np.array(first_var, dtype=np.float64)
    union.count = float(first_count)
    for mean, var, n in stats[1:]:
        union.merge(np.asarray(mean), np.asarray(var), float(n))
    return union.mean, union.var, union.count


class SharedObservationNorm(ConnectorV2):
    """Normalises every agent's newest observation in place in its episode (so that the
    learner trains on what the module acted on), with one running mean and variance for
    all agents, updated first with the observations of this call (as `aeolus.train`
    updates with each step's batch before normalising it).

    Across env runners each runner holds the statistics last broadcast (`global`) and what
    it has seen since (`delta`), and normalises with their union; `merge_states` unites
    the broadcast statistics with every runner's delta, and RLlib broadcasts the result
    back (`set_state`: global = it, delta emptied). A state is {"mean", "var", "count"}
    of the union, plus `global` and `delta` as (mean, var, count) triples.
    """

    def __init__(self, input_observation_space=None, input_action_space=None, *, update_stats: bool = True, **kwargs):
        super().__init__(input_observation_space, input_action_space, **kwargs)
        self.update_stats = update_stats
        #: The statistics normalisation uses: the union of `_global` and `_delta`.
        self.stats: RunningMeanStd | None = None
        self._global: tuple[np.ndarray, np.ndarray, float] | None = None
        self._delta: tuple[np.ndarray, np.ndarray, float] | None = None

    def __call__(self, *, rl_module, batch, episodes, explore=None, shared_data=None, **kwargs) -> Any:
        pending = list(self.single_agent_episode_iterator(episodes))
        if not pending:
            return batch
        raw = np.stack([np.asarray(e.get_observations(indices=-1), dtype=np.float64) for e in pending])
        for e, z in zip(pending, self.observe(raw)):
            e.set_observations(at_indices=-1, new_data=z)
        return batch

    def observe(self, raw: np.ndarray) -> np.ndarray:
        """Observations (n, size) normalised as the module sees them, the statistics
        updated with them first (unless `update_stats` is off)."""
        raw = np.asarray(raw, dtype=np.float64)
        if self.stats is None:
            fresh = RunningMeanStd(raw.shape[1])
            self._global = (fresh.mean, fresh.var, fresh.count)
            self.stats = fresh
        if self.update_stats:
            step = (raw.mean(axis=0), raw.var(axis=0), float(raw.shape[0]))
            self.stats.merge(*step)
            self._delta = step if self._delta is None else combine([self._delta, step])
        return self.stats.normalise(raw)

    def get_state(self, components: str | Collection[str] | None = None, *, not_components=None, **kwargs) -> dict:
        if self.stats is None or self._global is None:
            return {}
        state: dict[str, Any] = {
            "mean": self.stats.mean,
            "var": self.stats.var,
            "count": self.stats.count,
            "global": self._global,
        }
        if self._delta is not None:
            state["delta"] = self._delta
        return state

    def set_state(self, state: dict) -> None:
        if not state:
            return
        self.stats = self.stats or RunningMeanStd(len(state["mean"]))
        self.stats.load_state_dict({"mean": state["mean"], "var": state["var"], "count": state["count"]})
        self._global = (np.asarray(state["mean"]), np.asarray(state["var"]), float(state["count"]))
        self._delta = None

    def merge_states(self, states: list[dict]) -> dict:
        states = [s for s in states if s]
        if not states:
            return self.get_state()
        # Every runner holds the same broadcast statistics; should one have missed a
        # broadcast, the one with the most samples behind it is the newest.
        base = max((s["global"] for s in states), key=lambda g: g[2])
        mean, var, count = combine([base, *(s["delta"] for s in states if "delta" in s)])
        return {"mean": mean, "var": var, "count": count, "global": (mean, var, count)}
