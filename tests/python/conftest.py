"""Shared pieces of the Python tests: the PyTorch example on the path, a recorded batch of observations."""

import os
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "examples", "python"))

import fastsim  # noqa: E402


def record_batch(steps=(80, 160, 240), num_envs=2, seed=5, **kwargs):
    """Copies of a VecEnv's observations at some steps of a random masked-action run: a batch [S, ...]
    with activated AVs in it."""
    env = fastsim.VecEnv(map="lane_drop", num_envs=num_envs, seed=seed, threads=1, **kwargs)
    rng = np.random.default_rng(seed)
    obs, _ = env.reset()
    kept = []
    for t in range(max(steps) + 1):
        if t in steps:
            kept.append({k: v.copy() for k, v in obs.items()})
        obs, *_ = env.step(fastsim.sample_masked_actions(obs, rng))
    env.close()
    return {k: np.concatenate([o[k] for o in kept]) for k in kept[0]}


@pytest.fixture(scope="session")
def batch():
    b = record_batch()
    assert b["av_mask"].sum() > 0, "the recorded batch needs activated AVs"
    return b
