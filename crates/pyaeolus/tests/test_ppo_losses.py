"""The PPO loss and advantage functions against hand-computed values."""

import pytest

torch = pytest.importorskip("torch")

from aeolus.train.losses import gae, imitation_loss, ppo_losses  # noqa: E402


def test_gae_matches_a_hand_computed_example():
    # One env, three steps, the episode ends at step 1 (terminated: no bootstrap there).
    # γ = 0.9, λ = 0.8; V = [1, 2, 3], last value 4, rewards [1, 1, 1].
    rewards = torch.tensor([[1.0], [1.0], [1.0]])
    values = torch.tensor([[1.0], [2.0], [3.0]])
    dones = torch.tensor([[0.0], [1.0], [0.0]])
    adv, ret = gae(rewards, values, dones, torch.tensor([4.0]), 0.9, 0.8)
    # δ2 = 1 + 0.9·4 − 3 = 1.6;            A2 = 1.6
    # δ1 = 1 + 0 − 2 = −1 (done);           A1 = −1
    # δ0 = 1 + 0.9·2 − 1 = 1.8;             A0 = 1.8 + 0.9·0.8·(−1) = 1.08
    assert torch.allclose(adv[:, 0], torch.tensor([1.08, -1.0, 1.6]))
    assert torch.allclose(ret, adv + values)


def test_a_truncated_step_bootstraps_from_its_final_value():
    rewards = torch.tensor([[0.0]])
    values = torch.tensor([[0.0]])
    dones = torch.tensor([[1.0]])
    final = torch.tensor([[10.0]])
    adv, _ = gae(rewards, values, dones, torch.tensor([99.0]), 0.5, 1.0, final)
    # δ = 0 + 0.5·10 − 0 = 5 (the next episode's value 99 is not used).
    assert torch.allclose(adv, torch.tensor([[5.0]]))


def test_the_clipped_objective_has_no_gradient_outside_the_clip_range():
    eps = 0.1
    old = torch.zeros(4)
    adv = torch.tensor([1.0, 1.0, -1.0, -1.0])
    # Ratios 1.5 (A > 0: clipped), 0.95 (A > 0: inside), 0.5 (A < 0: clipped),
    # 1.05 (A < 0: inside).
    new = torch.log(torch.tensor([1.5, 0.95, 0.5, 1.05])).requires_grad_()
    zeros = torch.zeros(4)
    out = ppo_losses(new, old, adv, zeros, zeros, zeros, zeros, eps, None, 0.0)
    out["policy_loss"].backward()
    g = new.grad
    assert g[0] == 0.0 and g[2] == 0.0
    # Inside: ∂(−ρA/4)/∂logπ = −ρA/4.
    assert torch.isclose(g[1], torch.tensor(-0.95 / 4)) and torch.isclose(g[3], torch.tensor(1.05 / 4))
    assert torch.isclose(out["clip_fraction"], torch.tensor(0.5))


def test_the_value_clip_keeps_the_pessimistic_error():
    new_v = torch.tensor([2.0])
    old_v = torch.tensor([0.0])
    ret = torch.tensor([3.0])
    z = torch.zeros(1)
    clipped = ppo_losses(z, z, z, new_v, old_v, ret, z, 0.2, 0.5, 0.0)
    plain = ppo_losses(z, z, z, new_v, old_v, ret, z, 0.2, None, 0.0)
    # Unclipped error (2 − 3)² = 1; clipped V = 0.5, (0.5 − 3)² = 6.25: the max is taken.
    assert torch.isclose(plain["value_loss"], torch.tensor(0.5))
    assert torch.isclose(clipped["value_loss"], torch.tensor(3.125))


def test_the_bound_loss_charges_only_the_means_beyond_the_action_bounds():
    z = torch.zeros(3)
    # Means (N = 3, K = 2): inside, on the bound, and 0.5 and 0.76 beyond it.
    mean = torch.tensor([[0.3, -0.9], [1.0, -1.0], [1.5, -1.76]], requires_grad=True)
    out = ppo_losses(z, z, z, z, z, z, z, 0.2, None, 0.0, 0.5, mean, 2.0)
    expected = 2.0 * (0.5**2 + 0.76**2) / 3
    assert abs(float(out["bound_loss"]) - expected) < 1e-6
    assert abs(float(out["loss"]) - expected) < 1e-6
    out["loss"].backward()
    # d/dμ of 2·(|μ| − 1)²/3 beyond the bound pulls the mean back toward it; zero inside.
    grad = mean.grad
    assert grad[0].abs().max() == 0 and grad[1].abs().max() == 0
    assert abs(float(grad[2, 0]) - 2.0 * 2 * 0.5 / 3) < 1e-6
    assert abs(float(grad[2, 1]) + 2.0 * 2 * 0.76 / 3) < 1e-6
    # Off by default: no means, no term.
    assert float(ppo_losses(z, z, z, z, z, z, z, 0.2, None, 0.0)["bound_loss"]) == 0.0


