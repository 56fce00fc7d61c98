"""The training scene and the COLREG benchmark's encounters as RLlib `MultiAgentEnv`s,
registered as `aeolus/Scene` and `aeolus/Encounter`.

Each Ray env runner builds its own scene from the configuration text the driver read (so
a config file need exist on the driver only; the vessel meshes it names must exist at the
same path on every machine, which the built-in ones do).
"""

from __future__ import annotations

import json
from typing import Any, Mapping

import numpy as np
from ray.rllib.env.multi_agent_env import MultiAgentEnv
from ray.tune.registry import register_env

from .._aeolus import ConfigError, set_threads
from .._seeding import SeedStream
from ..config import configured_seed, load_config
from ..encounter import EncounterEnv
from ..parallel import AeolusParallelEnv, _restore_parallel_env
from ..train.ppo_config import PPOConfig
from ..train.trainer import steers_by_course, traffic_actions, traffic_mask

__all__ = ["SCENE_ENV", "ENCOUNTER_ENV", "AeolusMultiAgentEnv", "EncounterMultiAgentEnv", "scene_env_config"]

SCENE_ENV = "aeolus/Scene"
ENCOUNTER_ENV = "aeolus/Encounter"

#: The keys of an `aeolus/Scene` env_config (the rest are RLlib's `EnvContext` fields).
_SCENE_KEYS = {"config", "base", "overrides", "traffic", "traffic_thrust", "threads"}


def scene_env_config(
    config: str | Mapping[str, Any] | None = None,
    traffic: int = 0,
    traffic_thrust: float = 0.1,
    threads: int | None = None,
    **overrides: Any,
) -> dict[str, Any]:
    """The `env_config` of `aeolus/Scene` for a configuration (a TOML file, a mapping of
    `TrainingSpec` keys or None) and overrides, read here once: what travels to the env
    runners is its JSON text and base folder, not the file's path. `threads`: the native
    threads each remote env runner's process steps its scenes with (`aeolus.set_threads`;
    None: one per core, which a machine of several runners would oversubscribe); the
    driver's process keeps its own."""
    text, base = load_config(config, **overrides)
    out: dict[str, Any] = {"config": text, "base": base, "traffic": int(traffic), "traffic_thrust": float(traffic_thrust)}
    if threads is not None:
        out["threads"] = int(threads)
    return out


