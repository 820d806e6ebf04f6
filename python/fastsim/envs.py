"""One environment of SPEC 5 with Gymnasium's single-env calls (Env) and with PettingZoo's parallel API
(ParallelEnv, parallel_env), both over a VecEnv of one environment, so they step the same C++ code
and their observations are views of its buffers as well."""

import numpy as np

from .spaces import Box, Dict, Discrete, MultiDiscrete, observation_space
from .vec_env import VecEnv

_KEYS = ("state_mask", "features", "av_mask", "av_row", "obs_mask", "action_mask")


def _single(views):
    return {k: views[k][0] for k in _KEYS}


class Env:
    """One environment: the masked tensors as a dict observation (the VecEnv's without the batch axis).

    step(actions [N]) -> (obs, reward, terminated, truncated, info). When an episode ends the returned
    obs is its last state; the next reset() (without a seed) shows the next episode's start.
    """

    metadata = {"render_modes": []}

    def __init__(self, **kwargs):
        kwargs["num_envs"] = 1
        self.vec = VecEnv(**kwargs)
        self.observation_space = observation_space(self.vec.C, self.vec.N)
        self.action_space = MultiDiscrete([6] * self.vec.N)
        self._obs = _single(self.vec.observation)
        self._final = None
        self._ended = False

    def reset(self, seed=None, options=None):
        if seed is not None or not self._ended:
            self.vec.reset(seed)
        self._ended = False
        return self._obs, {}

    def step(self, actions):
        actions = np.asarray(actions)
        if actions.shape != (self.vec.N,):
            raise ValueError(f"actions must have shape [N] = [{self.vec.N}], got {list(actions.shape)}")
        _, reward, terminated, truncated, info = self.vec.step(actions.reshape(1, -1))
        self._ended = bool(truncated[0])
        if self._ended:
            if self._final is None:
                self._final = _single(info["final_observation"])
            return self._final, float(reward[0]), False, True, {}
        return self._obs, float(reward[0]), False, False, {}

    def close(self):
        self.vec.close()


class ParallelEnv:
    """PettingZoo's parallel API over one environment.

    Agents are the activated AVs, named "av<trip>" by the vehicle's trip index (stable while the AV
    stays activated; an AV that leaves its activation zone leaves the agents, terminated, its last
    observation the one before that step). Each agent's
    observation is a dict of views: the features of every state row ("features" [C, 8], shared), which
    rows it sees ("observed" [C], its row of M_obs), its own row ("row"), and its "action_mask" [6].
    Every agent gets the step's (shared) reward.
    """

    metadata = {"name": "fastsim_parallel_v0", "render_modes": []}

    def __init__(self, **kwargs):
        kwargs["num_envs"] = 1
        self.vec = VecEnv(**kwargs)
        C, N = self.vec.C, self.vec.N
        self._views = _single(self.vec.observation)
        self._space = Dict({
            "features": Box(-np.inf, np.inf, (C, 8), np.float32),
            "state_mask": Box(0.0, 1.0, (C,), np.float32),
            "observed": Box(0.0, 1.0, (C,), np.float32),
            "row": Discrete(C),
            "action_mask": Box(0.0, 1.0, (6,), np.float32),
        })
        self._action_space = Discrete(6)
        self._slot = {}
        self.agents = []
        self.possible_agents = []  # the AVs seen so far this episode: activations are not known ahead

    def observation_space(self, agent):
        return self._space

    def action_space(self, agent):
        return self._action_space

    def _refresh(self):
        ids = self.vec.agent_ids()[0]
        self._slot = {f"av{t}": s for s, t in enumerate(ids) if t >= 0}
        self.agents = sorted(self._slot, key=self._slot.get)
        seen = set(self.possible_agents)
        self.possible_agents += [a for a in self.agents if a not in seen]

    def _observe(self, slot, v):
        return {"features": v["features"], "state_mask": v["state_mask"], "observed": v["obs_mask"][slot],
                "row": int(v["av_row"][slot]), "action_mask": v["action_mask"][slot]}

    def reset(self, seed=None, options=None):
        self.vec.reset(seed)
        self.possible_agents = []
        self._refresh()
        return {a: self._observe(s, self._views) for a, s in self._slot.items()}, {a: {} for a in self.agents}

    def step(self, actions):
        act = np.full((1, self.vec.N), -1, dtype=np.int32)
        for agent, a in actions.items():
            if agent not in self._slot:
                raise ValueError(f"{agent} is not an active agent")
            act[0, self._slot[agent]] = a
        before = dict(self._slot)
        # What the agents see now, copied: an AV that leaves its zone in this step gets it as its last
        # observation (the env's buffers hold the next state by then).
        v = self._views
        last = {k: v[k].copy() for k in ("features", "state_mask", "obs_mask", "action_mask", "av_row")}
        _, reward, _, truncated, info = self.vec.step(act)
        r = float(reward[0])
        if truncated[0]:
            final = _single(info["final_observation"])
            obs = {a: self._observe(s, final) for a, s in before.items()}
            trunc = {a: True for a in before}
            self.agents = []
            self._slot = {}
            return obs, {a: r for a in before}, {a: False for a in before}, trunc, {a: {} for a in before}
        self._refresh()
        obs = {a: self._observe(s, self._views) for a, s in self._slot.items()}
        # The AVs that left their zone: terminated, with what they saw before the step.
        gone = [a for a in before if a not in self._slot]
        obs.update({a: self._observe(before[a], last) for a in gone})
        term = {a: False for a in self._slot}
        term.update({a: True for a in gone})
        rewards = {a: r for a in list(self._slot) + gone}
        trunc = {a: False for a in rewards}
        return obs, rewards, term, trunc, {a: {} for a in rewards}

    def close(self):
        self.vec.close()


def parallel_env(**kwargs):
    """PettingZoo's parallel environment over one fastsim environment (keyword arguments of VecEnv)."""
    return ParallelEnv(**kwargs)
