// Every option of a training run, with the defaults of SPEC §7; written out as run.json.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "rl/env_config.hpp"
#include "rl/nn/actor_critic.hpp"
#include "rl/nn/adam.hpp"
#include "rl/nn/ppo_loss.hpp"

namespace fastsim::rl {

struct TrainConfig {
  std::string map = "lane_drop";
  uint64_t seed = 8715736;  // the first of the paper's seeds
  int iterations = 40;
  int envs = 8;     // B environments stepped in parallel
  int steps = 300;  // env-steps per environment and iteration (1 s each)
  int epochs = 3;
  int minibatches = 4;
  double gamma = 0.98;
  double lambda = 0.95;
  int checkpoint_every = 4;  // iterations; checkpoints are taken where every episode just ended
  EnvConfig env;             // AV share, observation range, reward, episodes
  nn::ModelConfig model;
  nn::AdamConfig adam;
  nn::PpoCoefficients ppo;
};

nlohmann::json to_json(const TrainConfig& c);
TrainConfig train_config_from_json(const nlohmann::json& j, const std::string& source);  // throws InputError

}  // namespace fastsim::rl
