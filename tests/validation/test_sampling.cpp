// The sampling bound of the agreement report: the paired episode bootstrap against hand-computed
// standard errors, and what it lets pass (a few vehicles' noise) and what not (a systematic gap).
#include <catch2/catch.hpp>
#include <cmath>

#include "sim/common/rng.hpp"
#include "sim/metrics/metrics.hpp"
#include "validation/sampling.hpp"

using namespace fastsim::validation;

namespace {
// The bootstrap's own error of a standard error is about 1 / sqrt(2 B) = 3 % at B = 500; 10 % leaves
// room for an unlucky stream without letting a wrong formula (a factor sqrt(2) or more) pass.
constexpr double kBootstrapSeTolRel = 0.10;

std::vector<double> mean_of(std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return {s / v.size()};
}
}  // namespace

TEST_CASE("paired bootstrap: identical sides have no sampling error", "[unit][validation]") {
  const PerEpisode a{{1, 5, 9}, {200, 210}, {40}, {7, 7, 8, 600}};
  const std::vector<double> se = paired_bootstrap_se(a, a, mean_of);
  REQUIRE(se.size() == 1);
  CHECK(se[0] == 0.0);
}

TEST_CASE("paired bootstrap: the standard error of a mean over two episodes, by hand", "[unit][validation]") {
  // fastsim's episodes give 0 and 2, SUMO's 0 and 0: the resampled difference is the mean of two draws
  // from {0, 2}, i.e. 0, 1 or 2 with probabilities 1/4, 1/2, 1/4: standard deviation sqrt(1/2).
  const PerEpisode f{{0.0}, {2.0}}, s{{0.0}, {0.0}};
  const std::vector<double> se = paired_bootstrap_se(f, s, mean_of, 4000);
  REQUIRE(se.size() == 1);
  CHECK(se[0] == Approx(std::sqrt(0.5)).epsilon(kBootstrapSeTolRel));
  // The pairing: a shift shared by an episode in both simulators is no sampling error of the difference.
  const PerEpisode f2{{0.0}, {100.0}}, s2{{-1.0}, {99.0}};
  CHECK(paired_bootstrap_se(f2, s2, mean_of)[0] == Approx(0.0).margin(1e-9));
}

TEST_CASE("paired bootstrap: one episode, or a side without values, gives no bound", "[unit][validation]") {
  CHECK(paired_bootstrap_se({{1.0, 2.0}}, {{3.0}}, mean_of).empty());
  CHECK(paired_bootstrap_se({{1.0}, {2.0}}, {{}, {}}, mean_of).empty());
}

TEST_CASE("paired bootstrap: a few vehicles' median moves by far more than a crowd's", "[unit][validation]") {
  // 20 episodes; per episode a congestion level L_e (shared by both simulators), a route's travel times
  // L_e + noise. Few vehicles per episode: the median's SE is a large share of it; many: a small one.
  fastsim::Rng rng(5);
  auto draw = [&](int per_episode) {
    PerEpisode f(20), s(20);
    for (int e = 0; e < 20; ++e) {
      const double level = 200 + 600 * rng.uniform();
      for (int k = 0; k < per_episode; ++k) {
        f[e].push_back(level + 200 * rng.normal());
        s[e].push_back(level + 200 * rng.normal());
      }
    }
    return std::pair{f, s};
  };
  auto median = [](std::vector<double>& v) { return std::vector<double>{fastsim::quartiles(v).median}; };
  const auto [ff, fs] = draw(3);
  const auto [cf, cs] = draw(100);
  const double few = paired_bootstrap_se(ff, fs, median)[0], crowd = paired_bootstrap_se(cf, cs, median)[0];
  CAPTURE(few, crowd);
  CHECK(few > 4 * crowd);
  CHECK(crowd < 0.15 * 500 / 2);  // a crowd's median stays held to the 15 % of the report
}
