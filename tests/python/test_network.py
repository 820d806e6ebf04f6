"""The PyTorch reference of SPEC 6 (examples/python/fastsim_torch.py) against the C++ network in double
precision on a recorded batch: logits and values, and the gradient of the PPO loss by torch autograd
against the hand-written backward, for DVC, CVC and the critic. An independent check of the C++
backward: nothing but the parameter layout is shared."""

import numpy as np
import pytest

import fastsim

torch = pytest.importorskip("torch")
import fastsim_torch  # noqa: E402

kForwardTol = 1e-5  # absolute, on logits and values of order 1: both compute in double
kGradRelTol = 1e-4  # per tensor, relative to its largest entry: double on both sides, another order of sums

CONFIGS = {
    "dvc": dict(variant="dvc"),                                      # the trainer's network (critic 32/64/1)
    "cvc": dict(variant="cvc"),
    "cvc_full_critic": dict(variant="cvc", critic_d=0, critic_ff=0, critic_heads=0, d=32, heads=4, ff=48),
}


def pair(cfg, seed=3):
    net = fastsim.Network(**cfg)
    params = net.init(seed)
    model = fastsim_torch.ActorCritic(net.config, dtype=torch.float64)
    assert [t[:3] for t in net.layout()] == model.layout  # the same layout, tensor by tensor
    with torch.no_grad():
        model.flat.copy_(torch.from_numpy(params))
    return net, params, model


@pytest.mark.parametrize("name", list(CONFIGS))
def test_forward_matches_cpp(batch, name):
    net, params, model = pair(CONFIGS[name])
    logits_c, values_c = net.forward(params, batch)
    with torch.no_grad():
        logits_t, values_t, active = model(batch)
    active = active.numpy()
    np.testing.assert_array_equal(active, batch["av_mask"] > 0)
    lc, lt = logits_c[active], logits_t.numpy()[active]
    assert np.array_equal(np.isinf(lc), np.isinf(lt)) and np.array_equal(np.isinf(lc), batch["action_mask"][active] == 0)
    finite = np.isfinite(lc)
    assert np.max(np.abs(lc[finite] - lt[finite])) < kForwardTol
    assert np.max(np.abs(values_c - values_t.numpy())) < kForwardTol
    assert np.std(values_c) > 0  # the samples differ: a meaningful comparison


def ppo_targets(net, params, batch, seed=4):
    """Actions sampled from the masks, old log-probabilities perturbed so that both branches of the clip
    are taken, random advantages and returns."""
    rng = np.random.default_rng(seed)
    actions = fastsim.sample_masked_actions(batch, rng)
    logits, _ = net.forward(params, batch)
    active = batch["av_mask"] > 0
    S, N = actions.shape
    old_av = np.zeros((S, N))
    for s, k in zip(*np.nonzero(active)):
        z = logits[s, k]
        lp = z - (np.max(z) + np.log(np.sum(np.exp(z - np.max(z)))))
        old_av[s, k] = lp[actions[s, k]] + rng.uniform(-0.4, 0.4)
    return dict(actions=actions, old_logp_av=old_av, old_logp=old_av.sum(1) + rng.uniform(-0.1, 0.1, S),
                advantages=rng.normal(size=S), value_targets=rng.normal(size=S))


kZeroGrad = 1e-12  # of the largest gradient entry: rounding noise of a gradient that is 0 exactly


def check_grads(net, grad_c, grad_t, zero=lambda name: False):
    """Every tensor's gradient agrees; those that are 0 exactly (zero(name), and the attention key
    biases: q.b_k is added to every score of a query's row, which the softmax ignores) are rounding
    noise (~1e-17) on both sides, all others are not 0."""
    overall = np.max(np.abs(grad_c))
    for name, rows, cols, off in net.layout():
        gc, gt = grad_c[off:off + rows * cols], grad_t[off:off + rows * cols]
        if name.endswith(".attn.k.b") or zero(name):
            assert np.max(np.abs(gc)) < kZeroGrad * overall and np.max(np.abs(gt)) < kZeroGrad * overall, name
            continue
        assert np.max(np.abs(gc)) > kZeroGrad * overall, name  # a tensor with a gradient to compare
        assert np.max(np.abs(gc - gt)) <= kGradRelTol * np.max(np.abs(gc)), name


@pytest.mark.parametrize("name,ratio", [("dvc", "per_av"), ("cvc", "per_av"), ("cvc_full_critic", "joint")])
def test_ppo_gradient_matches_cpp_backward(batch, name, ratio):
    net, params, model = pair(CONFIGS[name])
    tg = ppo_targets(net, params, batch)
    S = batch["state_mask"].shape[0]
    k = dict(clip=0.2, value_coef=0.5, entropy_coef=0.01, ratio=ratio, policy_scale=1.0 / 7, value_scale=1.0 / S)
    loss_c, grad_c = net.ppo_loss_grad(params, batch, **tg, **k)
    model.flat.grad = None
    loss_t, terms = fastsim_torch.ppo_loss(model, batch, **tg, **k)
    loss_t.backward()
    assert abs(loss_c - loss_t.item()) < kForwardTol
    grad_t = model.flat.grad.numpy()
    check_grads(net, grad_c, grad_t)
    # Both clip branches were exercised (per AV): some ratios left [0.8, 1.2], some did not.
    r = np.exp(terms["logp_av"].detach().numpy() - tg["old_logp_av"])[batch["av_mask"] > 0]
    if ratio == "per_av":
        assert np.any(np.abs(r - 1) > 0.2) and np.any(np.abs(r - 1) < 0.2)


def test_critic_gradient_matches_cpp_backward(batch):
    """The value loss alone: every actor tensor's gradient is 0, the critic's and embedding's agree."""
    net, params, model = pair(CONFIGS["dvc"], seed=9)
    tg = ppo_targets(net, params, batch, seed=5)
    tg["advantages"] = np.zeros_like(tg["advantages"])
    k = dict(entropy_coef=0.0, value_coef=1.0, value_scale=1.0)
    _, grad_c = net.ppo_loss_grad(params, batch, **tg, **k)
    loss_t, _ = fastsim_torch.ppo_loss(model, batch, **tg, **k)
    loss_t.backward()
    grad_t = model.flat.grad.numpy()
    check_grads(net, grad_c, grad_t, zero=lambda name: name.startswith("actor."))
    for name, rows, cols, off in net.layout():
        if name.startswith("actor."):
            assert not grad_c[off:off + rows * cols].any(), name
