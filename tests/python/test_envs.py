"""fastsim.Env (one environment), fastsim.parallel_env (PettingZoo's parallel API) and
fastsim.Simulation (the simulator without RL)."""

import json
import os
import subprocess

import numpy as np
import pytest

import fastsim


def test_env_single_episode_and_reset():
    env = fastsim.Env(map="lane_drop", seed=2, episode_duration=120.0)
    obs, info = env.reset()
    assert obs["features"].shape == (env.vec.C, 8) and obs["action_mask"].shape == (env.vec.N, 6)
    assert env.observation_space.contains(obs)
    rng = np.random.default_rng(0)
    total, steps = 0.0, 0
    while True:
        obs, r, terminated, truncated, _ = env.step(fastsim.sample_masked_actions(obs, rng))
        total += r
        steps += 1
        if truncated:
            break
    assert steps == 120 and not terminated and total > 0
    obs, _ = env.reset()
    assert obs["state_mask"].sum() < 20  # the next episode's start, not a skipped one
    with pytest.raises(ValueError, match=r"shape \[N\]"):
        env.step(np.zeros(3, dtype=np.int32))


def test_parallel_env_agents_come_and_go():
    env = fastsim.parallel_env(map="lane_drop", seed=4, episode_duration=200.0)
    obs, infos = env.reset(seed=4)
    seen, left = set(), 0
    for _ in range(199):
        actions = {a: env.action_space(a).sample(mask=obs[a]["action_mask"].astype(np.int8)) for a in env.agents}
        for a, o in obs.items():
            assert o["observed"][o["row"]] > 0  # every AV sees itself
            assert env.observation_space(a)["features"].shape == o["features"].shape
        obs, rewards, terms, truncs, infos = env.step(actions)
        assert set(obs) == set(rewards) == set(terms) == set(truncs) == set(infos) >= set(env.agents)
        assert all(obs[a]["observed"][obs[a]["row"]] > 0 for a, t in terms.items() if t)
        left += sum(terms.values())
        seen.update(env.agents)
        assert len(set(rewards.values())) <= 1  # the shared reward
    assert len(seen) > 5 and left > 0
    assert set(seen) <= set(env.possible_agents)
    with pytest.raises(ValueError, match="not an active agent"):
        env.step({"av999999": 2})
    final = env.step({a: int(np.flatnonzero(obs[a]["action_mask"])[-1]) for a in env.agents})
    assert all(final[3].values()) and env.agents == []


def test_simulation_matches_fastsim_run(tmp_path):
    fcd = tmp_path / "fcd.xml"
    sim = fastsim.Simulation("lane_drop", 2000, episode=0, seed=3, duration=120.0, av_share=0.2, fcd=str(fcd))
    v = sim.vehicles()
    assert set(v) == {"id", "lane", "position", "speed", "type", "route"} and len(v["id"]) == 0
    sim.step(60)
    v = sim.vehicles()
    assert sim.time == 60.0 and len(v["id"]) > 0 and np.all(v["speed"] >= 0)
    assert np.all(v["lane"] < len(sim.lane_ids)) and set(np.unique(v["type"])) <= {0, 1}
    assert sim.run() and sim.done
    m = sim.metrics()
    assert m["collisions"] == 0 and m["released"] > 0
    assert fcd.read_text().rstrip().endswith("</fcd-export>")
    run = os.environ.get("FASTSIM_RUN", "")
    if os.path.exists(run):
        out = subprocess.run([run, "--map", "lane_drop", "--demand", "2000", "--seed", "3", "--duration", "120",
                              "--av-share", "0.2", "--json"], check=True, capture_output=True, text=True).stdout
        cli = json.loads(out)
        for k in ("scheduled", "released", "throughput_pct", "t_wait_s", "mean_speed_mps"):
            assert m[k] == pytest.approx(cli[k], rel=1e-12), k
    with pytest.raises(ValueError, match="unknown map"):
        fastsim.Simulation("nowhere", 2000)
