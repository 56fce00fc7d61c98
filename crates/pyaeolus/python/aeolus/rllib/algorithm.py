"""RLlib's PPO set up as `aeolus.train` trains: Table 1's hyperparameters (an
`aeolus.train.PPOConfig`), the same network (`AeolusPPOModule`), the same observation
normalisation (`SharedObservationNorm`) and gradient clipping (`AeolusPPOLearner`), one
policy shared by every vessel; and the export of what it learned to the
`policy.safetensors` that `aeolus run` and `aeolus eval` load."""

from __future__ import annotations

import dataclasses
import json
import math
import os
from typing import Any

from ray.rllib.algorithms.ppo import PPOConfig as RLlibPPOConfig
from ray.rllib.core.rl_module.multi_rl_module import MultiRLModuleSpec
from ray.rllib.core.rl_module.rl_module import RLModuleSpec

from ..train.export import export_policy
from ..train.model import ActorCritic, RunningMeanStd
from ..train.ppo_config import PPOConfig
from ..train.trainer import critic_warmup, expert_weights
from .callbacks import AeolusCallbacks
from .env import ENCOUNTER_ENV, SCENE_ENV, AeolusMultiAgentEnv
from .learner import AeolusPPOLearner
from .module import AeolusPPOModule
from .normalise import SharedObservationNorm

__all__ = ["MODULE", "Cluster", "rllib_config", "export", "observation_stats", "policy_module", "start_from"]

#: The one module every vessel's agent maps to.
MODULE = "shared"


@dataclasses.dataclass
class Cluster:
    """Where and how RLlib spreads the training (what `aeolus.train` has no word for)."""

    num_env_runners: int = 1
    """Ray actors stepping scenes (0: the driver steps them)."""
    envs_per_runner: int = 1
    """Scenes each env runner steps."""
    num_learners: int = 0
    """0: the driver updates the network; k > 0: k Ray actors, data-parallel, each taking
    1/k of the buffer."""
    gpus_per_learner: float = 0.0
    """GPUs of each learner actor."""
    restart_failed_runners: bool = True
    """RLlib's fault tolerance: a runner whose machine or process died is replaced and
    sampling goes on. Off, a runner's error ends the run (the tests' choice: an error in
    a scene is a bug to see)."""
    eval_suite: str | None = None
    """A COLREG suite to evaluate on (`imazu`, `paper` or a suite file), every
    `eval_every` iterations (0: never), each case once, deterministically."""
    eval_every: int = 0


class _Config(RLlibPPOConfig):
    """RLlib's PPO configuration, with one check read as RLlib's learner reads the value:
    `minibatch_size` is rows per module (agent decisions), while PPO's `validate` compares
    it with `train_batch_size_per_learner` in env steps, each a decision of every agent,
    and so refuses `aeolus.train`'s minibatch of 2,048 decisions from a buffer of 512 env
    steps of 32 agents. (Counting in agent steps instead, `count_steps_by="agent_steps"`,
    breaks in RLlib 2.61 on an agent that has left its episode: its count is NaN.)"""

    def validate(self) -> None:
        minibatch = self.minibatch_size
        buffer = self.train_batch_size_per_learner
        if isinstance(minibatch, int) and isinstance(buffer, int):
            self.minibatch_size = min(minibatch, buffer)
        try:
            super().validate()
        finally:
            self.minibatch_size = minibatch


def _norm_connector(env=None, spaces=None, device=None):
    return SharedObservationNorm()


def _to_shared(agent_id, episode=None, **kwargs) -> str:
    return MODULE


