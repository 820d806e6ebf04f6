// Evaluation on the fixed evaluation episodes of a condition: every episode runs to its end with a
// controller (no control, or a trained policy acting greedily on the activated AVs); the metrics of
// §8 over all episodes.
#pragma once
#include <string>
#include <vector>

#include "rl/env_config.hpp"
#include "rl/nn/actor_critic.hpp"
#include "sim/metrics.hpp"
#include "sim/route_table.hpp"

namespace fastsim::rl {

struct PolicyRef {
  const nn::ActorCritic<float>* model = nullptr;  // nullptr: no control (NC)
  const float* params = nullptr;
};

Metrics evaluate(const Map& map, const RouteTable& routes, const EnvConfig& cfg, double demand_vph, int episodes,
                 const PolicyRef& policy);

}  // namespace fastsim::rl
