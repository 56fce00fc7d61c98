"""`python -m aeolus.rllib_train`: PPO on the training scene with Ray RLlib, its env
runners spread over a Ray cluster (or this machine), with `python -m aeolus.train`'s
options and defaults (Table 1), its observation normalisation, TensorBoard curves and
checkpoints, exporting the same `policy.safetensors`. Needs `aeolus-usv[ray]`.

    python -m aeolus.rllib_train --num-env-runners 2 --config assets/training/easy.toml
    python -m aeolus.rllib_train --address auto --num-env-runners 64 ...   # on a cluster
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from .train.cli import parser as train_parser
from .train.cli import finish, missing, parse, ppo_config, suppress

__all__ = ["main", "parser"]

_OWN = {
    "address",
    "num_env_runners",
    "envs_per_runner",
    "eval_suite",
    "eval_every",
    "runner_threads",
    "num_learners",
    "gpus_per_learner",
}
_DESCRIPTION = (
    "PPO on the Aeolus training scene with Ray RLlib, the scenes stepped by env runners "
    "over a Ray cluster. The hyperparameters, network, normalisation and outputs are "
    "`python -m aeolus.train`'s (defaults: the paper's Table 1). Needs the extra "
    "`aeolus-usv[ray]`."
)


def parser(suppress_defaults: bool = False) -> argparse.ArgumentParser:
    """`aeolus.train`'s options and the cluster's."""
    p = train_parser(prog="python -m aeolus.rllib_train", description=_DESCRIPTION)
    p.set_defaults(out="runs/rllib")
    p.add_argument("--num-env-runners", type=int, default=1, help="Ray actors stepping scenes (0: on the driver)")
    p.add_argument("--envs-per-runner", type=int, default=1, help="scenes each env runner steps")
    p.add_argument(
        "--address",
        default=None,
        help="the Ray cluster to join (auto: the one `ray start` made on this machine); none: a local one",
    )
    p.add_argument(
        "--runner-threads",
        type=int,
        default=1,
        help="native threads each env runner steps its scene with (one per runner's CPU)",
    )
    p.add_argument(
        "--num-learners",
        type=int,
        default=0,
        help="Ray actors that update the network, data-parallel (0: the driver updates)",
    )
    p.add_argument("--gpus-per-learner", type=float, default=0.0, help="GPUs of each learner actor")
    p.add_argument("--eval-suite", default=None, help="COLREG suite to evaluate on (imazu, paper or a suite file)")
    p.add_argument("--eval-every", type=int, default=0, help="iterations between evaluations on --eval-suite (0: none)")
    if suppress_defaults:
        suppress(p)
    return p


def main(argv: list[str] | None = None) -> int:
    a, given = parse(parser, argv)
    try:
        import ray
    except ModuleNotFoundError as e:
        return missing("python -m aeolus.rllib_train", e, "ray", "Ray RLlib, PyTorch, TensorBoard")
    from .rllib import Cluster, scene_env_config
    from .rllib.trainer import train

    for unused in ("collect_threads", "time_horizon"):
        if unused in given:
            option = "--" + unused.replace("_", "-")
            print(f"{option} is aeolus.train's alone: RLlib's runners act on one torch thread each "
                  "and cut trajectories where their samples end", file=sys.stderr)
            return 2
    config = ppo_config(a, given, not_ppo={"config", "out", "resume", *_OWN})
    if config.threads and a.num_learners == 0:
        import torch

        torch.set_num_threads(config.threads)
    env_config = scene_env_config(
        a.config, traffic=config.traffic, traffic_thrust=config.traffic_thrust, threads=a.runner_threads
    )
    init: dict[str, Any] = {"address": a.address} if a.address else {}
    ray.init(**init, include_dashboard=False)
    cluster = Cluster(
        num_env_runners=a.num_env_runners,
        envs_per_runner=a.envs_per_runner,
        num_learners=a.num_learners,
        gpus_per_learner=a.gpus_per_learner,
        eval_suite=a.eval_suite,
        eval_every=a.eval_every,
    )
    return finish(train(config, env_config, out=a.out, resume=a.resume, cluster=cluster))


if __name__ == "__main__":
    sys.exit(main())
