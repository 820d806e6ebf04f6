// GAE with the truncation bootstrap and the advantage normalisation, on hand-computed values.
#include <catch2/catch.hpp>
#include <cmath>

#include "rl/ppo/advantages.hpp"

using namespace fastsim::rl;

namespace {
constexpr double kTol = 1e-12;      // a few additions and multiplications in double
constexpr double kNormTol = 1e-7;   // normalisation divides by std + 1e-8 (the floor shifts the 7th digit)
}

TEST_CASE("GAE: hand values of one environment, bootstrapped after the last step", "[unit][ppo]") {
  // T = 3, gamma 0.9, lambda 0.5; rewards 1, 0, 2; values 0.5, 1.0, 1.5; V(after) = 2.
  const std::vector<double> reward = {1, 0, 2}, value = {0.5, 1.0, 1.5}, final_value = {0, 0, 0}, boot = {2.0};
  const std::vector<uint8_t> trunc = {0, 0, 0};
  std::vector<double> adv, ret;
  compute_gae({1, 3, &reward, &value, &trunc, &final_value, &boot}, 0.9, 0.5, adv, ret);
  // delta_2 = 2 + 0.9*2 - 1.5 = 2.3; delta_1 = 0 + 0.9*1.5 - 1 = 0.35; delta_0 = 1 + 0.9*1 - 0.5 = 1.4
  // A_2 = 2.3; A_1 = 0.35 + 0.45*2.3 = 1.385; A_0 = 1.4 + 0.45*1.385 = 2.02325
  CHECK(adv[2] == Approx(2.3).margin(kTol));
  CHECK(adv[1] == Approx(1.385).margin(kTol));
  CHECK(adv[0] == Approx(2.02325).margin(kTol));
  for (int i = 0; i < 3; ++i) CHECK(ret[i] == Approx(adv[i] + value[i]).margin(kTol));
}

TEST_CASE("GAE: a truncation bootstraps from its episode's final state, nothing flows across", "[unit][ppo]") {
  // Two environments, T = 3, index t * B + b. Env 0 truncates after step 1 (its episode ended in a state
  // worth 4); steps 2 belong to the next episode, bootstrapped by V(after) = 1. Env 1 never truncates.
  const int B = 2, T = 3;
  const std::vector<double> reward = {1, 1, 1, 1, 1, 1};
  const std::vector<double> value = {0, 0, 0, 0, 0, 0};
  const std::vector<uint8_t> trunc = {0, 0, 1, 0, 0, 0};
  const std::vector<double> final_value = {0, 0, 4, 0, 0, 0};
  const std::vector<double> boot = {1, 1};
  std::vector<double> adv, ret;
  compute_gae({B, T, &reward, &value, &trunc, &final_value, &boot}, 0.5, 1.0, adv, ret);
  // env 0: t=2 (i=4): 1 + 0.5*1 = 1.5. t=1 (i=2, truncated): 1 + 0.5*4 = 3, gae reset, so A = 3.
  // t=0 (i=0): delta = 1 + 0.5*0 - 0 = 1; A = 1 + 0.5*3 = 2.5.
  CHECK(adv[4] == Approx(1.5).margin(kTol));
  CHECK(adv[2] == Approx(3.0).margin(kTol));
  CHECK(adv[0] == Approx(2.5).margin(kTol));
  // env 1: A_2 = 1.5, A_1 = 1 + 0.5*1.5 = 1.75, A_0 = 1 + 0.5*1.75 = 1.875.
  CHECK(adv[5] == Approx(1.5).margin(kTol));
  CHECK(adv[3] == Approx(1.75).margin(kTol));
  CHECK(adv[1] == Approx(1.875).margin(kTol));
}

TEST_CASE("advantage normalisation: mean 0, std 1 over activated-AV decisions only", "[unit][ppo]") {
  std::vector<double> adv = {1, 2, 100, 3, -7};
  const std::vector<int> num_avs = {1, 2, 0, 1, 0};
  normalize_advantages(adv, num_avs);
  // Over {1, 2, 3}: mean 2, std sqrt(2/3).
  const double sd = std::sqrt(2.0 / 3.0);
  CHECK(adv[0] == Approx(-1.0 / sd).margin(kNormTol));
  CHECK(adv[1] == Approx(0.0).margin(kNormTol));
  CHECK(adv[3] == Approx(1.0 / sd).margin(kNormTol));
  CHECK(adv[2] == 100.0);  // no AV: untouched
  CHECK(adv[4] == -7.0);
  std::vector<double> none = {5, 6};
  normalize_advantages(none, {0, 0});
  CHECK(none == std::vector<double>{5, 6});
}

TEST_CASE("explained variance on hand values", "[unit][ppo]") {
  const std::vector<double> ret{1, 2, 3};
  CHECK(explained_variance(ret, {1, 2, 3}) == Approx(1.0));  // every return predicted
  CHECK(explained_variance(ret, {2, 2, 2}) == Approx(0.0));  // the mean: nothing explained
  // Errors {0, 0, 1}: their variance 2/9 * 3 = 2/3 against the returns' 2.
  CHECK(explained_variance(ret, {1, 2, 2}) == Approx(2.0 / 3.0));
  CHECK(explained_variance(ret, {3, 2, 1}) == Approx(1.0 - 8.0 / 2.0));  // worse than the mean: negative
  CHECK(explained_variance({5, 5}, {1, 9}) == 0.0);                      // returns that do not vary
  CHECK(explained_variance({}, {}) == 0.0);
}
