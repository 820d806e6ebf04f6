// libFuzzer harness: the checkpoint loader, then what fastsim-eval does with a checkpoint that loads
// (its model built and its tensors checked against that model's layout). Any input must load or give
// an InputError.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "rl/nn/actor_critic.hpp"
#include "rl/nn/checkpoint.hpp"
#include "sim/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  try {
    const fastsim::nn::Checkpoint c = fastsim::nn::parse_checkpoint(bytes, "fuzz.bin");
    const fastsim::nn::ActorCritic<float> model(c.model);
    fastsim::nn::check_matches(c, "fuzz.bin", c.model, model.layout());
  } catch (const fastsim::InputError&) {
  }
  return 0;
}
