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
    init: str | None = None
    """Start from this policy (fine-tuning): a trainer's `checkpoint.pt` (actor, critic,
    log-std and normalisation), an exported `policy.safetensors` (actor, log-std and
    normalisation; the critic starts afresh) or a built-in name (`builtin:colav`). The
    optimiser, counts and logs start afresh; its hidden sizes replace `hidden`. A path
    is relative to the working directory. None: a fresh network."""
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