def test_a_bound_weight_per_action_charges_each_action_by_its_own():
    z = torch.zeros(2)
    # [thrust, yaw] means: the thrust 3 beyond its bound, the yaw 0.76 beyond.
    mean = torch.tensor([[4.0, -1.76], [0.5, 0.2]], requires_grad=True)
    yaw_only = ppo_losses(z, z, z, z, z, z, z, 0.2, None, 0.0, 0.5, mean, [0.0, 1.0])
    # Only the yaw's excess counts: 0.76² over the two samples.
    assert abs(float(yaw_only["bound_loss"]) - 0.76**2 / 2) < 1e-6
    yaw_only["loss"].backward()
    grad = mean.grad
    assert float(grad[0, 0]) == 0.0 and grad[1].abs().max() == 0
    assert abs(float(grad[0, 1]) + 2 * 0.76 / 2) < 1e-6
    both = ppo_losses(z, z, z, z, z, z, z, 0.2, None, 0.0, 0.5, mean.detach(), [0.5, 2.0])
    assert abs(float(both["bound_loss"]) - (0.5 * 9.0 + 2.0 * 0.76**2) / 2) < 1e-6


def test_the_imitation_loss_is_the_weighted_squared_error_over_the_counted_decisions():
    mean = torch.tensor([[0.5, -0.9], [0.0, 0.2], [1.0, 1.0]], requires_grad=True)
    target = torch.tensor([[0.1, 0.1], [0.0, -0.8], [-1.0, -1.0]])
    mask = torch.tensor([True, True, False])
    loss = imitation_loss(mean, target, mask, [0.5, 2.0])
    # Row 0: 0.5·0.4² + 2·1.0² = 2.08; row 1: 0 + 2·1.0² = 2; row 2 left out: (2.08 + 2)/2.
    assert loss.item() == pytest.approx(2.04)
    loss.backward()
    # d/dμ = 2·c·(μ − a)/counted on the counted rows, nothing on the other.
    expected = torch.tensor([[0.5 * 0.4, 2.0 * -1.0], [0.0, 2.0 * 1.0], [0.0, 0.0]])
    assert torch.allclose(mean.grad, expected)
    # One weight for every action; an empty mask costs nothing.
    one = imitation_loss(mean.detach(), target, mask, 1.0)
    assert one.item() == pytest.approx((0.16 + 1.0 + 1.0) / 2)
    assert imitation_loss(mean.detach(), target, torch.zeros(3, dtype=torch.bool), 1.0).item() == 0.0


def test_the_policy_weight_scales_the_surrogate_alone():
    # Ratio 1.05 inside the clip with A = 2: surrogate −2.1; value error (1 − 3)² = 4,
    # ½·4 = 2 at value_coef 1; entropy 0.5 at 0.1.
    new = torch.log(torch.tensor([1.05])).requires_grad_()
    z = torch.zeros(1)
    args = (new, z, torch.tensor([2.0]), torch.tensor([1.0]), z, torch.tensor([3.0]), torch.tensor([0.5]), 0.2, None, 0.1, 1.0)
    full = ppo_losses(*args)
    half = ppo_losses(*args, policy_coef=0.5)
    none = ppo_losses(*args, policy_coef=0.0)
    assert torch.isclose(full["loss"], torch.tensor(-2.1 + 2.0 - 0.05))
    assert torch.isclose(half["loss"], torch.tensor(-1.05 + 2.0 - 0.05))
    assert torch.isclose(none["loss"], torch.tensor(2.0 - 0.05))
    # The surrogate is still reported whole, and with weight 0 gives no gradient.
    assert torch.isclose(none["policy_loss"], full["policy_loss"])
    none["loss"].backward()
    assert float(new.grad[0]) == 0.0
