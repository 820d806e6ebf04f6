"""fastsim.VecEnv against the C++ environments stepped one by one (fastsim.ReferenceRun), zero copy,
automatic reset, errors."""

import numpy as np
import pytest

import fastsim

KEYS = ("state_mask", "features", "av_mask", "av_row", "obs_mask", "action_mask")
# Short episodes: 300 steps cross two automatic resets.
OPTS = dict(map="lane_drop", num_envs=2, seed=11, episode_duration=120.0, threads=1)


@pytest.mark.parametrize("threads", [1, 2])
def test_arrays_equal_the_cpp_envs_over_300_steps(threads):
    env = fastsim.VecEnv(**{**OPTS, "threads": threads})  # the reference is serial: any thread count agrees
    ref = fastsim.ReferenceRun(dict(OPTS))
    rng = np.random.default_rng(3)
    obs, _ = env.reset()
    resets = 0
    for t in range(300):
        want = ref.observe()
        for k in KEYS:
            np.testing.assert_array_equal(obs[k], want[k], err_msg=f"{k} at step {t}")
        actions = fastsim.sample_masked_actions(obs, rng)
        obs, reward, terminated, truncated, info = env.step(actions)
        r_want, trunc_want, finals = ref.step(actions)
        np.testing.assert_array_equal(reward, r_want, err_msg=f"reward at step {t}")
        np.testing.assert_array_equal(truncated, trunc_want)
        assert not terminated.any()
        np.testing.assert_array_equal(info["_final_observation"], trunc_want)
        for b, final in finals.items():
            resets += 1
            for k in KEYS:
                np.testing.assert_array_equal(info["final_observation"][k][b], final[k], err_msg=f"final {k}")
    assert resets == 2 * OPTS["num_envs"]
    assert obs["av_mask"].sum() > 0


def test_views_are_the_env_buffers_zero_copy():
    env = fastsim.VecEnv(**OPTS)
    obs, _ = env.reset()
    pointers = {k: v.__array_interface__["data"][0] for k, v in obs.items()}
    shapes = {"state_mask": (2, env.C), "features": (2, env.C, 8), "av_mask": (2, env.N), "av_row": (2, env.N),
              "obs_mask": (2, env.N, env.C), "action_mask": (2, env.N, 6)}
    rng = np.random.default_rng(0)
    first = None
    for _ in range(20):
        obs2, reward, _, truncated, _ = env.step(fastsim.sample_masked_actions(obs, rng))
        first = first or (reward, truncated)
        for k, v in obs2.items():
            assert v.__array_interface__["data"][0] == pointers[k], k
            assert not v.flags.owndata and v.flags.c_contiguous
            assert v.shape == shapes[k]
        assert reward is first[0] and truncated is first[1]
    assert obs2["features"].dtype == np.float32 and obs2["av_row"].dtype == np.int32
    assert truncated.dtype == np.bool_


def test_reset_with_a_seed_repeats_the_run_and_views_outlive_close():
    env = fastsim.VecEnv(**OPTS)
    rng = np.random.default_rng(1)
    obs, _ = env.reset(seed=7)
    actions = [fastsim.sample_masked_actions(obs, rng)]
    for _ in range(10):
        obs, *_ = env.step(actions[-1])
        actions.append(fastsim.sample_masked_actions(obs, rng))
    first = {k: v.copy() for k, v in obs.items()}
    obs, _ = env.reset(seed=7)
    for a in actions[:-1]:
        obs, *_ = env.step(a)
    for k in KEYS:
        np.testing.assert_array_equal(obs[k], first[k])
    env.close()
    assert obs["features"].shape[0] == 2  # still readable: the buffers live while a view does
    with pytest.raises(ValueError, match="closed"):
        env.step(actions[0])


def test_errors_carry_the_cpp_message():
    with pytest.raises(ValueError, match="unknown map 'nowhere'"):
        fastsim.VecEnv(map="nowhere", num_envs=1)
    with pytest.raises(ValueError, match="av_share must be within"):
        fastsim.VecEnv(num_envs=1, av_share=1.5)
    with pytest.raises(ValueError, match="variant must be"):
        fastsim.VecEnv(num_envs=1, variant="xyz")
    env = fastsim.VecEnv(**OPTS)
    obs, _ = env.reset()
    with pytest.raises(ValueError, match=r"actions must have shape \[num_envs, N\] = \[2, 64\], got \[2, 5\]"):
        env.step(np.zeros((2, 5), dtype=np.int32))
    with pytest.raises(ValueError, match="must be integers"):
        env.step(np.zeros((2, env.N), dtype=np.float32))
    rng = np.random.default_rng(0)
    for _ in range(60):
        obs, *_ = env.step(fastsim.sample_masked_actions(obs, rng))
    b, s, a = np.argwhere((obs["action_mask"] == 0) & (obs["av_mask"][..., None] > 0))[0]
    bad = fastsim.sample_masked_actions(obs, rng)
    bad[b, s] = a
    before = obs["features"].copy()
    with pytest.raises(ValueError, match=rf"actions\[{b}, {s}\] = {a} is masked out"):
        env.step(bad)
    np.testing.assert_array_equal(obs["features"], before)  # nothing moved
    with pytest.raises(ValueError, match="in \\[0, 6\\)"):
        env.step(np.full((2, env.N), 6))


def test_masked_sampler_draws_allowed_actions_uniformly(batch):
    sampler = fastsim.MaskedSampler(seed=5)
    active = batch["av_mask"] > 0
    counts = np.zeros(batch["action_mask"].shape)
    for _ in range(400):
        a = sampler(batch)
        assert a.dtype == np.int32 and a.shape == active.shape and np.all(a[~active] == -1)
        s, k = np.nonzero(active)
        assert np.all(batch["action_mask"][s, k, a[active]] > 0)
        counts[s, k, a[active]] += 1
    allowed = (batch["action_mask"] > 0) & active[..., None]
    n_allowed = np.broadcast_to(allowed.sum(-1, keepdims=True), allowed.shape)
    # Each allowed action 1 / n of the 400 draws; 0.12 is 5 binomial standard deviations at worst.
    assert np.all(np.abs(counts[allowed] / 400 - 1 / n_allowed[allowed]) < 0.12)
    np.testing.assert_array_equal(fastsim.MaskedSampler(seed=5)(batch), fastsim.MaskedSampler(seed=5)(batch))
    one = {k: v[0] for k, v in batch.items()}
    assert fastsim.MaskedSampler(1)(one).shape == (batch["av_mask"].shape[1],)
