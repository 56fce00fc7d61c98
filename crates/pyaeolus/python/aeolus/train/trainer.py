"""The PPO loop: collect a buffer from the vector env, compute GAE, optimise the clipped
objective for some epochs of minibatches, log, checkpoint, export."""

from __future__ import annotations

import dataclasses
import json
import math
import os
import sys
import time
from dataclasses import dataclass, field
from typing import Any, NoReturn

import numpy as np
import torch

from ..config import steering
from ..vector import VecEnv
from .benchmark import best_so_far, run_benchmark
from .export import export_policy, has_critic, load_policy
from .interrupt import DeferredInterrupt
from .losses import gae, imitation_loss, ppo_losses
from .model import SQUASHES, ActorCritic, RunningMeanStd
from .ppo_config import PPOConfig

__all__ = ["PPOConfig", "initial_network", "train"]


def _progress(total: int, done: int):
    """A bar of decisions, moved at every collected step (its rate is decisions/s, its
    ETA the rest); a resumed run starts it at `done` without counting those in the rate."""
    try:
        from tqdm import tqdm

        return tqdm(
            total=total,
            initial=done,
            unit="decision",
            unit_scale=True,
            dynamic_ncols=True,
            file=sys.stderr,
            smoothing=0.05,
        )
    except ImportError:  # pragma: no cover - tqdm comes with the train extra
        return None


@dataclass
class _Rollout:
    """One buffer of `steps` decisions of `n` agents, and what the episodes that ended in
    it came to."""

    obs: np.ndarray
    act: np.ndarray
    logp: np.ndarray
    val: np.ndarray
    rew: np.ndarray
    done: np.ndarray
    final: np.ndarray
    """Values of the final observations of truncated episodes (their bootstrap)."""
    expert: np.ndarray
    """The expert's action at each decision (`PPOConfig.expert_coef`; zeros without)."""
    expert_mask: np.ndarray
    """Whether the expert's action counts at each decision (False without an expert)."""
    returns: list[float] = field(default_factory=list)
    length_ratios: list[float] = field(default_factory=list)
    reached: int = 0
    term_sums: dict[str, float] = field(default_factory=dict)
    env_s: float = 0.0
    """Wall time inside `env.step` (the simulator), s."""
    act_s: float = 0.0
    """Wall time of the rest of the collection (the policy's sampling, the bookkeeping), s."""

    @classmethod
    def empty(cls, steps: int, n: int, obs_size: int) -> _Rollout:
        z = lambda *shape: np.zeros(shape, dtype=np.float32)  # noqa: E731
        return cls(
            z(steps, n, obs_size),
            z(steps, n, 2),
            z(steps, n),
            z(steps, n),
            z(steps, n),
            z(steps, n),
            z(steps, n),
            z(steps, n, 2),
            np.zeros((steps, n), dtype=bool),
        )


class _Episodes:
    """Each agent's running return and length since its episode began."""

    def __init__(self, n: int, max_steps: int, decision: int) -> None:
        self.ret = np.zeros(n)
        self.steps = np.zeros(n)
        self.max_steps, self.decision = max_steps, decision

    def add(self, reward: np.ndarray, done: np.ndarray, outcome: np.ndarray, buf: _Rollout) -> None:
        self.ret += reward
        self.steps += 1
        for i in np.flatnonzero(done):
            buf.returns.append(self.ret[i])
            buf.length_ratios.append(self.steps[i] * self.decision / self.max_steps)
            buf.reached += int(outcome[i] == "reached")
            self.ret[i] = 0.0
            self.steps[i] = 0


def _features(obs: np.ndarray, rms: RunningMeanStd, config: PPOConfig, update: bool) -> np.ndarray:
    """The network's input: observations normalised by the running statistics (updated
    first, with `update`), or as they are."""
    if not config.normalize_observations:
        return obs.astype(np.float32)
    if update:
        rms.update(obs)
    return rms.normalise(obs)


def traffic_mask(agents_per_area: int, agents: int, traffic: int) -> np.ndarray:
    """Which agents are traffic (`PPOConfig.traffic`): the last `traffic` of each area's
    `agents_per_area` (agents are numbered area by area)."""
    if not 0 <= traffic < agents_per_area:
        from .._aeolus import ConfigError

        error = ConfigError(f"traffic = {traffic}: allowed 0 to {agents_per_area - 1} (agents_per_area − 1)")
        error.key = "traffic"
        raise error
    return np.arange(agents) % agents_per_area >= agents_per_area - traffic


