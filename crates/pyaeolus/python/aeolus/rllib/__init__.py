"""Training on Ray RLlib (the extra `aeolus-usv[ray]`): the training scene as an RLlib
`MultiAgentEnv` registered as `aeolus/Scene` (and the COLREG suites' encounters as
`aeolus/Encounter`, for evaluation), and PPO set up as `aeolus.train` trains, exporting
the same `policy.safetensors`. Importing this module imports Ray; `import aeolus` does not.

    import aeolus.rllib
    from ray.rllib.algorithms.ppo import PPOConfig
    config = PPOConfig().environment("aeolus/Scene", env_config=aeolus.rllib.scene_env_config())

`python -m aeolus.rllib_train` is the command line (`aeolus.rllib.rllib_config` the
configuration it builds).
"""

from __future__ import annotations

from .algorithm import MODULE, Cluster, export, observation_stats, policy_module, rllib_config, start_from
from .callbacks import REWARD_TERMS, AeolusCallbacks
from .env import ENCOUNTER_ENV, SCENE_ENV, AeolusMultiAgentEnv, EncounterMultiAgentEnv, scene_env_config
from .learner import AeolusPPOLearner
from .module import AeolusPPOModule, deterministic_actions
from .normalise import SharedObservationNorm, combine

__all__ = [
    "ENCOUNTER_ENV",
    "MODULE",
    "REWARD_TERMS",
    "SCENE_ENV",
    "AeolusCallbacks",
    "Cluster",
    "AeolusMultiAgentEnv",
    "AeolusPPOLearner",
    "AeolusPPOModule",
    "EncounterMultiAgentEnv",
    "SharedObservationNorm",
    "combine",
    "deterministic_actions",
    "export",
    "observation_stats",
    "policy_module",
    "rllib_config",
    "scene_env_config",
    "start_from",
]
