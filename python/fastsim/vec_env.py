"""fastsim.VecEnv: the C++ VecEnv (fastsim._core.VecEnv) with Gymnasium's vector-env attributes.

reset(seed=None) -> (obs, info); step(actions) -> (obs, reward, terminated, truncated, info). obs is a
dict of NumPy views of the environment's own buffers, the same arrays on every call (their contents
change in place: copy what you keep). An environment whose episode ends starts its next one within
the same step; obs then shows the new start and info["final_observation"] (views too) the last state
of the ended episode, for the envs where info["_final_observation"] is True. Episodes end by their
time limit only: terminated is always False.
"""

import numpy as np

from . import _core
from .spaces import MultiDiscrete, observation_space


class VecEnv(_core.VecEnv):
    metadata = {"autoreset_mode": "same-step"}

    def __init__(self, map="lane_drop", num_envs=8, av_share=0.2, obs_range=100.0, variant="dvc", split="train",
                 seed=1, cf="krauss", threads=0, demand=None, episode_duration=1200.0, conservative_avs=False,
                 reward_form="per_vehicle", maps_dir=None):
        super().__init__(dict(map=map, num_envs=num_envs, av_share=av_share, obs_range=obs_range, variant=variant,
                              split=split, seed=seed, cf=cf, threads=threads, demand=demand,
                              episode_duration=episode_duration, conservative_avs=conservative_avs,
                              reward_form=reward_form, maps_dir=maps_dir))
        self.single_observation_space = observation_space(self.C, self.N)
        self.observation_space = observation_space(self.C, self.N, batch=self.num_envs)
        # -1 (no action: an empty slot, or keep the last command) is accepted too.
        self.single_action_space = MultiDiscrete([_core.kActions] * self.N)
        self.action_space = MultiDiscrete(np.full((self.num_envs, self.N), _core.kActions))
        self.closed = False

    def close(self):
        super().close()
        self.closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def sample_masked_actions(obs, rng):
    """A uniformly random allowed action for every activated AV of obs, -1 for the empty slots.

    obs: an observation dict (batched [B, ...] or one env's); rng: a numpy Generator.
    """
    mask = obs["action_mask"]
    # The argmax of uniform draws over the allowed actions is uniform among them.
    actions = np.argmax(rng.random(mask.shape, dtype=np.float32) * mask, axis=-1).astype(np.int32)
    actions[obs["av_mask"] <= 0] = -1
    return actions