def bound_weights(bound_coef: Any, actions: int = 2) -> list[float]:
    """`PPOConfig.bound_coef` as one weight per action ([thrust, yaw]): a number for every
    action, or a list of `actions` numbers; each finite and ≥ 0, else a `ConfigError`
    naming `bound_coef`."""
    return _action_weights(bound_coef, "bound_coef", actions)


def _action_weights(value: Any, key: str, actions: int = 2) -> list[float]:
    """A weight option (`bound_coef`, `expert_coef`) as one weight per action."""
    weights = list(value) if isinstance(value, (list, tuple)) else [value] * actions
    ok = len(weights) == actions and all(
        isinstance(w, (int, float)) and not isinstance(w, bool) and math.isfinite(w) and w >= 0 for w in weights
    )
    if not ok:
        _config_error(key, f"{key} = {value!r}: allowed a finite number ≥ 0, or a list of {actions} (thrust, yaw)")
    return [float(w) for w in weights]


def _config_error(key: str, message: str) -> NoReturn:
    """Raises a `ConfigError` naming `key`."""
    from .._aeolus import ConfigError

    error = ConfigError(message)
    error.key = key
    raise error


#: Where the expert's advice counts (`PPOConfig.expert_scope`).
EXPERT_SCOPES = ("all", "course_keeping")


def expert_weights(config: PPOConfig) -> list[float]:
    """`PPOConfig.expert_coef` as one weight per action, the expert's other settings
    checked (each bad one a `ConfigError` naming it); all zero when the expert is off."""
    weights = _action_weights(config.expert_coef, "expert_coef")
    if config.expert_scope not in EXPERT_SCOPES:
        _config_error("expert_scope", f"expert_scope {config.expert_scope!r}: allowed one of {', '.join(EXPERT_SCOPES)}")
    v = config.expert_speed
    if v is not None and not (isinstance(v, (int, float)) and math.isfinite(v) and 0.0 < v <= 50.0):
        _config_error("expert_speed", f"expert_speed {v!r}: allowed (0, 50] m/s, or None (the learner's own)")
    r = config.expert_stand_on_range
    if r is not None and not (isinstance(r, (int, float)) and math.isfinite(r) and r >= 0.0):
        _config_error("expert_stand_on_range", f"expert_stand_on_range {r!r}: allowed a distance ≥ 0 m, or None")
    if not (math.isfinite(config.expert_land_range) and config.expert_land_range >= 0.0):
        _config_error("expert_land_range", f"expert_land_range {config.expert_land_range}: allowed a distance ≥ 0 m")
    if not (isinstance(config.policy_coef, (int, float)) and 0.0 <= config.policy_coef <= 1.0):
        _config_error("policy_coef", f"policy_coef {config.policy_coef!r}: allowed [0, 1]")
    if config.policy_coef == 0.0 and not any(weights):
        _config_error("policy_coef", "policy_coef 0 without expert_coef: nothing would train the policy")
    return weights


def traffic_actions(obs: np.ndarray, config: PPOConfig, course: bool = False) -> np.ndarray:
    """The traffic's helm: steer for the waypoint (yaw ∝ the heading error β, the
    observation's index 1) at `traffic_thrust`, avoiding nobody. With `course` (the scene's
    `[action] steering = "course"`), the course offset zero: the waypoint's bearing, which
    the scene's heading loop holds."""
    yaw = np.zeros(len(obs)) if course else np.clip(4.0 * obs[:, 1], -1.0, 1.0)
    return np.stack([np.full(len(obs), config.traffic_thrust), yaw], axis=1)


def steers_by_course(scene_config: dict[str, Any]) -> bool:
    """Whether a scene's second action is a course offset (`[action] steering`)."""
    return steering(scene_config) == "course"


TRAFFIC_HELMS = ("waypoint", "sbmpc")


def check_benchmark(config: PPOConfig) -> None:
    """A benchmark's cadence and repeats are whole and positive, and its suite is one the
    benchmark knows (checked by loading it: a bad file is named before training)."""
    if config.benchmark is None:
        return
    for key in ("benchmark_every", "benchmark_repeat"):
        value = getattr(config, key)
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            _config_error(key, f"`{key}` = {value!r}: allowed a whole number of at least 1")
    from .._aeolus import Encounter

    try:
        Encounter(str(config.benchmark), "{}")
    except Exception as e:
        _config_error("benchmark", f"`benchmark` = {config.benchmark!r}: {e}")


