// A trained policy read back from a policy.bin or checkpoint.bin of fastsim-train: its network, its
// parameters at the network's alignment, and the run description it was trained with (map, AV share,
// observation range, speed actions). Shared by fastsim-eval and validate-against-sumo, so that both
// read a policy the same way.
#pragma once
#include <memory>
#include <string>

#include "rl/nn/actor_critic.hpp"
#include "rl/nn/checkpoint.hpp"
#include "rl/nn/params.hpp"
#include "rl/ppo/train_config.hpp"

namespace fastsim::rl {

struct LoadedPolicy {
  TrainConfig run;  // the run description stored inside the file
  nn::ModelConfig model_config;
  std::unique_ptr<nn::ActorCritic<float>> model;
  // At the network's alignment (nn::ParamVector), so that evaluations are identical run to run.
  nn::ParamVector<float> params;
};

// Throws InputError naming the file: unreadable, no run description inside, or a network that does not
// read this environment's features or give its actions.
LoadedPolicy load_policy(const std::string& path);

}  // namespace fastsim::rl
