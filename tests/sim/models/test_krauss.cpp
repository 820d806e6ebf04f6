// Krauss (SUMO's default model) against values worked out by hand from SUMO 1.15's formulas, dawdling
// bounds over many draws, and the simulator invariants with Krauss on every map.
#include <catch2/catch.hpp>
#include <cmath>

#include "sim/traffic/episode.hpp"
#include "sim/models/braking.hpp"
#include "sim/models/krauss.hpp"
#include "sim/step/phases.hpp"
#include "sim/common/rng.hpp"
#include "sim/step/step.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;

namespace {
constexpr double kHand = 1e-3;  // hand arithmetic to four digits
}  // namespace

TEST_CASE("Krauss safe speeds by hand (sigma 0)", "[unit][krauss]") {
  KraussParams p;  // a 2.6, b 4.5, emergency 9, tau 1
  // Standing obstacle 10 m ahead, dt = t = 1: vstop = 7.25 (SUMO's worked example).
  CHECK(krauss_stop_speed(p, 8.0, 10.0 + 0.001, 30.0, 1.0) == Approx(7.25).margin(kHand));
  // The stop speed is also bounded by v + a dt: from 2 m/s at most 4.6 m/s.
  CHECK(krauss_stop_speed(p, 2.0, 10.0 + 0.001, 30.0, 1.0) == Approx(4.6).margin(kHand));
  // Following at equal speeds 10 m/s, net gap 10 m: the leader's braking distance with b = 4.5,
  // n = floor(10 / 4.5) = 2, brakeGap = 2*10 - 4.5*3 = 6.5; vstop(16.5 + eps, 4.5, tau 1) by the formula:
  // n = floor(0.5 - (1 - 0.5 sqrt(1 + 4 (2*16.5/4.5 - 1 + 1))) ) = floor(0.5 - (1 - 0.5*5.5227)) = 2,
  // h = 0.5*2*1*4.5 + 2*4.5*1 = 13.5, v = 9 + (16.5 - 13.5) / 3 = 10.0.
  CHECK(krauss_safe_follow_speed(p, 10.0, 10.0, 4.5, 10.0 + 0.001, 1.0) == Approx(10.0).margin(kHand));
  CHECK(krauss_follow_speed(p, 10.0, 10.0, 4.5, 10.0 + 0.001, 30.0, 1.0) == Approx(10.0).margin(kHand));
  // A lane end 4 m ahead at 12 m/s: vstop(4, 4.5, 1) = n = 0: (4 - 0) / 1 = 4, a hard stop request;
  // follow speed towards a standing leader with net gap 4 m is the same bound.
  CHECK(krauss_stop_speed(p, 12.0, 4.0 + 0.001, 30.0, 1.0) == Approx(4.0).margin(kHand));
  // The emergency correction: v 20, standing leader 5 m ahead. Raw vstop(5): n = floor(0.5 - (1 - 0.5
  // sqrt(1 + 4 * 2.2222))) = 1, h = 4.5, v = 4.5 + 0.5 / 2 = 4.75 (decel 15.25 > b); needed =
  // 400 / 10 = 40 -> clamp(1.2 * 40, 4.5, 15.25) = 15.25 -> vsafe stays 4.75.
  CHECK(krauss_safe_follow_speed(p, 20.0, 0.0, 4.5, 5.0 + 0.001, 1.0) == Approx(4.75).margin(kHand));
  // With more room the correction softens the braking: v 20, leader at 10 m/s 30 m ahead (b_lead 4.5).
  const double soft = krauss_safe_follow_speed(p, 20.0, 10.0, 4.5, 30.0, 1.0);
  CHECK(soft >= 20.0 - 4.5 - 1e-9);
  // Secure gap at equal speeds is about v * tau.
  CHECK(krauss_secure_gap(p, 10.0, 10.0, 4.5, 1.0) == Approx(10.0).margin(kHand));
}

TEST_CASE("Krauss towards a slower lane: SUMO's Euler freeSpeed by hand", "[unit][krauss]") {
  constexpr double kHand3 = 0.005;  // the hand values are rounded to 3 decimals
  // four_way, a right turner 21.6 m before its 6.33 m/s junction lane: y = ((sqrt(17.16^2 + 8 * 4.5 *
  // 21.6) - 4.5) / 2 - 6.33) / 4.5 = 1.731, one whole braking step: exact gap 4.5 + 6.33 + 6.33 = 17.16,
  // (21.6 - 17.16) / 2 + 4.5 + 6.33 = 13.05 (SUMO's speed there: 13.05; sqrt(6.33^2 + 2 * 4.5 * 21.6) =
  // 15.3 would not brake yet).
  CHECK(free_speed_towards_limit_euler(6.33, 4.5, 21.6, 1.0) == Approx(13.05).margin(kHand3));
  // Closer than one step at the limit: the limit itself.
  CHECK(free_speed_towards_limit_euler(6.33, 4.5, 5.0, 1.0) == 6.33);
  // Exactly y = 2 whole steps (seen = 3 b + 2 v + v): the limit plus two steps of braking.
  CHECK(free_speed_towards_limit_euler(5.0, 4.0, 3 * 4.0 + 3 * 5.0, 1.0) == Approx(5.0 + 2 * 4.0));
}