def check_traffic_helm(config: PPOConfig) -> None:
    """A `traffic_helm` not in `TRAFFIC_HELMS`, or an `sbmpc` traffic speed outside
    (0, 50] m/s, is a `ConfigError` naming it."""
    if config.traffic_helm not in TRAFFIC_HELMS:
        _config_error("traffic_helm", f"traffic_helm {config.traffic_helm!r}: allowed one of {', '.join(TRAFFIC_HELMS)}")
    if config.traffic_helm == "sbmpc" and not (math.isfinite(config.traffic_speed) and 0.0 < config.traffic_speed <= 50.0):
        _config_error("traffic_speed", f"traffic_speed {config.traffic_speed}: allowed (0, 50] m/s")


#: The controllers a residual policy's actions can be added to (`PPOConfig.base`).
BASES = ("sbmpc",)

#: The inputs a base adds to the network's observation: its thrust and yaw (the native
#: controller's `aeolus_sim::policy::BASE_OBSERVATIONS`).
BASE_OBSERVATIONS = 2


def check_base(config: PPOConfig, scene_config: dict[str, Any]) -> None:
    """A `base` not in `BASES`, a bad `base_stand_on_range` or `base_land_distance`, or a
    base over a scene that steers by course, is a `ConfigError` naming it."""
    if config.base is None:
        return
    if config.base not in BASES:
        _config_error("base", f"base {config.base!r}: allowed one of {', '.join(BASES)}, or None")
    r = config.base_stand_on_range
    if r is not None and not (isinstance(r, (int, float)) and math.isfinite(r) and r >= 0.0):
        _config_error("base_stand_on_range", f"base_stand_on_range {r!r}: allowed a distance ≥ 0 m, or None")
    d = config.base_land_distance
    if not (isinstance(d, (int, float)) and math.isfinite(d) and d >= 0.0):
        _config_error("base_land_distance", f"base_land_distance {d!r}: allowed a distance ≥ 0 m")
    if steers_by_course(scene_config):
        _config_error("base", 'base needs a scene steering by yaw: `[action] steering = "yaw"`')


def base_metadata(config: PPOConfig) -> str | None:
    """The exported file's `base` metadata (JSON) for `config.base`, or None."""
    if config.base is None:
        return None
    return json.dumps(
        {
            "kind": config.base,
            "stand_on_range": config.base_stand_on_range,
            "land_distance": float(config.base_land_distance),
        }
    )


def _base_step(env, learners: np.ndarray, config: PPOConfig, cruise: float | None) -> np.ndarray | None:
    """The base controller's decision (thrust, yaw) for each learner in the present state
    (`config.base`; None without), executed: it keeps its behaviour and helm for the next."""
    if config.base is None:
        return None
    return env.sbmpc_actions(learners, cruise, config.base_stand_on_range, config.base_land_distance)


def _learning(env, traffic: np.ndarray | None) -> np.ndarray:
    """The mask of the agents that learn: all, or those that are not `traffic`."""
    return np.ones(env.num_envs, dtype=bool) if traffic is None else ~traffic


def _with_base(obs: np.ndarray, base: np.ndarray | None) -> np.ndarray:
    """The network's observation: the scene's, and the base's action behind it."""
    return obs if base is None else np.concatenate([obs, base.astype(obs.dtype)], axis=1)


def _traffic_step(env, obs: np.ndarray, traffic: np.ndarray, config: PPOConfig, course: bool) -> np.ndarray:
    """The actions of the traffic agents (the mask `traffic`) by `config.traffic_helm`, in
    the scene's action space (`course`: its second action a course offset)."""
    if config.traffic_helm == "sbmpc":
        return env.sbmpc_actions(np.flatnonzero(traffic), config.traffic_speed)
    return traffic_actions(obs[traffic], config, course)


