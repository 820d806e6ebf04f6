"""PPO on fastsim.VecEnv in one file, as CleanRL writes it (ppo.py): the SPEC 6 actor-critic of
fastsim_torch.py, masked multi-categorical actions over the activated AVs, the surrogate clipped per AV
(the C++ trainer's default, rl/nn/ppo_loss.hpp), GAE, bootstrapping from V at truncation, advantages
normalised per batch as the trainer does. Compare with `fastsim-train --persist 0 --init-full-speed-prob 0.95
--no-value-norm --target-kl 0 --lr-final LR/ITERATIONS` (the C++ defaults this file does not have).

    PYTHONPATH=build/python python3 examples/python/ppo_fastsim.py --total-timesteps 48000
"""

import argparse
import os
import sys
import time

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fastsim  # noqa: E402
import fastsim_torch  # noqa: E402


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--map", default="lane_drop")
    p.add_argument("--seed", type=int, default=8715736)
    p.add_argument("--num-envs", type=int, default=8)
    p.add_argument("--num-steps", type=int, default=300, help="env-steps per environment and iteration")
    p.add_argument("--total-timesteps", type=int, default=8 * 300 * 20)
    p.add_argument("--episode-duration", type=float, default=1200.0)
    p.add_argument("--av-share", type=float, default=0.2)
    p.add_argument("--obs-range", type=float, default=100.0)
    p.add_argument("--variant", default="dvc", choices=["dvc", "cvc"])
    p.add_argument("--d", type=int, default=64)
    p.add_argument("--heads", type=int, default=4)
    p.add_argument("--learning-rate", type=float, default=3e-4)
    p.add_argument("--gamma", type=float, default=0.98)
    p.add_argument("--gae-lambda", type=float, default=0.95)
    p.add_argument("--num-minibatches", type=int, default=4)
    p.add_argument("--update-epochs", type=int, default=3)
    p.add_argument("--clip-coef", type=float, default=0.2)
    p.add_argument("--ent-coef", type=float, default=0.001)
    p.add_argument("--vf-coef", type=float, default=0.5)
    p.add_argument("--max-grad-norm", type=float, default=0.5)
    p.add_argument("--chunks", type=int, default=8,
                   help="split each minibatch into this many chunks of similar vehicle counts, gradients accumulated "
                        "(the same loss; the attention pads each chunk to its own largest count, not the minibatch's)")
    p.add_argument("--threads", type=int, default=0, help="OpenMP threads of the environments (0: all)")
    p.add_argument("--init-full-speed-prob", type=float, default=0.95,
                   help="first policy's probability of full speed (fastsim-train's prior: it drives like no control)")
    p.add_argument("--checkpoint", default=None, help="start from this fastsim policy.bin / checkpoint.bin")
    p.add_argument("--csv", default=None,
                   help="write the learning curve here, a row per iteration, columns named as fastsim-train's train.csv")
    args = p.parse_args(argv)
    args.batch_size = args.num_envs * args.num_steps
    args.minibatch_size = args.batch_size // args.num_minibatches
    args.num_iterations = max(1, args.total_timesteps // args.batch_size)
    return args


def sample(logits, action_mask, active, generator):
    """Masked multi-categorical: an action per activated slot (-1 elsewhere) and its log-probability."""
    lp, allowed = fastsim_torch.masked_log_probs(logits, action_mask, active)
    probs = torch.where(allowed, lp.exp(), torch.zeros_like(lp))
    probs = torch.where(active[..., None], probs, torch.full_like(probs, 1.0))  # any row for empty slots
    a = torch.multinomial(probs.view(-1, probs.shape[-1]), 1, generator=generator).view(active.shape)
    logp = lp.gather(2, a[..., None])[..., 0] * active
    return torch.where(active, a, torch.full_like(a, -1)), logp


class CurveWriter:
    """The learning curve, written to NAME.tmp and renamed to NAME when the run ends (an interrupted run
    leaves no half curve under the final name)."""

    COLUMNS = ["iteration", "env_steps", "wall_s", "mean_reward", "episodes_finished", "episode_throughput_pct",
               "explained_variance", "entropy_per_av", "lr"]

    def __init__(self, path):
        self.path, self.tmp = path, path + ".tmp"
        self.f = open(self.tmp, "w")
        self.f.write(",".join(self.COLUMNS) + "\n")

    def row(self, **values):
        self.f.write(",".join(f"{values[c]:.6g}" if isinstance(values[c], float) else str(values[c])
                              for c in self.COLUMNS) + "\n")
        self.f.flush()

    def close(self):
        self.f.close()
        os.replace(self.tmp, self.path)


def init_policy_prior(agent, full_speed_prob):
    """fastsim-train's start (Trainer::init_policy_prior): output layers at 1 % of their Xavier scale and
    the head's bias giving full speed (action 5) this probability, the other five logits 0."""
    with torch.no_grad():
        agent.p("actor.head.W").mul_(0.01)
        agent.p("critic.value.W").mul_(0.01)
        agent.p("actor.head.b")[5] = np.log(full_speed_prob * 5 / (1 - full_speed_prob))


def main(argv=None):
    args = parse_args(argv)
    torch.manual_seed(args.seed)
    gen = torch.Generator().manual_seed(args.seed)
    envs = fastsim.VecEnv(map=args.map, num_envs=args.num_envs, av_share=args.av_share, obs_range=args.obs_range,
                          variant=args.variant, seed=args.seed, threads=args.threads,
                          episode_duration=args.episode_duration)
    if args.checkpoint:
        agent = fastsim_torch.ActorCritic.from_checkpoint(args.checkpoint)
    else:
        cfg = dict(fastsim_torch.TRAINER_DEFAULTS, variant=args.variant, d=args.d, heads=args.heads, ff=2 * args.d)
        agent = fastsim_torch.ActorCritic(cfg)
        init_policy_prior(agent, args.init_full_speed_prob)
    optimizer = torch.optim.Adam(agent.parameters(), lr=args.learning_rate, eps=1e-8)

    # Rollout storage: copies of the observation views, per step.
    T, B = args.num_steps, args.num_envs
    obs, _ = envs.reset(seed=args.seed)
    store = {k: np.zeros((T,) + v.shape, v.dtype) for k, v in obs.items()}
    actions = torch.zeros((T, B, envs.N), dtype=torch.long)
    logp_av = torch.zeros((T, B, envs.N))
    rewards = torch.zeros((T, B))
    dones = torch.zeros((T, B))
    values = torch.zeros((T, B))
    global_step, start = 0, time.time()
    curve = CurveWriter(args.csv) if args.csv else None

    for iteration in range(1, args.num_iterations + 1):
        frac = 1.0 - (iteration - 1.0) / args.num_iterations
        optimizer.param_groups[0]["lr"] = frac * args.learning_rate
        for step in range(T):
            global_step += B
            for k, v in obs.items():
                store[k][step] = v
            with torch.no_grad():
                logits, value, active = agent(obs)
                action, lp = sample(logits, obs["action_mask"], active, gen)
            values[step], actions[step], logp_av[step] = value, action, lp
            obs, reward, terminated, truncated, info = envs.step(action.numpy().astype(np.int32))
            r = torch.as_tensor(reward.copy())
            if truncated.any():
                # Truncation is not termination: bootstrap from the value of the final state.
                with torch.no_grad():
                    _, v_final, _ = agent(info["final_observation"])
                r += args.gamma * v_final * torch.as_tensor(truncated.copy()).float()
            rewards[step] = r
            dones[step] = torch.as_tensor((terminated | truncated).copy()).float()

        # GAE (dones[t]: the episode ended after step t).
        with torch.no_grad():
            _, next_value, _ = agent(obs)
        advantages = torch.zeros_like(rewards)
        lastgaelam = 0
        for t in reversed(range(T)):
            nextnonterminal = 1.0 - dones[t]
            nextvalues = next_value if t == T - 1 else values[t + 1]
            delta = rewards[t] + args.gamma * nextvalues * nextnonterminal - values[t]
            advantages[t] = lastgaelam = delta + args.gamma * args.gae_lambda * nextnonterminal * lastgaelam
        returns = advantages + values

        b_obs = {k: v.reshape((T * B,) + v.shape[2:]) for k, v in store.items()}
        b_actions, b_logp_av = actions.reshape(T * B, -1), logp_av.reshape(T * B, -1)
        b_adv, b_returns = advantages.reshape(-1).clone(), returns.reshape(-1)
        # Normalised once per batch over the decisions with an activated AV, as the C++ trainer does
        # (rl/ppo/advantages.cpp; CleanRL normalises per minibatch over all samples).
        with_av = torch.as_tensor((b_obs["av_mask"].reshape(T * B, -1) > 0).any(axis=1))
        if with_av.any():
            a = b_adv[with_av]
            b_adv[with_av] = (a - a.mean()) / (a.std(unbiased=False) + 1e-8)
        # Vehicles per sample: chunks of similar counts keep the padded T x T attention small.
        b_counts = (b_obs["state_mask"] > 0).sum(1)
        b_inds = np.arange(args.batch_size)
        for epoch in range(args.update_epochs):
            np.random.default_rng(args.seed + iteration * 100 + epoch).shuffle(b_inds)
            for begin in range(0, args.batch_size, args.minibatch_size):
                mb = b_inds[begin:begin + args.minibatch_size]
                mb = mb[np.argsort(b_counts[mb], kind="stable")]
                avs = max(int((b_obs["av_mask"][mb] > 0).sum()), 1)
                optimizer.zero_grad()
                loss, entropy, value = 0.0, [], []
                for chunk in np.array_split(mb, min(args.chunks, len(mb))):
                    c_obs = {k: v[chunk] for k, v in b_obs.items()}
                    # Each AV decision of the minibatch weighs the same in the policy term, each sample in the
                    # value term: the scales are the minibatch's, so the chunks' gradients sum to its gradient.
                    c_loss, terms = fastsim_torch.ppo_loss(
                        agent, c_obs, b_actions[chunk], b_logp_av[chunk], b_logp_av[chunk].sum(1), b_adv[chunk],
                        b_returns[chunk], clip=args.clip_coef, value_coef=args.vf_coef, entropy_coef=args.ent_coef,
                        ratio="per_av", policy_scale=1.0 / avs, value_scale=1.0 / len(mb))
                    c_loss.backward()
                    loss += c_loss.item()
                    entropy.append(terms["entropy"].detach())
                    value.append(terms["value"].detach())
                # Per AV decision, as train.csv's entropy_per_av (terms["entropy"] is per sample, summed over its AVs).
                entropy_per_av = (torch.cat(entropy).sum() / avs).item()
                value = torch.cat(value)
                torch.nn.utils.clip_grad_norm_(agent.parameters(), args.max_grad_norm)
                optimizer.step()
        y_pred, y_true = values.reshape(-1).numpy(), b_returns.numpy()
        var_y = np.var(y_true)
        explained_var = np.nan if var_y == 0 else 1 - np.var(y_true - y_pred) / var_y
        ep = envs.last_episodes()
        done_tp = [t for t, v in zip(ep["throughput_pct"], ep["valid"]) if v]
        print(f"iteration {iteration}/{args.num_iterations} steps {global_step} SPS {int(global_step / (time.time() - start))} "
              f"loss {loss:.4f} value_loss {value.sub(torch.as_tensor(b_returns[mb])).pow(2).mean().item():.4f} "
              f"entropy/AV {entropy_per_av:.3f} explained_var {explained_var:.3f} mean_reward {rewards.mean().item():.3f} "
              f"throughput {np.mean(done_tp) if done_tp else float('nan'):.1f}", flush=True)
        if curve:
            curve.row(iteration=iteration, env_steps=global_step, wall_s=time.time() - start,
                      mean_reward=rewards.mean().item(), episodes_finished=len(done_tp),
                      episode_throughput_pct=np.mean(done_tp) if done_tp else float("nan"),
                      explained_variance=explained_var, entropy_per_av=entropy_per_av,
                      lr=optimizer.param_groups[0]["lr"])
    if curve:
        curve.close()
    envs.close()
    return agent


if __name__ == "__main__":
    main()
