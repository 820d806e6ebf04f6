#include "rl/ppo/loaded_policy.hpp"

#include <nlohmann/json.hpp>

#include "rl/ppo/evaluate.hpp"
#include "sim/common/error.hpp"

namespace fastsim::rl {

LoadedPolicy load_policy(const std::string& path) {
  const nn::Checkpoint ckpt = nn::load_checkpoint(path);
  LoadedPolicy p;
  try {
    const auto info = nlohmann::json::parse(std::string(ckpt.extra.begin(), ckpt.extra.end()));
    p.run = train_config_from_json(info.at("run"), path);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": no run description inside: " + e.what());
  }
  check_policy_fits_env(ckpt.model, path);
  p.model_config = ckpt.model;
  p.model = std::make_unique<nn::ActorCritic<float>>(ckpt.model);
  nn::check_matches(ckpt, path, ckpt.model, p.model->layout());
  p.params.assign(ckpt.params.begin(), ckpt.params.end());
  return p;
}

}  // namespace fastsim::rl