def _collect(
    env, model, rms, config, obs, episodes: _Episodes, steps: int, bar=None, traffic=None, stop=None, course=False,
    base=None, cruise=None,
):
    """Runs the current policy for `steps` decisions from `obs` (moving `bar`), the agents
    of the mask `traffic` on `traffic_actions` and left out of the buffer, and with
    `config.base` the learners' actions added to the base's `base` (decided on `obs`);
    returns the buffer, the observations after it and the base's decision on them."""
    learn = _learning(env, traffic)
    extra = 0 if base is None else BASE_OBSERVATIONS
    buf = _Rollout.empty(steps, int(learn.sum()), obs.shape[1] + extra)
    actions = np.zeros((env.num_envs, 2))
    use_expert = any(expert_weights(config))
    learners = np.flatnonzero(learn)
    c0 = time.perf_counter()
    for t in range(steps):
        if stop is not None:
            stop.check()
        x = _features(_with_base(obs[learn], base), rms, config, update=True)
        with torch.no_grad():
            xt = torch.from_numpy(x)
            dist = model.distribution(xt)
            action = dist.sample()
            logp = dist.log_prob(action).sum(-1)
            value = model.value(xt)
        act = action.numpy()
        actions[learn] = np.clip(act, -1.0, 1.0)
        if base is not None:
            # The residual on its base, clipped as the native controller clips it.
            actions[learn] = np.clip(actions[learn] + base, -1.0, 1.0)
        if use_expert:
            # The expert's advice on the state the policy acted in, before the step.
            advice, acting = env.sbmpc_advice(learners, config.expert_speed, config.expert_stand_on_range)
            buf.expert[t] = advice
            counts = env.nearest_land(learners) >= config.expert_land_range
            if config.expert_scope == "course_keeping":
                counts &= ~acting
            buf.expert_mask[t] = counts
        if traffic is not None:
            actions[traffic] = _traffic_step(env, obs, traffic, config, course)
        e0 = time.perf_counter()
        next_obs, reward, term, trunc, info = env.step(actions)
        buf.env_s += time.perf_counter() - e0
        reward, term, trunc = reward[learn], term[learn], trunc[learn]
        buf.obs[t], buf.act[t], buf.logp[t], buf.val[t] = x, act, logp.numpy(), value.numpy()
        buf.rew[t] = reward
        done = term | trunc
        buf.done[t] = done
        # Truncated episodes bootstrap from their final observation's value.
        if trunc.any():
            # A truncated episode's last state has no base decision of its own (the scene
            # has begun the next episode): the one acted on stands in for it.
            fx = _features(_with_base(info["final_obs"][learn], base), rms, config, update=False)
            with torch.no_grad():
                fv = model.value(torch.from_numpy(fx.astype(np.float32))).numpy()
            buf.final[t] = np.where(trunc & ~term, fv, 0.0)
        for name in ("r_n", "r_s", "r_d", "r_x", "r_c", "r_col"):
            buf.term_sums[name] = buf.term_sums.get(name, 0.0) + float(info[name][learn].mean())
        episodes.add(reward, done, info["outcome"][learn], buf)
        obs = next_obs
        base = _base_step(env, learners, config, cruise)
        if bar is not None:
            bar.update(int(learn.sum()))
    buf.act_s = time.perf_counter() - c0 - buf.env_s
    return buf, obs, base


def _advantages(buf: _Rollout, model, rms, config: PPOConfig, obs: np.ndarray):
    """GAE advantages and returns over segments of at most `time_horizon` steps, each
    bootstrapped at its end (the last with the value of `obs`)."""
    x_last = _features(obs, rms, config, update=False)
    with torch.no_grad():
        last_val = model.value(torch.from_numpy(x_last))
    rew, val, dn, fin = map(torch.from_numpy, (buf.rew, buf.val, buf.done, buf.final))
    steps = rew.shape[0]
    adv = torch.zeros_like(rew)
    ret = torch.zeros_like(rew)
    for s in range(0, steps, config.time_horizon):
        e = min(steps, s + config.time_horizon)
        boot = last_val if e == steps else val[e]
        a, r = gae(rew[s:e], val[s:e], dn[s:e], boot, config.gamma, config.gae_lambda, fin[s:e])
        adv[s:e], ret[s:e] = a, r
    return val, adv, ret


