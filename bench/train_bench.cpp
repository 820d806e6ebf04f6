// Whole PPO iterations timed through the trainer's own per-phase timing.
#include "bench/train_bench.hpp"

#include <omp.h>

#include <filesystem>

#include "rl/ppo/ppo_alone_defaults.hpp"
#include "rl/ppo/trainer.hpp"
#include "sim/common/error.hpp"

namespace fastsim::bench {

TrainRow bench_training(const rl::RlMap& map, const RouteTable& routes, int threads, int iterations,
                        const CriticShape& critic) {
  omp_set_num_threads(threads);
  // The defaults of fastsim-train on this map, PPO alone; the trainer times rollout and update only (its
  // greedy selection every few iterations runs outside the timed iteration, as in train.csv's wall_s).
  rl::TrainConfig cfg;
  cfg.map = map.scenario.name;
  rl::apply_ppo_alone_defaults(cfg, [](const std::string& name) { return name == "--iterations"; });
  cfg.iterations = iterations;
  cfg.model = model_with_critic(critic);
  std::string tmpl = (std::filesystem::temp_directory_path() / "fastsim-bench-train-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw InputError("fastsim-bench: cannot create a temporary run directory");
  const std::string dir = tmpl;
  TrainRow row;
  row.map = map.scenario.name;
  row.threads = threads;
  row.iterations = iterations;
  row.critic_d = cfg.model.critic_width();
  row.critic_ff = cfg.model.critic_ff_size();
  row.critic_heads = cfg.model.critic_head_count();
  rl::IterationTiming sum;
  double wall = 0.0, vehicles = 0.0, avs = 0.0, flops = 0.0;
  try {
    rl::Trainer trainer(map, routes, cfg, dir, false);
    trainer.run([&](const rl::IterationLog& log) {
      const rl::IterationTiming& t = log.timing;
      sum.sim_s += t.sim_s;
      sum.act_s += t.act_s;
      sum.nc_reference_s += t.nc_reference_s;
      sum.update_s += t.update_s;
      sum.optimiser_s += t.optimiser_s;
      sum.update_forward_thread_s += t.update_forward_thread_s;
      sum.update_backward_thread_s += t.update_backward_thread_s;
      row.env_steps = log.env_steps;
      vehicles += log.vehicles_per_decision / iterations;
      avs += log.avs_per_decision / iterations;
      // Updates taken x minibatch share = passes over the batch (fewer than epochs after a KL stop).
      const double passes = static_cast<double>(log.updates) / cfg.minibatches;
      flops += t.forward_flops * (1.0 + 3.0 * passes);
      wall = log.wall_s;
    });
  } catch (...) {
    std::filesystem::remove_all(dir);
    throw;
  }
  std::filesystem::remove_all(dir);
  row.wall_s = wall;
  row.vehicles_per_sample = vehicles;
  row.avs_per_sample = avs;
  row.network_gflops = wall > 0 ? flops / wall / 1e9 : 0.0;
  row.env_steps_per_s = wall > 0 ? row.env_steps / wall : 0.0;
  auto pct = [&](double s) { return wall > 0 ? 100.0 * s / wall : 0.0; };
  // The gradient passes run in parallel: their thread-seconds split the update's wall time (less the
  // optimiser) in proportion.
  const double thread_s = sum.update_forward_thread_s + sum.update_backward_thread_s;
  const double grad_wall = sum.update_s - sum.optimiser_s;
  row.sim_pct = pct(sum.sim_s);
  row.act_pct = pct(sum.act_s);
  row.nc_reference_pct = pct(sum.nc_reference_s);
  row.forward_pct = thread_s > 0 ? pct(grad_wall * sum.update_forward_thread_s / thread_s) : 0.0;
  row.backward_pct = thread_s > 0 ? pct(grad_wall * sum.update_backward_thread_s / thread_s) : 0.0;
  row.optimiser_pct = pct(sum.optimiser_s);
  row.other_pct = 100.0 - row.sim_pct - row.act_pct - row.nc_reference_pct - row.forward_pct - row.backward_pct -
                  row.optimiser_pct;
  return row;
}

}  // namespace fastsim::bench
