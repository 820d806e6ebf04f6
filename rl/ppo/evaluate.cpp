// Evaluation: one environment per episode, in parallel over episodes (each single-threaded).
#include "rl/ppo/evaluate.hpp"

#include <memory>

#include "rl/env.hpp"
#include "rl/ppo/policy.hpp"
#include "rl/vec_env.hpp"
#include "sim/error.hpp"

namespace fastsim::rl {

Metrics evaluate(const Map& map, const RouteTable& routes, const EnvConfig& base, double demand_vph, int episodes,
                 const PolicyRef& policy) {
  EnvConfig cfg = base;
  cfg.split = EpisodeSplit::Eval;
  cfg.eval_condition_vph = demand_vph;
  if (episodes < 1 || episodes > cfg.episodes.eval_size)
    throw InputError("the number of evaluation episodes must be within [1, " + std::to_string(cfg.episodes.eval_size) +
                     "]");
  std::vector<std::unique_ptr<Env>> envs;
  for (int e = 0; e < episodes; ++e) envs.push_back(std::make_unique<Env>(map, routes, cfg, e, episodes));
  std::vector<std::string> errors(episodes);
#pragma omp parallel for schedule(dynamic, 1)
  for (int e = 0; e < episodes; ++e) {
    try {
      Env& env = *envs[e];
      BatchBuffers obs(1, env.C(), env.N());
      std::vector<int32_t> actions(env.N(), -1);
      nn::SampleCache<float> cache;
      bool done = false;
      while (!done) {
        if (policy.model) {
          env.observe(obs.view().at(0));
          act(*policy.model, policy.params, sample_view(obs.view().at(0), env.C(), env.N()), cache, nullptr,
              actions.data());
        }
        done = env.step(actions.data()).truncated;
      }
    } catch (const std::exception& ex) {
      errors[e] = ex.what();
    }
  }
  for (const std::string& err : errors)
    if (!err.empty()) throw InvariantError("evaluation: " + err);
  MetricsAccumulator acc;
  for (const auto& env : envs) acc.add(env->world(), cfg.episodes.duration_s);
  return acc.result();
}

}  // namespace fastsim::rl