def _optimise(
    model, optimiser, buf: _Rollout, val, adv, ret, config: PPOConfig, stop=None, critic_only: bool = False
) -> dict[str, float]:
    """`epochs` passes of minibatch steps on the clipped objective; the last losses. With
    `critic_only` (`PPOConfig.critic_warmup`), the steps descend the value loss alone: the
    actor and its log-std get no gradient, which Adam leaves as they are."""
    bound = bound_weights(config.bound_coef)
    expert = expert_weights(config)
    flat = lambda a: a.reshape(a.shape[0] * a.shape[1], *a.shape[2:])  # noqa: E731
    b_expert = torch.from_numpy(flat(buf.expert))
    b_expert_mask = torch.from_numpy(flat(buf.expert_mask))
    b_obs = torch.from_numpy(flat(buf.obs))
    b_act = torch.from_numpy(flat(buf.act))
    b_logp = torch.from_numpy(flat(buf.logp))
    b_val = flat(val)
    b_adv, b_ret = flat(adv), flat(ret)
    stats: dict[str, float] = {}
    total = b_obs.shape[0]
    mb = min(config.batch_size, total)
    for _ in range(config.epochs):
        order = torch.randperm(total)
        for s in range(0, total, mb):
            if stop is not None:
                stop.check()
            idx = order[s : s + mb]
            dist = model.distribution(b_obs[idx])
            new_logp = dist.log_prob(b_act[idx]).sum(-1)
            a = b_adv[idx]
            a = (a - a.mean()) / (a.std() + 1e-8)
            losses = ppo_losses(
                new_logp,
                b_logp[idx],
                a,
                model.value(b_obs[idx]),
                b_val[idx],
                b_ret[idx],
                dist.entropy().sum(-1),
                config.clip,
                config.value_clip,
                config.entropy_coef,
                config.value_coef,
                dist.mean,
                bound,
                config.policy_coef,
            )
            if any(expert):
                losses["imitation_loss"] = imitation_loss(dist.mean, b_expert[idx], b_expert_mask[idx], expert)
                losses["loss"] = losses["loss"] + losses["imitation_loss"]
            if critic_only:
                losses["loss"] = config.value_coef * losses["value_loss"]
            optimiser.zero_grad()
            losses["loss"].backward()
            # Actor and critic are clipped apart: the value loss, in squared returns, would
            # otherwise own the joint norm and starve the policy's gradient.
            torch.nn.utils.clip_grad_norm_([*model.actor.parameters(), model.log_std], config.max_grad_norm)
            torch.nn.utils.clip_grad_norm_(model.critic.parameters(), config.max_grad_norm)
            optimiser.step()
            for k, v in losses.items():
                stats[k] = float(v.detach())
    return stats


def _record(
    update: int, steps_done: int, total: int, elapsed: float, buf: _Rollout, stats, update_s: float
) -> dict[str, Any]:
    """One update's statistics, as logged and returned in the history; `elapsed` is the
    update's wall time (collection and optimisation) and `update_s` the optimisation's."""
    returns, ratios = buf.returns, buf.length_ratios
    return {
        "update": update,
        "steps": steps_done,
        "steps_per_s": total / max(elapsed, 1e-9),
        # Where the update's wall time went: the simulator, the rest of the collection (the
        # policy's sampling, the bookkeeping), and the optimisation (GAE and the epochs).
        "time/env_s": buf.env_s,
        "time/act_s": buf.act_s,
        "time/update_s": update_s,
        "episodes": len(returns),
        "mean_return": float(np.mean(returns)) if returns else float("nan"),
        "mean_length_ratio": float(np.mean(ratios)) if ratios else float("nan"),
        # NaN, as the means above, where no episode ended: 0.0 would read as all failed.
        "success_rate": buf.reached / len(returns) if returns else float("nan"),
        **{f"reward/{k}": v / buf.rew.shape[0] for k, v in buf.term_sums.items()},
        # The share of decisions the expert's advice counted in (0 without an expert).
        "expert_share": float(buf.expert_mask.mean()),
        **stats,
    }


#: Record keys by prefix, and the TensorBoard section each prefix is written under.
_SECTIONS = {"reward/": "Reward/", "benchmark/": "Benchmark/"}


def _write_sections(writer, record: dict[str, Any], step: int) -> None:
    """The record's `reward/…` and `benchmark/…` entries, each under its section."""
    for k, v in record.items():
        for prefix, section in _SECTIONS.items():
            if k.startswith(prefix):
                writer.add_scalar(section + k[len(prefix) :], v, step)


def _write_tensorboard(writer, record: dict[str, Any]) -> None:
    steps_done = record["steps"]
    if record["episodes"]:
        writer.add_scalar("Environment/Cumulative Reward", record["mean_return"], steps_done)
        writer.add_scalar("Environment/Episode Length Ratio", record["mean_length_ratio"], steps_done)
        writer.add_scalar("Environment/Waypoint Success Rate", record["success_rate"], steps_done)
    for k in ("policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction", "imitation_loss"):
        if k in record:
            writer.add_scalar(f"Losses/{k}", record[k], steps_done)
    _write_sections(writer, record, steps_done)
    writer.add_scalar("Throughput/steps_per_s", record["steps_per_s"], steps_done)
    spent = record["time/env_s"] + record["time/act_s"] + record["time/update_s"]
    for k in ("env", "act", "update"):
        writer.add_scalar(f"Throughput/{k}_share", record[f"time/{k}_s"] / max(spent, 1e-9), steps_done)
    if "imitation_loss" in record:
        writer.add_scalar("Expert/share", record["expert_share"], steps_done)