TEST_CASE("Krauss dawdling only slows, never below v - decel dt or 0", "[property][krauss]") {
  KraussParams p;
  Rng rng(17);
  for (int k = 0; k < 100000; ++k) {
    const double v = 30.0 * rng.uniform();
    // The phase hands dawdling a safe speed within [v - emergencyDecel dt, v + a dt].
    const double lo = std::max(0.0, v - p.emergency_decel_mps2), hi = v + p.accel_mps2;
    const double v_pos = lo + (hi - lo) * rng.uniform();
    const double r = rng.uniform();
    const double out = krauss_dawdle(p, v, v_pos, r, 1.0);
    REQUIRE(out <= std::max(v_pos, 0.0) + 1e-12);
    REQUIRE(out >= 0.0);
    REQUIRE(out >= std::min(std::max(0.0, v - p.decel_mps2), v_pos) - 1e-12);
  }
  // sigma = 0: no dawdling at all.
  KraussParams exact = p;
  exact.sigma = 0.0;
  CHECK(krauss_dawdle(exact, 10.0, 11.0, 0.9, 1.0) == 11.0);
}

TEST_CASE("invariants and determinism with Krauss on every map", "[property][krauss][invariants]") {
  const int kKraussSeeds = test::property_seeds(20);
  for (const char* map : {"lane_drop", "on_ramp", "three_way", "four_way"}) {
    SimConfig cfg;
    cfg.car_follow = CarFollowModel::Krauss;
    const test::LoadedMap& m = test::loaded_map(map);
    World w(m.map.net, m.map.scenario, m.routes, cfg);
    for (int seed = 1; seed <= kKraussSeeds; ++seed) {
      EpisodeSpec spec;
      spec.demand.demand_vph = m.map.scenario.demand_levels_vph.back();
      spec.demand.av_share = 0.2;
      spec.seed = seed;
      start_episode(w, spec);
      while (w.time_s < spec.demand.duration_s - 1e-9) {
        step(w);
        check_conservation(w);
        REQUIRE(count_overlaps(w) == 0);
        for (int i = 0; i < w.capacity; ++i)
          if (w.alive[i]) REQUIRE(w.speed_mps[i] >= 0.0);
      }
      INFO(map << " seed " << seed);
      REQUIRE(w.stats.collisions == 0);
      REQUIRE(w.stats.dead_end_overruns == 0);
      REQUIRE(w.stats.left > 0);
    }
    // Dawdling draws come from the world's own stream: the same seed gives the same run.
    World a(m.map.net, m.map.scenario, m.routes, cfg), b(m.map.net, m.map.scenario, m.routes, cfg);
    EpisodeSpec spec;
    spec.demand.demand_vph = m.map.scenario.demand_levels_vph.back();
    spec.seed = 3;
    run_episode(a, spec);
    run_episode(b, spec);
    CHECK(test::state_hash(a) == test::state_hash(b));
  }
}

TEST_CASE("Krauss safe speed with the gap already negative: SUMO's emergency branch", "[unit][krauss]") {
  KraussParams p;
  // Leader's back 7.5 m inside our minGap: brake at the emergency deceleration (9), 15.6 -> 6.6, not the
  // braking-distance bound of a gap of 0 (which lets the leader's 47.5 m braking distance count).
  CHECK(krauss_safe_follow_speed(p, 15.6, 15.6, 4.5, -7.5, 1.0) == Approx(6.6));
  CHECK(krauss_safe_follow_speed(p, 5.0, 15.6, 4.5, -0.1, 1.0) == 0.0);  // never below 0
  // calculateEmergencyDeceleration: b1 = v^2 / 2 (g + vL^2 / 2 bL) when at most bL, else
  // b2 = (v^2 - vL^2) / 2 g: v 18.25, vL 9.5, g 9.5: b1 = 8.53 > 4.5, b2 = 12.78.
  CHECK(krauss_emergency_decel(p, 18.25, 9.5, 4.5, 9.5) == Approx(0.5 * (18.25 * 18.25 - 9.5 * 9.5) / 9.5));
  CHECK(krauss_emergency_decel(p, 10.0, 10.0, 4.5, 20.0) == Approx(0.5 * 100.0 / (20.0 + 50.0 / 4.5)));
  CHECK(krauss_emergency_decel(p, 10.0, 10.0, 4.5, 0.0) == p.emergency_decel_mps2);
}
