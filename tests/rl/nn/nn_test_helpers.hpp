// Random samples in the environment's layout and finite differences, for the network tests.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "rl/nn/actor_critic.hpp"
#include "sim/common/rng.hpp"

namespace fastsim::nn::test {

struct RandomSample {
  std::vector<float> state_mask, features, av_mask, obs_mask, action_mask;
  std::vector<int32_t> av_row;
  int C, N;
  // C rows (`present` of them existing), N slots (`avs` of them activated AVs on existing rows).
  RandomSample(int C, int N, int present, int avs, uint64_t seed);
  SampleView view() const;
};

// Central finite difference of f with respect to x.
inline double finite_difference(const std::function<double()>& f, double& x, double eps) {
  const double x0 = x;
  x = x0 + eps;
  const double fp = f();
  x = x0 - eps;
  const double fm = f();
  x = x0;
  return (fp - fm) / (2.0 * eps);
}

constexpr double kFdEps = 1e-6;       // double precision: truncation ~eps^2, rounding ~1e-16 / eps
constexpr double kGradRelTol = 1e-5;  // relative to max(1, |analytic|, |numeric|)

inline bool grad_close(double analytic, double numeric) {
  return std::fabs(analytic - numeric) <= kGradRelTol * std::max({1.0, std::fabs(analytic), std::fabs(numeric)});
}

// A small model for the tests: width 8, two heads, feed-forward 12, two layers.
inline ModelConfig small(ActorVariant v) {
  ModelConfig m;
  m.d = 8;
  m.heads = 2;
  m.ff = 12;
  m.layers = 2;
  m.variant = v;
  return m;
}

}  // namespace fastsim::nn::test
