"""fastsim from Python: the C++ traffic simulator and its RL environment (SPEC 5), zero copy.

    VecEnv        B environments, Gymnasium's vector-env calls, automatic reset
    Env           one environment, Gymnasium's single-env calls
    parallel_env  one environment, PettingZoo's parallel API (agents = activated AVs)
    Simulation    the simulator without RL (vehicle columns, metrics, FCD)
    load_policy   a policy trained by fastsim-train acting on observations
    Network       the C++ actor-critic in double precision (forward, PPO loss gradient) for checks
    MaskedSampler / sample_masked_actions   random allowed actions (C++ / NumPy)

See docs/python.md.
"""

import json as _json

from . import _core
from ._core import MaskedSampler, Network, ReferenceRun, Simulation  # noqa: F401
from .envs import Env, ParallelEnv, parallel_env  # noqa: F401
from .spaces import MultiDiscrete, observation_space
from .vec_env import VecEnv, sample_masked_actions  # noqa: F401

NUM_FEATURES = _core.kFeatures
NUM_ACTIONS = _core.kActions


class Policy:
    """A trained policy (policy.bin or checkpoint.bin of fastsim-train).

    act(obs, greedy=True) -> (actions, logp, value): actions [B, N] int32 (-1 for slots without an
    activated AV) for a batched observation dict, or [N] for one environment's.
    """

    def __init__(self, path, seed=1):
        self._p = _core.Policy(str(path), seed)
        self.run = _json.loads(self._p.run_json)
        self.model = self._p.model
        self.params = self._p.params

    def act(self, obs, greedy=True):
        return self._p.act(obs, greedy)

    def env_options(self):
        """The keyword arguments of a VecEnv like the policy's training environments."""
        env = self.run["env"]
        return dict(map=self.run["map"], av_share=env["av_share"], obs_range=env["obs_range_m"],
                    variant=self.model["variant"])


def load_policy(path, seed=1):
    """Reads a trained policy; seed drives its sampled (greedy=False) actions."""
    return Policy(path, seed)


__all__ = ["VecEnv", "Env", "ParallelEnv", "parallel_env", "Simulation", "Policy", "load_policy", "Network",
           "ReferenceRun", "MaskedSampler", "sample_masked_actions", "observation_space", "MultiDiscrete",
           "NUM_FEATURES", "NUM_ACTIONS"]
