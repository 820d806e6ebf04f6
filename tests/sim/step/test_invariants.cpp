// Invariants over many seeds at the highest input of each map, and determinism (same seed -> the
// same run; 1 thread -> the same as 2 threads).
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "sim/traffic/episode.hpp"
#include "sim/step/phases.hpp"
#include "sim/step/step.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;

namespace {

const int kSeeds = test::property_seeds(50);
constexpr double kSpeedTol = 1e-9;  // speeds are compared with the limit they were computed from
constexpr double kGapTol = 1e-9;    // the plan keeps exactly minGap / 2 behind an emergency stop, up to rounding

EpisodeSpec highest_input(const World& w, uint64_t seed, double av_share = 0.2) {
  EpisodeSpec spec;
  spec.demand.demand_vph = *std::max_element(w.sc.demand_levels_vph.begin(), w.sc.demand_levels_vph.end());
  spec.demand.duration_s = 1200.0;
  spec.demand.av_share = av_share;
  spec.seed = seed;
  return spec;
}

}  // namespace

TEST_CASE("invariants hold over many seeds on every map at the highest input", "[property][invariants]") {
  for (const char* map : {"lane_drop", "on_ramp", "three_way", "four_way"}) {
    auto w = test::empty_world(map);
    double worst_gap_after_first = 1e9;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const EpisodeSpec spec = highest_input(*w, seed);
      start_episode(*w, spec);
      while (w->time_s < spec.demand.duration_s - 1e-9) {
        step(*w);
        check_conservation(*w);  // scheduled = waiting + present + left, every step
        REQUIRE(count_overlaps(*w) == 0);
        for (int i = 0; i < w->capacity; ++i) {
          if (!w->alive[i]) continue;
          REQUIRE(w->speed_mps[i] >= 0.0);
          REQUIRE(w->speed_mps[i] <= w->net.lanes[w->lane[i]].speed_mps * w->speed_factor[i] + kSpeedTol);
        }
        if (w->step_index > 1) worst_gap_after_first = std::min(worst_gap_after_first, test::min_lane_gap(*w));
      }
      INFO(map << " seed " << seed);
      REQUIRE(w->stats.collisions == 0);
      REQUIRE(w->stats.dead_end_overruns == 0);
      REQUIRE(w->stats.left > 0);
    }
    INFO(map);
    CHECK(worst_gap_after_first >= 2.5 / 2.0 - kGapTol);  // >= minGap / 2 after the first step (SPEC §2)
  }
}

TEST_CASE("the same seed gives a bit-identical run", "[property][determinism]") {
  for (const char* map : {"lane_drop", "on_ramp", "three_way", "four_way"}) {
    auto a = test::empty_world(map), b = test::empty_world(map);
    run_episode(*a, highest_input(*a, 7));
    run_episode(*b, highest_input(*b, 7));
    CHECK(test::state_hash(*a) == test::state_hash(*b));
    auto c = test::empty_world(map);
    run_episode(*c, highest_input(*c, 8));
    CHECK(test::state_hash(*a) != test::state_hash(*c));
  }
}

TEST_CASE("environments stepped with 1 and 2 threads give identical runs", "[property][determinism]") {
  constexpr int kEnvs = 8;
  const char* const kMaps[] = {"lane_drop", "on_ramp", "three_way", "four_way"};
  auto run_all = [&](int threads) {
    std::vector<std::unique_ptr<World>> worlds;
    for (int e = 0; e < kEnvs; ++e) worlds.push_back(test::empty_world(kMaps[e % 4]));
    omp_set_num_threads(threads);
#pragma omp parallel for schedule(dynamic)
    for (int e = 0; e < kEnvs; ++e) run_episode(*worlds[e], highest_input(*worlds[e], 100 + e));
    std::vector<uint64_t> hashes;
    for (auto& w : worlds) hashes.push_back(test::state_hash(*w));
    return hashes;
  };
  const std::vector<uint64_t> one = run_all(1), two = run_all(2);
  CHECK(one == two);
}
