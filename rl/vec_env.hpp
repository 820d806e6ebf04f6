// B environments stepped in parallel with OpenMP (one thread per environment at a time, each
// environment single-threaded), writing into caller-owned contiguous buffers [B x ...]. Each env owns
// its RNG stream through its episodes, so results do not depend on the thread count.
#pragma once
#include <cstdint>
#include <vector>

#include "rl/env.hpp"

namespace fastsim::rl {

// Batched views: the ObsView of environment 0 in buffers that hold B of them back to back
// (state_mask [B x C], features [B x C x 8], ..., action_mask [B x N x 6]).
struct BatchView {
  ObsView first;
  int C = 0, N = 0;
  ObsView at(int b) const;  // the view of environment b
};

// Owning storage for one batch of observations, for callers that want it (the trainer, tests).
struct BatchBuffers {
  BatchBuffers(int B, int C, int N);
  std::vector<float> state_mask, features, av_mask, obs_mask, action_mask;
  std::vector<int32_t> av_row;
  BatchView view();
  int B, C, N;
};

class VecEnv {
 public:
  VecEnv(const RlMap& map, const RouteTable& routes, const EnvConfig& cfg, int num_envs);
  int size() const { return static_cast<int>(envs_.size()); }
  int C() const { return envs_.front().C(); }
  int N() const { return envs_.front().N(); }
  Env& env(int b) { return envs_[b]; }
  const Env& env(int b) const { return envs_[b]; }

  void observe(const BatchView& obs) const;
  // actions [B x N]; rewards [B]; truncated [B]. Envs whose episode ended write their last state into
  // final_obs (when given, for bootstrapping from V), start their next episode, and obs shows its start.
  void step(const int32_t* actions, float* rewards, uint8_t* truncated, const BatchView& obs,
            const BatchView* final_obs = nullptr);

 private:
  std::vector<Env> envs_;
};

}  // namespace fastsim::rl