def _open_run(out: str | None, resume: bool, model, optimiser, rms):
    """The run's TensorBoard writer (None without `out` or tensorboard) and, with `resume`,
    the checkpoint's state loaded; returns (writer, steps done, updates done)."""
    if not out:
        return None, 0, 0
    os.makedirs(out, exist_ok=True)
    writer_type: Any
    try:
        from torch.utils.tensorboard import SummaryWriter as writer_type
    except ImportError:  # pragma: no cover - tensorboard comes with the train extra
        writer_type = None
    ckpt = os.path.join(out, "checkpoint.pt")
    steps, updates = 0, 0
    if resume and os.path.exists(ckpt):
        state = torch.load(ckpt, weights_only=False)
        model.load_state_dict(state["model"])
        optimiser.load_state_dict(state["optimiser"])
        rms.load_state_dict(state["rms"])
        steps, updates = state["steps"], state["update"]
    # On resume, points logged after the checkpoint (a run killed between two) are purged,
    # so that the curves have no duplicates.
    writer = None if writer_type is None else writer_type(os.path.join(out, "tb"), purge_step=steps or None)
    return writer, steps, updates


def _checkpoint_network(out: str | None) -> tuple[list[int], str] | None:
    """The hidden layer sizes and the squash of the network in `out`'s checkpoint, if
    there is one: a resumed run goes on with that network whatever `--hidden` says."""
    ckpt = os.path.join(out, "checkpoint.pt") if out else None
    if ckpt is None or not os.path.exists(ckpt):
        return None
    saved = torch.load(ckpt, weights_only=False).get("config", {})
    hidden = saved.get("hidden")
    return ([int(h) for h in hidden], saved.get("squash") or "clip") if hidden else None


def critic_warmup(config: PPOConfig) -> int:
    """`PPOConfig.critic_warmup` as a number of updates: as set, or 10 when `init` is an
    exported file without a critic and 0 otherwise; a bad value is a `ConfigError`
    naming it."""
    w = config.critic_warmup
    if w is not None:
        if isinstance(w, bool) or not isinstance(w, int) or w < 0:
            _config_error("critic_warmup", f"critic_warmup = {w!r}: allowed a whole number ≥ 0, or None")
        return w
    if config.init is None:
        return 0
    from ..policy import policy_file

    path = policy_file(config.init)
    return 0 if path.endswith(".pt") or has_critic(path) else 10


def initial_network(config: PPOConfig, obs_size: int) -> tuple[ActorCritic, RunningMeanStd]:
    """The network and normalisation to start from: `config.init`'s (see `PPOConfig.init`),
    or fresh ones of `config.hidden`, with the log standard deviation
    `config.init_log_std` where it is set, and `config.squash`. A policy for another
    observation length is a `ConfigError` naming `init`, a log std that is not finite one
    naming `init_log_std`, an unknown squash one naming `squash`."""
    from .._aeolus import ConfigError

    if config.squash is not None and config.squash not in SQUASHES:
        error = ConfigError(f"squash {config.squash!r}: allowed one of {', '.join(SQUASHES)}")
        error.key = "squash"
        raise error
    if config.init_log_std is not None and not math.isfinite(config.init_log_std):
        error = ConfigError(f"init_log_std {config.init_log_std}: allowed a finite number")
        error.key = "init_log_std"
        raise error
    model, rms = _loaded_network(config, obs_size)
    if config.init_log_std is not None:
        with torch.no_grad():
            model.log_std.fill_(config.init_log_std)
    return model, rms


