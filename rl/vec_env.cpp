// Parallel stepping over environments.
#include "rl/vec_env.hpp"

#include <string>

#include "sim/common/error.hpp"

namespace fastsim::rl {

ObsView BatchView::at(int b) const {
  const size_t bb = static_cast<size_t>(b);
  ObsView v;
  v.state_mask = first.state_mask + bb * C;
  v.features = first.features + bb * C * kFeatures;
  v.av_mask = first.av_mask + bb * N;
  v.av_row = first.av_row + bb * N;
  v.obs_mask = first.obs_mask + bb * N * C;
  v.action_mask = first.action_mask + bb * N * kActions;
  return v;
}

BatchBuffers::BatchBuffers(int b, int c, int n)
    : state_mask(static_cast<size_t>(b) * c),
      features(static_cast<size_t>(b) * c * kFeatures),
      av_mask(static_cast<size_t>(b) * n),
      obs_mask(static_cast<size_t>(b) * n * c),
      action_mask(static_cast<size_t>(b) * n * kActions),
      av_row(static_cast<size_t>(b) * n),
      B(b),
      C(c),
      N(n) {}

BatchView BatchBuffers::view() {
  return {
      {state_mask.data(), features.data(), av_mask.data(), av_row.data(), obs_mask.data(), action_mask.data()}, C, N};
}

VecEnv::VecEnv(const RlMap& map, const RouteTable& routes, const EnvConfig& cfg, int num_envs) {
  if (num_envs < 1) throw InputError("the number of environments must be positive");
  envs_.reserve(num_envs);
  for (int b = 0; b < num_envs; ++b) envs_.emplace_back(map, routes, cfg, b, num_envs);
}

void VecEnv::observe(const BatchView& obs) const {
#pragma omp parallel for schedule(static)
  for (int b = 0; b < size(); ++b) envs_[b].observe(obs.at(b));
}

void VecEnv::step(const int32_t* actions, float* rewards, uint8_t* truncated, const BatchView& obs,
                  const BatchView* final_obs) {
  const int n = N();
  // Exceptions must not leave an OpenMP region: the first error (in env order) is rethrown after it.
  int failed = size();
  std::string error;
#pragma omp parallel for schedule(static)
  for (int b = 0; b < size(); ++b) {
    try {
      Env& e = envs_[b];
      const StepResult r = e.step(actions + static_cast<size_t>(b) * n);
      rewards[b] = static_cast<float>(r.reward);
      truncated[b] = r.truncated ? 1 : 0;
      if (r.truncated) {
        if (final_obs) e.observe(final_obs->at(b));
        e.reset_next();
      }
      e.observe(obs.at(b));
    } catch (const std::exception& ex) {
#pragma omp critical(vec_env_error)
      if (b < failed) {
        failed = b;
        error = ex.what();
      }
    }
  }
  if (failed < size()) throw InvariantError("environment " + std::to_string(failed) + ": " + error);
}

}  // namespace fastsim::rl
