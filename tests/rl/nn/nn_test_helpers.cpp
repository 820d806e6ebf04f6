// Random samples for the network tests.
#include "tests/rl/nn/nn_test_helpers.hpp"

namespace fastsim::nn::test {

RandomSample::RandomSample(int c, int n, int present, int avs, uint64_t seed)
    : state_mask(c, 0.0f),
      features(c * 8, 0.0f),
      av_mask(n, 0.0f),
      obs_mask(n * c, 0.0f),
      action_mask(n * 6, 0.0f),
      av_row(n, -1),
      C(c),
      N(n) {
  Rng rng(seed);
  std::vector<int> rows;
  for (int r = 0; r < c && static_cast<int>(rows.size()) < present; ++r)
    if (rng.uniform() < 0.8 || c - r <= present - static_cast<int>(rows.size())) rows.push_back(r);
  for (int r : rows) {
    state_mask[r] = 1.0f;
    for (int f = 0; f < 8; ++f) features[r * 8 + f] = static_cast<float>(2.0 * rng.uniform() - 1.0);
  }
  for (int k = 0; k < avs && k < static_cast<int>(rows.size()); ++k) {
    const int slot = k;
    av_mask[slot] = 1.0f;
    av_row[slot] = rows[rows.size() - 1 - k];  // distinct rows, not in slot order
    for (int r : rows) obs_mask[slot * c + r] = rng.uniform() < 0.6 ? 1.0f : 0.0f;
    obs_mask[slot * c + av_row[slot]] = 1.0f;
    bool any = false;
    for (int a = 0; a < 6; ++a) {
      action_mask[slot * 6 + a] = rng.uniform() < 0.7 ? 1.0f : 0.0f;
      any |= action_mask[slot * 6 + a] > 0;
    }
    if (!any) action_mask[slot * 6 + 2] = 1.0f;
  }
}

SampleView RandomSample::view() const {
  return {state_mask.data(), features.data(), av_mask.data(), av_row.data(), obs_mask.data(), action_mask.data(), C, N};
}

}  // namespace fastsim::nn::test