def _loaded_network(config: PPOConfig, obs_size: int) -> tuple[ActorCritic, RunningMeanStd]:
    if config.init is None:
        return ActorCritic(obs_size, 2, config.hidden, config.squash or "clip"), RunningMeanStd(obs_size)
    from .._aeolus import ConfigError
    from ..policy import policy_file

    path = policy_file(config.init)
    if path.endswith(".pt"):
        state = torch.load(path, weights_only=False)
        hidden = list(state["config"]["hidden"])
        squash = config.squash or state["config"].get("squash") or "clip"
        model = ActorCritic(int(state["model"]["actor.0.weight"].shape[1]), 2, hidden, squash)
        model.load_state_dict(state["model"])
        rms = RunningMeanStd(int(state["model"]["actor.0.weight"].shape[1]))
        rms.load_state_dict(state["rms"])
    else:
        model, rms = load_policy(path)
        model.squash = config.squash or model.squash
    inputs = len(rms.mean)
    if inputs != obs_size:
        # A residual policy takes its base's two actions besides the scene's observation.
        hint = ""
        if config.base is None and inputs == obs_size + BASE_OBSERVATIONS:
            hint = " (a residual policy's, with its base's 2: the run needs `[ppo] base`)"
        elif config.base is not None and inputs + BASE_OBSERVATIONS == obs_size:
            hint = " (with `[ppo] base`'s 2: a policy that steers alone has none)"
        error = ConfigError(f"init `{config.init}` takes {inputs} observations; this scene gives {obs_size}{hint}")
        error.key = "init"
        raise error
    return model, rms


def _judge(
    config: PPOConfig, model, rms, scene: str, out: str | None, update: int, steps: int, best, base: str | None = None
) -> tuple[dict[str, float], dict[str, Any] | None]:
    """The benchmark of the policy as it stands (`config.benchmark`), as `benchmark/KEY`
    entries of a record with its wall time, and the best record so far."""
    b0 = time.perf_counter()
    tallies, best = run_benchmark(
        lambda path: export_policy(model, rms, path, scene=scene, ppo=json.dumps(dataclasses.asdict(config)), base=base),
        str(config.benchmark),
        config.benchmark_repeat,
        out,
        update,
        steps,
        best,
    )
    judged = {f"benchmark/{k}": v for k, v in tallies.items()}
    judged["benchmark/wall_s"] = time.perf_counter() - b0
    return judged, best


def _save(
    out: str,
    model,
    optimiser,
    rms,
    steps_done: int,
    update: int,
    config: PPOConfig,
    scene: str | None = None,
    base: str | None = None,
) -> None:
    """The checkpoint (everything `--resume` needs) and the exported policy, with the
    scene's configuration `scene` (JSON) and the hyperparameters in its metadata."""
    torch.save(
        {
            "model": model.state_dict(),
            "optimiser": optimiser.state_dict(),
            "rms": rms.state_dict(),
            "steps": steps_done,
            "update": update,
            "config": dataclasses.asdict(config),
        },
        os.path.join(out, "checkpoint.pt"),
    )
    policy = os.path.join(out, "policy.safetensors")
    export_policy(model, rms, policy, scene=scene, ppo=json.dumps(dataclasses.asdict(config)), base=base)
    # safetensors writes through a private temporary file (mode 0600): give the policy the
    # permissions of any file the user creates.
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(policy, 0o666 & ~umask)


