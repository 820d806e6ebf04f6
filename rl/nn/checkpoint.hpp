// Checkpoint files: magic, format version, model hyper-parameters, named tensor shapes, parameters,
// optimiser state, an opaque block for the trainer (RNG, episode cursor, ...), and a checksum over all
// of it. Written atomically (temp file + rename); a truncated, corrupted or mismatched file is rejected
// with an InputError naming the file and the problem.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "rl/nn/actor_critic.hpp"
#include "rl/nn/adam.hpp"

namespace fastsim::nn {

// 2: the critic's width and feed-forward size follow the model config (version 1 files, which have
// neither, are read as a critic the actor's size). 3: and its heads (older files: the actor's heads).
constexpr uint32_t kCheckpointVersion = 3;

struct Checkpoint {
  ModelConfig model;
  std::vector<TensorSpec> tensors;
  std::vector<float> params;
  AdamState<float> adam;       // empty m / v: no optimiser state (a policy file)
  std::vector<uint8_t> extra;  // trainer state, opaque here
};

void save_checkpoint(const std::string& path, const Checkpoint& ckpt);
Checkpoint load_checkpoint(const std::string& path);
// FNV-1a over a checkpoint's bytes; the file ends with it (little-endian) so that damage is detected.
uint64_t checkpoint_checksum(const uint8_t* data, size_t n);
// The checkpoint in `bytes` (a file's whole content); `source` names it in errors (InputError).
Checkpoint parse_checkpoint(const std::vector<uint8_t>& bytes, const std::string& source);

// Throws InputError unless the checkpoint's hyper-parameters and tensor shapes match `layout`.
void check_matches(const Checkpoint& ckpt, const std::string& path, const ModelConfig& model,
                   const ParamLayout& layout);

}  // namespace fastsim::nn
