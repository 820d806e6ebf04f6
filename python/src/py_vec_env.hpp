// fastsim.VecEnv: B environments of SPEC 5 stepped in C++ (rl::VecEnv, OpenMP over environments) with
// the observation as NumPy views of the environment's own buffers, Gymnasium's vector-env calls and
// automatic reset. The same dict and arrays are returned by every call: their contents change in place.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <optional>

#include "python/src/options.hpp"
#include "rl/vec_env.hpp"

namespace fastsim::py {

namespace pyb = pybind11;

// Everything a view may point into; shared with the arrays' capsules.
struct VecEnvBuffers {
  VecEnvBuffers(int B, int C, int N) : obs(B, C, N), final_obs(B, C, N), rewards(B), truncated(B), terminated(B),
                                       agent_ids(static_cast<size_t>(B) * N, -1) {}
  rl::BatchBuffers obs, final_obs;
  std::vector<float> rewards;
  std::vector<uint8_t> truncated, terminated;  // terminated stays 0: episodes end by their time limit only
  std::vector<int32_t> agent_ids;              // [B, N] trip index of each slot's AV, -1 empty
};

class PyVecEnv {
 public:
  explicit PyVecEnv(const EnvOptions& o);
  pyb::tuple reset(std::optional<uint64_t> seed);
  pyb::tuple step(const pyb::array& actions);
  void close();
  // Trip index (stable for a vehicle through its episode) of each slot's activated AV, -1 for empty.
  pyb::array agent_ids();
  pyb::dict last_episodes() const;
  int num_envs() const { return B_; }
  int C() const { return C_; }
  int N() const { return N_; }
  const EnvOptions& options() const { return setup_->options; }
  pyb::dict observation() const { return obs_; }
  double time_s(int b) const;

 private:
  void check_open() const;
  void check_actions(const int32_t* a) const;

  std::shared_ptr<const EnvSetup> setup_;
  rl::EnvConfig cfg_;
  std::unique_ptr<rl::VecEnv> venv_;
  std::shared_ptr<VecEnvBuffers> buf_;
  int B_ = 0, C_ = 0, N_ = 0;
  bool fresh_ = true;  // no step since the episodes began: reset() without a seed keeps them
  pyb::dict obs_, final_obs_, info_;
  pyb::array rewards_, truncated_, terminated_, agent_ids_;
};

void bind_vec_env(pyb::module_& m);

}  // namespace fastsim::py
