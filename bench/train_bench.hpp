// Training speed rows of fastsim-bench (--only train): env-steps per second of whole PPO iterations
// (rollout + update) with the trainer's default settings, and where the time went.
#pragma once
#include <string>
#include <vector>

#include "bench/nn_bench.hpp"
#include "sim/net/route_table.hpp"
#include "rl/rl_scenario.hpp"

namespace fastsim::bench {

struct TrainRow {
  std::string map;
  int threads = 1, iterations = 0;
  int critic_d = 0, critic_ff = 0, critic_heads = 0;  // the critic's width, feed-forward size, heads
  long long env_steps = 0;
  double wall_s = 0.0, env_steps_per_s = 0.0;
  double vehicles_per_sample = 0.0, avs_per_sample = 0.0;
  // Network GFLOP/s over the whole run: every rollout sample's forward, and each update pass counted as
  // a forward and a backward of twice its FLOPs (the update passes per sample = epochs run).
  double network_gflops = 0.0;
  // Shares of the wall time, %: simulation (env steps), the rollout's forward passes, the collapse
  // guard's uncontrolled episodes, the update's forward (with the loss), backward and optimiser, rest.
  double sim_pct = 0.0, act_pct = 0.0, nc_reference_pct = 0.0, forward_pct = 0.0, backward_pct = 0.0,
         optimiser_pct = 0.0, other_pct = 0.0;
};

// Trains `iterations` PPO iterations from scratch in a temporary run directory (removed afterwards)
// with `threads` OpenMP threads. Four iterations of 300 steps are one whole 1200 s episode per
// environment, so the rate averages over an empty and a congested road.
TrainRow bench_training(const rl::RlMap& map, const RouteTable& routes, int threads, int iterations,
                        const CriticShape& critic);

}  // namespace fastsim::bench