def train(
    env: VecEnv,
    config: PPOConfig,
    out: str | None = None,
    resume: bool = False,
    log: Any = None,
) -> dict[str, Any]:
    """Trains a policy on `env`; writes TensorBoard logs, checkpoints and
    `policy.safetensors` under `out` when given. Returns the final model, normalisation, a
    history of per-update statistics and, with `config.benchmark`, the benchmark of the
    policy it started from (`benchmark_start`; None on `--resume`)."""
    torch.manual_seed(config.seed)
    bound_weights(config.bound_coef)
    expert_weights(config)
    check_traffic_helm(config)
    check_benchmark(config)
    warmup = critic_warmup(config)
    scene_config = json.loads(env.scene.config_json())
    check_base(config, scene_config)
    base_meta = base_metadata(config)
    if config.threads:
        torch.set_num_threads(config.threads)
    update_threads = torch.get_num_threads()
    collect_threads = config.collect_threads or update_threads
    traffic = traffic_mask(scene_config["agents_per_area"], env.num_envs, config.traffic) if config.traffic else None
    course = steers_by_course(scene_config)
    n = env.num_envs - (0 if traffic is None else int(traffic.sum()))
    shape = env.single_observation_space.shape
    assert shape is not None
    obs_size = shape[0] + (0 if config.base is None else BASE_OBSERVATIONS)
    resumed = _checkpoint_network(out) if resume else None
    if resumed is not None:
        # The checkpoint holds the network: its shape and squash, not the options', and no
        # init.
        config = dataclasses.replace(config, hidden=resumed[0], squash=resumed[1], init=None)
    model, rms = initial_network(config, obs_size)
    if config.init is not None:
        config = dataclasses.replace(config, hidden=list(model.hidden), squash=model.squash)
    optimiser = torch.optim.Adam(model.parameters(), lr=config.learning_rate, eps=1e-5)
    scene = env.scene.config_json()
    writer, steps_done, update = _open_run(out, resume, model, optimiser, rms)
    rollout = max(1, config.buffer_size // n)
    obs, _ = env.reset(seed=config.seed + update)
    learner_ids = np.flatnonzero(_learning(env, traffic))
    cruise = (scene_config.get("action") or {}).get("cruise_speed")
    base = _base_step(env, learner_ids, config, cruise)
    episodes = _Episodes(n, env.scene.max_steps, env.scene.decision_period)
    history: list[dict[str, Any]] = []
    # A run that goes on compares with its own kept policy; a new run in the same folder
    # starts afresh (and overwrites it at its first benchmark).
    best = best_so_far(out) if resume else None
    start: dict[str, float] | None = None
    if config.benchmark is not None and steps_done == 0:
        # The policy a run starts from is judged first, so that a stage that only makes
        # it worse keeps where it began.
        start, best = _judge(config, model, rms, scene, out, 0, 0, best, base_meta)
        if writer is not None:
            _write_sections(writer, start, 0)
    bar = _progress(config.total_steps, steps_done)
    t0 = last_save = time.perf_counter()
    interrupted = False
    # Ctrl-C (or SIGTERM, SIGHUP) stops at the next step or minibatch, not inside
    # TensorBoard's writer.
    stop = DeferredInterrupt()
    try:
        with stop:
            while steps_done < config.total_steps:
                # The last buffer is cut to what is left (in whole steps of every agent).
                steps = min(rollout, -(-(config.total_steps - steps_done) // n))
                torch.set_num_threads(collect_threads)
                buf, obs, base = _collect(
                    env, model, rms, config, obs, episodes, steps, bar, traffic, stop, course, base, cruise
                )
                torch.set_num_threads(update_threads)
                u0 = time.perf_counter()
                learners = _with_base(obs if traffic is None else obs[~traffic], base)
                val, adv, ret = _advantages(buf, model, rms, config, learners)
                # Counted in the run's updates, so that a run resumed during its warm-up
                # finishes it.
                warming = update < warmup
                stats = _optimise(model, optimiser, buf, val, adv, ret, config, stop, critic_only=warming)
                stats["critic_only"] = float(warming)
                update_s = time.perf_counter() - u0
                total = steps * n
                steps_done += total
                update += 1
                record = _record(update, steps_done, total, time.perf_counter() - t0, buf, stats, update_s)
                if config.benchmark is not None and (
                    update % config.benchmark_every == 0 or steps_done >= config.total_steps
                ):
                    judged, best = _judge(config, model, rms, scene, out, update, steps_done, best, base_meta)
                    record.update(judged)
                t0 = time.perf_counter()
                history.append(record)
                if writer is not None:
                    _write_tensorboard(writer, record)
                if log is not None:
                    log(record)
                if bar is not None:
                    postfix = {"ret": f"{record['mean_return']:.2f}", "succ": f"{record['success_rate']:.2f}"}
                    if best is not None:
                        postfix["best"] = f"{best['tallies']['success_rate']:.2f}"
                    bar.set_postfix(postfix)
                due = time.perf_counter() - last_save >= 60.0 * config.checkpoint_minutes
                if out and (due or update % config.checkpoint_every == 0 or steps_done >= config.total_steps):
                    _save(out, model, optimiser, rms, steps_done, update, config, scene, base_meta)
                    last_save = time.perf_counter()
    except KeyboardInterrupt:
        # Stopped: the updates done so far are kept (the buffer being collected is not).
        interrupted = True
        if out:
            _save(out, model, optimiser, rms, steps_done, update, config, scene, base_meta)
            print(f"\ninterrupted: checkpoint of {steps_done} decisions in {out} (--resume goes on)", file=sys.stderr)
    finally:
        torch.set_num_threads(update_threads)
        if bar is not None:
            bar.close()
        if writer is not None:
            writer.close()
    return {"model": model, "rms": rms, "history": history, "interrupted": interrupted, "benchmark_start": start}
