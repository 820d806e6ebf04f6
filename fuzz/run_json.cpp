// libFuzzer harness: run.json as --resume reads it (JSON, then the run description, then its model).
// Any input must give a configuration or an InputError.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "rl/nn/actor_critic.hpp"
#include "rl/ppo/train_config.hpp"
#include "sim/common/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {  // parse_error or out_of_range (1e999)
    return 0;  // fastsim-train reports it as malformed JSON
  }
  try {
    const fastsim::rl::TrainConfig c = fastsim::rl::train_config_from_json(j, "fuzz/run.json");
    const fastsim::nn::ActorCritic<float> model(c.model);
    (void)model;
  } catch (const fastsim::InputError&) {
  }
  return 0;
}