class AeolusMultiAgentEnv(MultiAgentEnv):
    """The vessels of a training scene as RLlib agents, named as in the PettingZoo env
    (`agent_0`, `agent_1`, …; `aeolus.parallel_env`, whose stepping this wraps).

    An RLlib episode is one PettingZoo episode: every agent's episode starts at `reset`;
    an agent whose own episode ended (waypoint reached, too long in collision: terminated;
    T_max: truncated) leaves, its vessel drifting without thrust, and the episode ends
    when the last one has (`__all__`). Each agent's info carries the named reward terms of
    its decision (`r_n`, `r_s`, `r_d`, `r_x`, `r_c`, `r_col`, …), `outcome`, `is_success`,
    `collision` and `nearest_target_m`; `AeolusCallbacks` turns them into metrics.

    With `traffic` k > 0 the last k vessels of every area are traffic, as in
    `aeolus.train` (`PPOConfig.traffic`): they steer for their waypoints at
    `traffic_thrust` on the trainer's scripted helm and are no RLlib agents.

    Args:
        env_config: `scene_env_config(...)`'s dict (RLlib's `EnvContext`): `config` (the
            configuration's JSON text, or a TOML path or a mapping), `base`, `overrides`,
            `traffic`, `traffic_thrust`, `threads`.
    """

    def __init__(self, env_config: Mapping[str, Any] | None = None) -> None:
        super().__init__()
        cfg = dict(env_config or {})
        _check_keys(cfg, _SCENE_KEYS, SCENE_ENV)
        _runner_threads(env_config, cfg.get("threads"))
        text, base = cfg.get("config"), cfg.get("base")
        if not (isinstance(text, str) and text.lstrip().startswith("{")):
            text, base = load_config(text, **dict(cfg.get("overrides") or {}))
        elif cfg.get("overrides"):
            text, base = load_config(json.loads(text), **dict(cfg["overrides"]))
        self.inner: AeolusParallelEnv = _restore_parallel_env(text, base or ".", SeedStream(configured_seed(text)))
        scene = self.inner.scene
        scene_config = json.loads(scene.config_json())
        per_area = scene_config["agents_per_area"]
        self._course = steers_by_course(scene_config)
        k = int(cfg.get("traffic", 0))
        self.traffic = traffic_mask(per_area, scene.num_agents, k) if k else np.zeros(scene.num_agents, dtype=bool)
        self._helm = PPOConfig(traffic_thrust=float(cfg.get("traffic_thrust", 0.1)))
        self._traffic_names = [a for a, t in zip(self.inner.possible_agents, self.traffic) if t]
        self.possible_agents = [a for a, t in zip(self.inner.possible_agents, self.traffic) if not t]
        self.agents = list(self.possible_agents)
        space = self.inner.observation_space(self.possible_agents[0])
        action = self.inner.action_space(self.possible_agents[0])
        self.observation_spaces = {a: space for a in self.possible_agents}
        self.action_spaces = {a: action for a in self.possible_agents}
        self._traffic_obs: dict[str, np.ndarray] = {}

    @property
    def scene(self):
        """The native `Scene` (its layout, configuration, stats)."""
        return self.inner.scene

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Every agent's episode afresh. `seed` seeds the scene's stream once (RLlib passes
        each env runner's own seed at its first reset); later resets continue it."""
        obs, infos = self.inner.reset(seed=seed, options=options)
        self._traffic_obs = {a: obs.pop(a) for a in self._traffic_names}
        for a in self._traffic_names:
            infos.pop(a, None)
        self.agents = list(self.possible_agents)
        return obs, infos

    def step(self, action_dict: dict[Any, Any]):
        actions = {a: np.clip(np.asarray(v, dtype=np.float64), -1.0, 1.0) for a, v in action_dict.items()}
        if self._traffic_obs:
            names = list(self._traffic_obs)
            helm = traffic_actions(np.stack([self._traffic_obs[a] for a in names]), self._helm, self._course)
            actions.update(zip(names, helm))
        obs, rewards, terms, truncs, infos = self.inner.step(actions)
        for a in self._traffic_names:
            o = obs.pop(a, None)
            done = terms.pop(a, False) | truncs.pop(a, False)
            rewards.pop(a, None)
            infos.pop(a, None)
            if done or o is None:
                self._traffic_obs.pop(a, None)
            else:
                self._traffic_obs[a] = o
        self.agents = [a for a in self.agents if not (terms.get(a, False) or truncs.get(a, False))]
        terms["__all__"] = not self.agents and not any(truncs.values())
        truncs["__all__"] = not self.agents and not terms["__all__"]
        return obs, rewards, terms, truncs, infos

    def close(self) -> None:
        self.inner.close()


class EncounterMultiAgentEnv(MultiAgentEnv):
    """The cases of a COLREG suite (`aeolus/Encounter-v0`, `aeolus.encounter`) as a
    one-agent `MultiAgentEnv` for RLlib's evaluation: the own ship is `agent_0`, on the
    same observation, action and rewards as the training scene's agents, so the training
    policy's module acts in it unchanged. Each episode is the next case of the suite.

    Args:
        env_config: `suite` (`"imazu"`, `"paper"` or a suite file; default imazu),
            `config` (the training scene's JSON text or a mapping of its keys: the
            sensors and observation the policy expects) and `threads`. RLlib merges an
            evaluation's env_config into the training one, so `aeolus/Scene`'s other
            keys are accepted and left unused (the suite sets the targets).
    """

    AGENT = "agent_0"

    def __init__(self, env_config: Mapping[str, Any] | None = None) -> None:
        super().__init__()
        cfg = dict(env_config or {})
        _check_keys(cfg, {"suite", *_SCENE_KEYS}, ENCOUNTER_ENV)
        _runner_threads(env_config, cfg.get("threads"))
        config = cfg.get("config")
        if isinstance(config, str):
            config = json.loads(config) if config.lstrip().startswith("{") else json.loads(load_config(config)[0])
        self.inner = EncounterEnv(cfg.get("suite", "imazu"), dict(config or {}))
        self.possible_agents = [self.AGENT]
        self.agents = list(self.possible_agents)
        self.observation_spaces = {self.AGENT: self.inner.observation_space}
        self.action_spaces = {self.AGENT: self.inner.action_space}

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        obs, info = self.inner.reset(seed=seed, options=options)
        self.agents = list(self.possible_agents)
        return {self.AGENT: obs}, {self.AGENT: info}

    def step(self, action_dict: dict[Any, Any]):
        obs, reward, term, trunc, info = self.inner.step(action_dict[self.AGENT])
        a = self.AGENT
        if term or trunc:
            self.agents = []
        return {a: obs}, {a: reward}, {a: term, "__all__": term}, {a: trunc, "__all__": trunc}, {a: info}

    def close(self) -> None:
        self.inner.close()


def _check_keys(cfg: Mapping[str, Any], allowed: set[str], env: str) -> None:
    """A `ConfigError` naming the first key of `cfg` that `env` does not take."""
    unknown = sorted(set(cfg) - allowed)
    if unknown:
        error = ConfigError(f"unknown env_config key `{unknown[0]}` of {env}: allowed {sorted(allowed)}")
        error.key = unknown[0]
        raise error


def _runner_threads(env_config: Any, threads: Any) -> None:
    """Sets the native threads of this process to `threads` if it is a remote env
    runner's (RLlib's `EnvContext.worker_index` > 0), a process of its own; the driver's
    (index 0, or no `EnvContext`: an env built by hand) keeps its own."""
    if threads is not None and int(getattr(env_config, "worker_index", 0) or 0) > 0:
        set_threads(int(threads))


register_env(SCENE_ENV, AeolusMultiAgentEnv)
register_env(ENCOUNTER_ENV, EncounterMultiAgentEnv)
