// libFuzzer harness: the checkpoint loader, then what fastsim-eval does with a checkpoint that loads
// (its model built and its tensors checked against that model's layout). Each input is tried as it is
// and with its trailing checksum recomputed, so that mutations also reach the parser behind the
// checksum. Any input must load or give an InputError.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "rl/nn/actor_critic.hpp"
#include "rl/nn/checkpoint.hpp"
#include "sim/common/error.hpp"

namespace {

void load_and_check(const std::vector<uint8_t>& bytes) {
  try {
    const fastsim::nn::Checkpoint c = fastsim::nn::parse_checkpoint(bytes, "fuzz.bin");
    const fastsim::nn::ActorCritic<float> model(c.model);
    fastsim::nn::check_matches(c, "fuzz.bin", c.model, model.layout());
  } catch (const fastsim::InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<uint8_t> bytes(data, data + size);
  load_and_check(bytes);
  if (size >= 8) {
    const uint64_t sum = fastsim::nn::checkpoint_checksum(bytes.data(), size - 8);
    std::memcpy(bytes.data() + size - 8, &sum, 8);
    load_and_check(bytes);
  }
  return 0;
}
