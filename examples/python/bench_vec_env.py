"""Stepping lane_drop environments from Python against the C++ env row of fastsim-bench, the same work:
8 environments on the evaluation episodes of 2000 veh/h, 1199 one-second steps each, with (a) the very
actions of fastsim-bench (the AVs alternate between 0.66 and 1 x the limit: identical trajectories) and
(b) random masked actions drawn in NumPy every step. Prints env-steps per second of each and the ratios.

    PYTHONPATH=build/python python3 examples/python/bench_vec_env.py --bench build/bench/fastsim-bench
"""

import argparse
import json
import subprocess
import time

import numpy as np

import fastsim


def cpp_row(bench, envs, duration, threads):
    out = subprocess.run([bench, "--only", "env", "--maps", "lane_drop", "--envs", str(envs), "--duration",
                          str(duration), "--json"], check=True, capture_output=True, text=True).stdout
    rows = [r for r in json.loads(out) if r.get("kind") == "env" and r["threads"] == threads]
    return rows[0]["env_steps_per_s"]


def python_row(envs, duration, threads, random_actions):
    env = fastsim.VecEnv(map="lane_drop", num_envs=envs, split="eval", demand=2000, seed=1,
                         episode_duration=duration, threads=threads)
    obs, _ = env.reset()
    steps = int(duration) - 1
    flat = np.arange(envs * env.N).reshape(envs, env.N)
    rng = np.random.default_rng(0)
    t0 = time.perf_counter()
    for t in range(steps):
        if random_actions:
            actions = fastsim.sample_masked_actions(obs, rng)
        else:  # fastsim-bench's rule: kFirstSpeedAction + 2 + (t + k) % 2 for activated slots
            actions = np.where(obs["av_mask"] > 0, 4 + (t + flat) % 2, -1).astype(np.int32)
        obs, reward, terminated, truncated, info = env.step(actions)
    wall = time.perf_counter() - t0
    env.close()
    return envs * steps / wall


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bench", default="build/bench/fastsim-bench")
    p.add_argument("--envs", type=int, default=8)
    p.add_argument("--duration", type=float, default=1200.0)
    p.add_argument("--repeats", type=int, default=3, help="best of this many runs of each (a shared machine)")
    p.add_argument("--threads", type=int, default=1, help="1, or the machine's cores (fastsim-bench's rows)")
    a = p.parse_args()
    best = {"cpp": 0.0, "same": 0.0, "random": 0.0}
    for _ in range(a.repeats):  # interleaved, so that load from elsewhere hits all three alike
        best["cpp"] = max(best["cpp"], cpp_row(a.bench, a.envs, a.duration, a.threads))
        best["same"] = max(best["same"], python_row(a.envs, a.duration, a.threads, False))
        best["random"] = max(best["random"], python_row(a.envs, a.duration, a.threads, True))
    print(f"lane_drop, {a.envs} envs, {int(a.duration) - 1} steps each, {a.threads} thread(s), best of {a.repeats}")
    print(f"  C++ fastsim-bench env row          {best['cpp']:8.0f} env-steps/s")
    print(f"  Python VecEnv, the same actions    {best['same']:8.0f} env-steps/s  "
          f"cost {100 * (best['cpp'] / best['same'] - 1):+.1f} % vs C++")
    print(f"  Python VecEnv, random masked       {best['random']:8.0f} env-steps/s  "
          f"cost {100 * (best['cpp'] / best['random'] - 1):+.1f} % vs C++")


if __name__ == "__main__":
    main()