def rllib_config(
    ppo: PPOConfig, env_config: dict[str, Any], cluster: Cluster | None = None, learners: int | None = None
) -> RLlibPPOConfig:
    """RLlib's `PPOConfig` for `ppo` on `aeolus/Scene` with `env_config`
    (`scene_env_config(...)`), spread as `cluster` says (default: one env runner, the
    update on the driver), evaluating on `aeolus/Encounter` if it names a suite.
    `learners` is the scene's number of learning agents (None: a scene is built to count
    them).

    What maps onto RLlib's names: buffer_size (decisions) → train_batch_size_per_learner
    (env steps: buffer_size // n for n learners a scene), batch_size → minibatch_size,
    epochs → num_epochs, gae_lambda → lambda_, clip → clip_param, entropy_coef →
    entropy_coeff, value_coef → vf_loss_coeff, max_grad_norm → grad_clip (per network);
    no KL penalty, no clip of the value loss (`value_clip` must be None). What differs: RLlib
    standardises the advantages over the whole buffer, not per minibatch; counts its
    buffer in env steps, so a buffer holds fewer decisions while agents that ended their
    episodes wait for the others (an RLlib episode is the PettingZoo env's); and cuts
    trajectories where each runner's sample ends rather than every `time_horizon` steps.
    """
    cluster = cluster or Cluster()
    if learners is None:
        probe = AeolusMultiAgentEnv(env_config)
        learners = len(probe.possible_agents)
        probe.close()
    if ppo.value_clip is not None:
        # RLlib clamps the squared value error, `aeolus.train` clips the value's update:
        # only "no clip" means the same in both.
        from .._aeolus import ConfigError

        error = ConfigError(f"value_clip = {ppo.value_clip}: RLlib has no clip of the value update; allowed None")
        error.key = "value_clip"
        raise error
    if any(expert_weights(ppo)):
        # The expert's actions are asked of the scene between the policy's decision and the
        # step, which RLlib's env runners do not do.
        from .._aeolus import ConfigError

        error = ConfigError(f"expert_coef = {ppo.expert_coef}: only `python -m aeolus.train` has the expert; allowed 0")
        error.key = "expert_coef"
        raise error
    if ppo.base is not None:
        # The base's decisions are asked of the scene before the policy's and added to its
        # action, which RLlib's env runners do not do.
        from .._aeolus import ConfigError

        error = ConfigError(f"base = {ppo.base!r}: only `python -m aeolus.train` has the base controller; allowed None")
        error.key = "base"
        raise error
    if ppo.benchmark is not None:
        # The benchmark runs between updates on the trainer's own network, which the
        # RLlib trainer's loop does not expose.
        from .._aeolus import ConfigError

        error = ConfigError(f"benchmark = {ppo.benchmark!r}: only `python -m aeolus.train` runs it; allowed None")
        error.key = "benchmark"
        raise error
    if critic_warmup(ppo) > 0:
        # The warm-up steps the trainer's own optimiser on the value loss alone, which
        # RLlib's learner does not.
        from .._aeolus import ConfigError

        error = ConfigError(
            f"critic_warmup = {ppo.critic_warmup!r} (init {ppo.init!r} brings no critic): only `python -m aeolus.train` "
            "warms the critic up; allowed 0 (fine-tune with an untrained critic) or an init with a critic"
        )
        error.key = "critic_warmup"
        raise error
    if ppo.policy_coef != 1.0:
        from .._aeolus import ConfigError

        error = ConfigError(f"policy_coef = {ppo.policy_coef}: RLlib's PPO loss is its own; allowed 1")
        error.key = "policy_coef"
        raise error
    config = (
        _Config()
        .environment(SCENE_ENV, env_config=env_config)
        .framework("torch")
        .env_runners(
            num_env_runners=cluster.num_env_runners,
            num_envs_per_env_runner=cluster.envs_per_runner,
            env_to_module_connector=_norm_connector if ppo.normalize_observations else None,
            num_cpus_per_env_runner=1,
        )
        .multi_agent(
            policies={MODULE},
            policy_mapping_fn=_to_shared,
            policies_to_train=[MODULE],
        )
        .rl_module(
            rl_module_spec=MultiRLModuleSpec(
                rl_module_specs={
                    MODULE: RLModuleSpec(
                        module_class=AeolusPPOModule,
                        model_config={"hidden": list(ppo.hidden), "squash": ppo.squash or "clip"},
                    )
                }
            )
        )
        .training(
            lr=ppo.learning_rate,
            gamma=ppo.gamma,
            lambda_=ppo.gae_lambda,
            clip_param=ppo.clip,
            entropy_coeff=ppo.entropy_coef,
            vf_loss_coeff=ppo.value_coef,
            vf_clip_param=math.inf,
            use_kl_loss=False,
            kl_coeff=0.0,
            grad_clip=ppo.max_grad_norm,
            grad_clip_by="global_norm",
            # In env steps, each a decision of every learner still in its episode.
            train_batch_size_per_learner=max(1, ppo.buffer_size // learners // max(1, cluster.num_learners)),
            minibatch_size=ppo.batch_size,
            num_epochs=ppo.epochs,
        )
        .learners(num_learners=cluster.num_learners,
            num_gpus_per_learner=cluster.gpus_per_learner,
            learner_class=AeolusPPOLearner)
        .callbacks(AeolusCallbacks)
        .debugging(seed=ppo.seed)
        .fault_tolerance(restart_failed_env_runners=cluster.restart_failed_runners)
    )
    if cluster.eval_suite and cluster.eval_every > 0:
        from ..encounter import EncounterEnv

        cases = len(EncounterEnv(cluster.eval_suite, json.loads(env_config["config"])).cases)
        config = config.evaluation(
            evaluation_interval=cluster.eval_every,
            evaluation_duration=cases,
            evaluation_duration_unit="episodes",
            evaluation_num_env_runners=0,
            evaluation_config=RLlibPPOConfig.overrides(
                env=ENCOUNTER_ENV,
                env_config={"suite": cluster.eval_suite, "config": env_config["config"]},
                explore=False,
            ),
        )
    return config


def policy_module(algo) -> AeolusPPOModule:
    """The learner's module (the weights the runners receive after each update)."""
    return algo.get_module(MODULE)


def observation_stats(algo) -> RunningMeanStd:
    """The normalisation statistics merged over every env runner (what each holds after
    the last broadcast), as `aeolus.train`'s `RunningMeanStd`."""
    group = algo.env_runner_group
    states = group.foreach_env_runner(
        lambda r: r._env_to_module[SharedObservationNorm][0].get_state(), local_env_runner=True
    )
    states = [s for s in states if s]
    if not states:
        raise RuntimeError("no observation has been normalised yet: train for an iteration first")
    merged = SharedObservationNorm().merge_states(states)
    rms = RunningMeanStd(len(merged["mean"]))
    rms.load_state_dict({"mean": merged["mean"], "var": merged["var"], "count": merged["count"]})
    return rms


def start_from(algo, model: ActorCritic, rms: RunningMeanStd) -> None:
    """Puts `model`'s weights (actor, critic, log-std) in the learner's module and every
    runner's, and `rms` in every runner's normalisation: fine-tuning, as `aeolus.train`'s
    `init` (`aeolus.train.trainer.initial_network` reads one). The optimiser starts
    afresh. The module must have the model's shape and squash (`rllib_config` with its
    hidden sizes and squash)."""
    squash = policy_module(algo).net.squash
    if squash != model.squash:
        raise ValueError(f"the model's squash is {model.squash!r}: the module's is {squash!r}")
    weights = algo.learner_group.get_weights()
    module = dict(weights[MODULE])
    for key, value in model.state_dict().items():
        name = f"net.{key}"
        have = tuple(module[name].shape) if name in module else None
        if have != tuple(value.shape):
            raise ValueError(f"`{name}` of shape {tuple(value.shape)}: the module's is {have}")
        module[name] = value.detach().cpu().numpy()
    weights[MODULE] = module
    algo.learner_group.set_weights(weights)
    group = algo.env_runner_group
    # Waited for (RLlib's default timeout of 0 only sends them).
    group.sync_weights(from_worker_or_learner_group=algo.learner_group, inference_only=True, timeout_seconds=300.0)
    state = {"mean": rms.mean, "var": rms.var, "count": rms.count}
    group.foreach_env_runner(lambda r: r._env_to_module[SharedObservationNorm][0].set_state(state), local_env_runner=True)


def export(algo, path: str | os.PathLike[str], scene: str, ppo: PPOConfig) -> None:
    """Writes the trained actor and the merged normalisation as `aeolus-mlp-v1`
    (`aeolus.train.export_policy`), with the scene's configuration `scene` (JSON) and the
    hyperparameters: the file `aeolus run`, `aeolus eval` and `aeolus.load_policy` take."""
    module = policy_module(algo)
    record = {**dataclasses.asdict(ppo), "trainer": "rllib"}
    export_policy(module.net, observation_stats(algo), path, scene=scene, ppo=json.dumps(record))
