"""fastsim.load_policy on a policy trained by fastsim-train (tiny run), and the PyTorch reference loading
the same checkpoint."""

import os
import subprocess

import numpy as np
import pytest

import fastsim

kFloatTol = 1e-4  # float32 on both sides, sums in another order


@pytest.fixture(scope="module")
def policy_file(tmp_path_factory):
    train = os.environ.get("FASTSIM_TRAIN", "")
    if not os.path.exists(train):
        pytest.skip("FASTSIM_TRAIN (the fastsim-train program) not given")
    out = tmp_path_factory.mktemp("run") / "run"
    subprocess.run([train, "--map", "lane_drop", "--iterations", "2", "--checkpoint-every", "2", "--envs", "2", "--steps", "10",
                    "--episode-duration", "20", "--d", "16", "--heads", "2", "--out", str(out)],
                   check=True, capture_output=True)
    return out / "policy.bin"


def test_policy_acts_on_the_env(policy_file, batch):
    policy = fastsim.load_policy(policy_file, seed=3)
    assert policy.model["d"] == 16 and policy.run["map"] == "lane_drop"
    actions, logp, value = policy.act(batch, greedy=True)
    active = batch["av_mask"] > 0
    assert actions.shape == batch["av_mask"].shape and actions.dtype == np.int32
    assert np.all(actions[~active] == -1)
    rows = np.nonzero(active)
    assert np.all(batch["action_mask"][rows[0], rows[1], actions[active]] > 0)
    sampled, _, value2 = policy.act(batch, greedy=False)
    assert np.all(batch["action_mask"][rows[0], rows[1], sampled[active]] > 0)
    np.testing.assert_array_equal(value, value2)
    one = {k: v[0] for k, v in batch.items()}
    a1, _, v1 = policy.act(one)
    np.testing.assert_array_equal(a1, actions[0])
    assert v1 == value[0]
    env = fastsim.VecEnv(num_envs=2, episode_duration=30.0, **{**policy.env_options(), "map": "lane_drop"})
    obs, _ = env.reset()
    for _ in range(40):
        obs, *_ = env.step(policy.act(obs, greedy=False)[0])


def test_torch_reference_loads_the_checkpoint(policy_file, batch):
    torch = pytest.importorskip("torch")
    import fastsim_torch
    policy = fastsim.load_policy(policy_file)
    model = fastsim_torch.ActorCritic.from_checkpoint(policy_file)
    np.testing.assert_array_equal(model.flat.detach().numpy(), policy.params)
    actions, logp, value = policy.act(batch, greedy=True)
    with torch.no_grad():
        logits, v, active = model(batch)
    np.testing.assert_allclose(v.numpy(), value, atol=kFloatTol)
    lp, allowed = fastsim_torch.masked_log_probs(logits, batch["action_mask"], active)
    best = torch.where(allowed, lp, torch.tensor(float("-inf"))).max(-1).values
    greedy_lp = torch.where(active, best, torch.zeros_like(best)).sum(1).numpy()
    np.testing.assert_allclose(greedy_lp, logp, atol=kFloatTol)


def test_bad_policy_files(tmp_path, policy_file):
    with pytest.raises(ValueError, match="cannot open checkpoint"):
        fastsim.load_policy(tmp_path / "missing.bin")
    data = bytearray(open(policy_file, "rb").read())
    data[100] ^= 0xFF
    bad = tmp_path / "bad.bin"
    bad.write_bytes(bytes(data))
    with pytest.raises(ValueError, match="checksum mismatch"):
        fastsim.load_policy(bad)
    pytest.importorskip("torch")
    import fastsim_torch
    with pytest.raises(ValueError, match="checksum mismatch"):
        fastsim_torch.read_checkpoint(bad)
