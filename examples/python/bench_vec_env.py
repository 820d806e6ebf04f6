"""Stepping 8 lane_drop environments from Python against the same work in C++: the evaluation episodes
of 2000 veh/h, 1199 one-second steps each, with (a) fastsim-bench's actions (the AVs alternate between
0.66 and 1 x the limit) and (b) random masked actions drawn every step by fastsim.sample_masked_actions (NumPy) or by
fastsim.MaskedSampler (C++). Each Python run records
its actions and a C++ loop (fastsim._core.replay_seconds: fastsim-bench's env loop) replays them: the
very same trajectories, in the same process. Best of a few interleaved runs (a shared machine); the
env row of fastsim-bench itself is printed for reference.

    PYTHONPATH=build/python python3 examples/python/bench_vec_env.py --bench build/bench/fastsim-bench
"""

import argparse
import json
import os
import subprocess
import time

import numpy as np

import fastsim


def cpp_row(bench, envs, duration, threads):
    out = subprocess.run([bench, "--only", "env", "--maps", "lane_drop", "--envs", str(envs), "--duration",
                          str(duration), "--json"], check=True, capture_output=True, text=True).stdout
    rows = [r for r in json.loads(out) if r.get("kind") == "env" and r["threads"] == threads]
    return rows[0]["env_steps_per_s"]


def python_run(opts, steps, actions_kind):
    """(wall, process CPU) seconds of the Python loop, and the actions it took [steps, B, N]."""
    env = fastsim.VecEnv(**opts)
    obs, _ = env.reset()
    B, N = env.num_envs, env.N
    flat = np.arange(B * N).reshape(B, N)
    rng = np.random.default_rng(0)
    sampler = fastsim.MaskedSampler(0)
    taken = np.empty((steps, B, N), dtype=np.int32)
    t0, c0 = time.perf_counter(), time.process_time()
    for t in range(steps):
        if actions_kind == "numpy":
            actions = fastsim.sample_masked_actions(obs, rng)
        elif actions_kind == "c++":
            actions = sampler(obs)
        else:  # fastsim-bench's rule: kFirstSpeedAction + 2 + (t + k) % 2 for activated slots
            actions = np.where(obs["av_mask"] > 0, 4 + (t + flat) % 2, -1).astype(np.int32)
        obs, reward, terminated, truncated, info = env.step(actions)
        taken[t] = actions
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    env.close()
    return (wall, cpu), taken


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bench", default="build/bench/fastsim-bench")
    p.add_argument("--envs", type=int, default=8)
    p.add_argument("--duration", type=float, default=1200.0)
    p.add_argument("--repeats", type=int, default=3, help="best of this many runs of each (a shared machine)")
    p.add_argument("--threads", type=int, default=1, help="1, or the machine's cores (fastsim-bench's rows)")
    a = p.parse_args()
    opts = dict(map="lane_drop", num_envs=a.envs, split="eval", demand=2000, seed=1, episode_duration=a.duration,
                threads=a.threads)
    steps = int(a.duration) - 1
    n = a.envs * steps
    print(f"lane_drop, {a.envs} envs, {steps} steps each, {a.threads} thread(s), best of {a.repeats}")
    if os.path.exists(a.bench):
        print(f"  fastsim-bench env row                       {cpp_row(a.bench, a.envs, a.duration, a.threads):8.0f} env-steps/s")
    for name, kind in (("fastsim-bench's actions", "bench"), ("random masked, NumPy", "numpy"),
                       ("random masked, C++", "c++")):
        py_s, cpp_s = [], []
        for _ in range(a.repeats):  # interleaved, so that load from elsewhere hits both alike
            times, taken = python_run(opts, steps, kind)
            py_s.append(times)
            cpp_s.append(fastsim._core.replay_seconds(opts, taken))
        # Wall time follows the other processes on a shared machine; the CPU time spent is the cost.
        for k, what in ((1, "CPU"), (0, "wall")):
            py, cpp = min(t[k] for t in py_s), min(t[k] for t in cpp_s)
            print(f"  {name:24s} {what:4s}  C++ {n / cpp:8.0f}  Python {n / py:8.0f} env-steps/s  "
                  f"Python costs {100 * (py / cpp - 1):+.1f} %")


if __name__ == "__main__":
    main()
