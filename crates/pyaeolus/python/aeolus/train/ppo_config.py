"""The PPO hyperparameters, apart from the trainer so that the command line's help can show
them without PyTorch."""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["PPOConfig"]


@dataclass
class PPOConfig:
    """PPO hyperparameters; the defaults are the paper's (Table 1)."""

    total_steps: int = 200_000_000
    """Agent decisions to train for (K)."""
    learning_rate: float = 3e-4
    gamma: float = 0.995
    clip: float = 0.1
    """ε of the clipped objective."""
    gae_lambda: float = 0.99
    entropy_coef: float = 0.01
    """β, the policy randomisation strength."""
    hidden: list[int] = field(default_factory=lambda: [1024, 1024, 1024])
    """Hidden layer sizes (SiLU units)."""
    batch_size: int = 4096
    """Minibatch size of each gradient step."""
    buffer_size: int = 65536
    """Agent decisions collected before each update."""
    time_horizon: int = 1024
    """Steps after which a trajectory is cut and bootstrapped with its value."""
    epochs: int = 3
    value_clip: float | None = None
    """Clip of the value update (None: no clip)."""
    value_coef: float = 0.5
    max_grad_norm: float = 0.5
    normalize_observations: bool = True
    seed: int = 0
    traffic: int = 0
    """Agents of each area that are traffic, not learners: the last this many of every
    area steer for their waypoints at `traffic_thrust` and avoid nobody (they meet the
    learners through the scene's `encounters`, as the benchmark's targets hold their
    course); their decisions are not trained on nor counted. 0: every agent learns
    (self-play)."""
    traffic_thrust: float = 0.1
    """Thrust of the traffic's helm: 0.1 holds the motorboat at about 5.4 m/s (the helm's
    speed loop settles there when commanded 5 m/s), the benchmark's target speed."""
    traffic_helm: str = "waypoint"
    """How the traffic is steered: `waypoint`, the helm above, avoiding nobody (as the
    benchmark's targets hold their course); or `sbmpc`, the SB-MPC baseline on each traffic
    vessel's radar at `traffic_speed`, keeping clear by the rules where it is the give-way
    vessel, so that a learner standing on (rule 17) meets a vessel that gives way
    (`aeolus_sim::training::traffic`)."""
    traffic_speed: float = 5.0
    """Cruise speed of the `sbmpc` traffic, m/s (the benchmark's target speed)."""
    base: str | None = None
    """A controller the policy's actions are added to (residual policy learning, Silver
    et al. 2018): `sbmpc`, the SB-MPC baseline on each learner's own radar at the scene's
    cruise speed (`[action] cruise_speed`, else the learner's own speed), its decisions
    kept from one to the next as a vessel executing them keeps them
    (`Scene.sbmpc_actions`). The network observes the base's (thrust, yaw) behind the
    scene's observation and the vessel is steered by the sum, clipped to [−1, 1]; a fresh
    network's near-zero output starts the policy at the baseline. Recorded in the
    exported file (`base`), which the native controller follows. Needs `[action]
    steering = "yaw"`. None: the policy steers alone (the paper's). Why: SB-MPC keeps the
    rules between vessels, and every network trained here alone kept
    clear of vessels by turning too early or to port (issue 17); a correction learns
    what the baseline lacks from where the baseline is."""
    base_stand_on_range: float | None = 190.0
    """With `base`: SB-MPC holds course and speed for a vessel it stands on for until that
    vessel is this close, m (the benchmark's `sbmpc_stand_on`: rule 17(a)(ii) allows
    action from the early range, 200 m, where the give-way vessel has not acted). None:
    acts for every target."""
    base_land_distance: float = 40.0
    """With `base`: SB-MPC keeps this far off the land of the scene's chart, m (its grounding
    risk, `SbmpcParams::land_distance`; the benchmark's baselines keep 40). 0: the land is
    not weighed, the base `builtin:colav_residual` was trained on."""
    policy_coef: float = 1.0
    """Weight of PPO's clipped surrogate in the loss (1: PPO as published). 0 with
    `expert_coef`: the policy learns by imitation alone on the states it visits itself
    (DAgger's data, Ross et al. 2011), the critic by its value loss as always, so that a
    later stage at 1 fine-tunes a policy that already does what the expert does, with a
    critic that knows its returns. Allowed [0, 1]."""
    expert_coef: float | list[float] = 0.0
    """Weight of an imitation loss toward the SB-MPC baseline's action, steered on the
    learner's own radar as the benchmark's `sbmpc` (`Scene.sbmpc_actions`), computed for
    every learner at every decision: E_mask[Σ_k c_k·(μ_k − a_k^SB-MPC)²] added to the
    loss, c = expert_coef for every action or [c_thrust, c_yaw] one per action (the second
    SB-MPC's course offset where the scene steers by course, `[action] steering`), the mask
    leaving out decisions with land nearer than `expert_land_range` (the baseline sees
    no land). 0: off. Why: PPO's fine-tuning left the shipped policy's turn at the start
    of every leg where it was over five stages of reward changes (issue 17); a direct
    target for the mean moves it, and with `expert_stand_on_range` the target holds
    course for a vessel the learner stands on for (rule 17)."""
    expert_scope: str = "all"
    """Where the expert's advice counts (besides `expert_land_range`): `all` its every
    decision, or `course_keeping` only those where it weighs no target (none within
    its close distance, 300 m, and those it stands on for beyond `expert_stand_on_range`),
    where its action is the waypoint helm's: the course kept by a vessel with no duty to
    give way (rule 17(a)(i)), leaving the give-way decisions to PPO. Why: with `all`
    the policy's mean yaw, regressed on SB-MPC's near bang-bang helm, came out a blur of
    its turns and stopped keeping clear (tried: below 30 m in every `paper` case)."""
    expert_speed: float | None = None
    """The speed the expert plans at, m/s. None: each learner's own speed over ground
    (at least 1 m/s), so that the baseline predicts the motion the learner has (a
    learner at full thrust runs at about 11 m/s; advice planned at 5 m/s misjudges its
    closing speeds: tried, the policy came out passing close)."""
    expert_stand_on_range: float | None = 80.0
    """The expert holds course and speed for a vessel it stands on for until that vessel
    is this close, m (`SbmpcParams::stand_on_range`; the benchmark's late range). None:
    the plain baseline, acting for every target."""
    expert_land_range: float = 100.0
    """Decisions with a sonar return nearer than this, m, are left out of the imitation
    loss: where land or a wall is this near, the baseline's advice is no guide."""
    init: str | None = None
    """Start from this policy (fine-tuning): a trainer's `checkpoint.pt` (actor, critic,
    log-std and normalisation), an exported `policy.safetensors` (the same, the critic and
    the normalisation's count only where the file holds them: see `critic_warmup` and
    `aeolus.train.export.LEGACY_OBS_COUNT`) or a built-in name (`builtin:colav`). The
    optimiser, counts and logs start afresh; its hidden sizes replace `hidden`. A path
    is relative to the working directory. None: a fresh network."""
    critic_warmup: int | None = None
    """Updates at the start of a run (not on `--resume`) in which only the critic learns,
    the actor and its log-std held as they are. None: 10 where `init` brings no trained
    critic (an exported file written without one), else 0. Why: PPO on a loaded actor
    with an untrained critic follows advantages that are noise, and undoes the policy in
    its first updates; ten updates of 16,384 decisions fit the critic to the loaded
    policy's returns first."""
    init_log_std: float | None = None
    """Set the policy's log standard deviation, every action, to this at the start of a
    run (after `init` is loaded; not on `--resume`). None: as loaded, or −0.5 in a fresh
    network. Why: under the entropy bonus the actions' spread keeps growing once most
    samples saturate at the action bounds (where a wider spread no longer changes what is
    done, so nothing pulls it back); a fine-tuning run starts from the narrower spread."""
    bound_coef: float | list[float] = 0.0
    """Weight of a penalty on the policy's mean action beyond the action bounds:
    E[Σ_k c_k·max(|μ_k| − 1, 0)²] added to the loss, c = bound_coef for every action or
    [c_thrust, c_yaw] one per action. 0: off. Why: the controller clips
    actions to [−1, 1], so a mean beyond a bound has most of its samples clipped to the
    same action, and the surrogate has almost nothing to pull it back with (issue 17: a
    start-of-case mean yaw of −1.76 that four fine-tuning stages left alone)."""
    squash: str | None = None
    """How the actor's output becomes the Gaussian's mean: "clip" (the output itself, the
    actions clipped to [−1, 1] where they are taken; the paper's policy) or "tanh" (its
    tanh, inside the bounds; the samples around it are still clipped). None: as `init`
    (or `--resume`'s checkpoint) has it, "clip" for a fresh network. Set with `init`, it
    converts the loaded network: a "clip" network fine-tuned as "tanh" keeps its
    saturated outputs (tanh(4) = 0.999) and shrinks the others (tanh(0.5) = 0.46).
    Recorded in the exported file (`squash`), which the native controller follows. Why:
    see `bound_coef`; tanh keeps the mean where samples differ without a loss term of
    its own."""
    benchmark: str | None = None
    """A COLREG suite to judge the policy on while it trains: `paper`, `imazu` or a suite
    file (`aeolus suite random`; a path from the working directory). Every
    `benchmark_every` updates and at the end, the policy's mean action runs the suite
    natively, its tallies (success, collisions, COLREG passed and score, separation) go
    to TensorBoard (`Benchmark/...`) and the history, and the best so far (most
    successes, then the highest mean score) is kept as `best.safetensors` with
    `best.json` in the run's folder (`aeolus.train.benchmark`). None: off. Why: the
    training return is not the benchmark's verdict (a stage that raised the one lowered
    the other). Select on a suite you do not report, or the selection flatters it."""
    benchmark_every: int = 10
    """Updates between benchmark runs (with `benchmark`)."""
    benchmark_repeat: int = 1
    """Runs of every case of the benchmark suite, each on another sea (with `benchmark`)."""
    checkpoint_every: int = 10
    """Updates between checkpoints (and policy exports)."""
    checkpoint_minutes: float = 5.0
    """Wall-clock minutes between checkpoints, whatever the updates (and one on Ctrl-C)."""
    threads: int | None = None
    """Torch threads of the updates (None: torch's default)."""
    collect_threads: int | None = 1
    """Torch threads while collecting decisions (None: as `threads`). One by default: acting
    on one batch of observations is a few small matrix products, and torch's other threads,
    spinning after each, take the cores the simulator's own threads step the scene on
    (measured on the easy recipe, 2 cores: 1,800 decisions/s against 1,380 with torch's
    default of 2)."""
