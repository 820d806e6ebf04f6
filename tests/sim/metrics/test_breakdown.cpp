// The breakdown detector: the run-length rule on hand-made speed series, and the approach zones (the free
// function any simulator reads them by, and the detector on it) read from a hand-built lane drop world.
#include <catch2/catch.hpp>

#include "sim/common/error.hpp"
#include "sim/metrics/breakdown.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;

TEST_CASE("breakdown rule: a slow run that lasts min_duration starts the breakdown", "[unit][breakdown]") {
  BreakdownParams p;
  p.speed_mps = 8.0;
  p.min_duration_s = 5.0;
  BreakdownRule r(p);
  // Steps ending at t = 1..: slow 3 s (a zipper's brief braking), fast, empty zone, then slow from
  // the step that starts at t = 6.
  const double speed[] = {5, 5, 5, 20, 3, 3, 3, 3, 3, 3, 3, 3};
  const int vehicles[] = {4, 4, 4, 4, 0, 2, 2, 2, 2, 2, 2, 2};
  for (int k = 0; k < 12; ++k) {
    r.observe(speed[k], vehicles[k], k + 1.0, 1.0);
    // The run from t = 5 (the step ending at 6) reaches 5 s at the step ending at t = 10.
    CHECK(r.broke_down() == (k + 1 >= 10));
  }
  CHECK(r.onset_s() == Approx(5.0));
  r.observe(20.0, 3, 13.0, 1.0);  // the first breakdown stays the one reported
  CHECK(r.onset_s() == Approx(5.0));
  r.reset();
  CHECK_FALSE(r.broke_down());
  CHECK(r.onset_s() == -1.0);
}

TEST_CASE("breakdown rule: exactly the threshold is flowing", "[unit][breakdown]") {
  BreakdownParams p;
  p.speed_mps = 8.0;
  p.min_duration_s = 2.0;
  BreakdownRule r(p);
  for (int k = 0; k < 5; ++k) r.observe(8.0, 1, k + 1.0, 1.0);
  CHECK_FALSE(r.broke_down());
}

TEST_CASE("breakdown detector: reads the vehicles in each bottleneck's approach zone", "[unit][breakdown]") {
  auto w = test::empty_world("lane_drop");
  BreakdownParams p;
  p.zone_m = 100.0;  // below 8 m/s for 30 s
  BreakdownDetector d(w->net, w->sc, p);
  REQUIRE(d.bottlenecks() == 2);
  const int route = test::route_index(*w, "through");
  // Node 5's approach (edge 4, 280 m: the zone is 180-280 m): two crawling vehicles in it, and a fast
  // one upstream of it that must not lift the mean. Node 4's approach (edge 3) flows.
  w->spawn_vehicle(route, VehicleKind::Human, test::lane_index(*w, "4_0"), 250.0, 2.0);
  w->spawn_vehicle(route, VehicleKind::Human, test::lane_index(*w, "4_1"), 200.0, 4.0);
  w->spawn_vehicle(route, VehicleKind::Human, test::lane_index(*w, "4_0"), 100.0, 23.0);
  w->spawn_vehicle(route, VehicleKind::Human, test::lane_index(*w, "3_2"), 120.0, 20.0);
  for (int k = 1; k <= 40; ++k) {
    w->time_s = k;  // the state held still: the rule sees the same zone for 40 s
    d.observe(*w, 1.0);
  }
  CHECK(d.rule(1).broke_down());
  CHECK(d.rule(1).onset_s() == Approx(0.0));
  CHECK_FALSE(d.rule(0).broke_down());
  CHECK(d.first_bottleneck() == 1);
  CHECK(d.first_onset_s() == Approx(0.0));
  d.reset();
  CHECK(d.first_bottleneck() == -1);
}

TEST_CASE("breakdown zones: the lane drop's approach zones, computed once for any simulator", "[unit][breakdown]") {
  auto w = test::empty_world("lane_drop");
  const BreakdownParams p;  // the last 200 m
  const auto zones = breakdown_zones(w->net, w->sc, p);
  REQUIRE(zones.size() == 2);
  auto ids = [&](const std::vector<BreakdownZone>& zone) {
    std::vector<std::string> out;
    for (const BreakdownZone& z : zone) out.push_back(w->net.lanes[z.lane].id);
    return out;
  };
  // Node 4's queue edge 3 is 140 m, shorter than the zone: all of every lane. Node 5's edge 4 is 280 m:
  // its last 200 m, from 80 m.
  CHECK(ids(zones[0]) == std::vector<std::string>{"3_0", "3_1", "3_2", "3_3"});
  for (const BreakdownZone& z : zones[0]) CHECK(z.from_m == 0.0);
  CHECK(ids(zones[1]) == std::vector<std::string>{"4_0", "4_1"});
  for (const BreakdownZone& z : zones[1]) CHECK(z.from_m == 80.0);
  // The detector reads exactly these zones.
  const BreakdownDetector d(w->net, w->sc, p);
  REQUIRE(d.zones().size() == zones.size());
  for (size_t b = 0; b < zones.size(); ++b) {
    REQUIRE(d.zones()[b].size() == zones[b].size());
    for (size_t k = 0; k < zones[b].size(); ++k) {
      CHECK(d.zones()[b][k].lane == zones[b][k].lane);
      CHECK(d.zones()[b][k].from_m == zones[b][k].from_m);
    }
  }
  Scenario none = w->sc;
  none.bottlenecks.clear();
  CHECK_THROWS_WITH(breakdown_zones(w->net, none, p), Catch::Contains("lists no bottlenecks"));
  Scenario no_queue = w->sc;
  no_queue.bottlenecks[1].queue_edges.clear();
  CHECK_THROWS_WITH(BreakdownDetector(w->net, no_queue, p), Catch::Contains("has no queue edge"));
}

TEST_CASE("breakdown detector: the same as rules fed the zones' mean speeds by hand", "[unit][breakdown]") {
  auto w = test::empty_world("lane_drop");
  BreakdownParams p;  // 200 m, below 8 m/s for 30 s
  BreakdownDetector d(w->net, w->sc, p);
  const int route = test::route_index(*w, "through");
  // Edge 4: a crawler at 90 m is in the 200 m zone (a 100 m zone would start at 180 m), a fast vehicle at
  // 70 m is not. Edge 3: one vehicle at 10 m, in its zone (all of the edge), at 6 m/s for 20 s only.
  w->spawn_vehicle(route, VehicleKind::Human, test::lane_index(*w, "4_0"), 90.0, 3.0);
  w->spawn_vehicle(route, VehicleKind::Human, test::lane_index(*w, "4_1"), 70.0, 23.0);
  const int slow3 = w->spawn_vehicle(route, VehicleKind::Human, test::lane_index(*w, "3_1"), 10.0, 6.0);
  std::vector<BreakdownRule> by_hand(2, BreakdownRule(p));
  for (int k = 1; k <= 60; ++k) {
    w->time_s = k;
    if (k == 21) w->speed_mps[slow3] = 20.0;  // flows again before its run lasts
    d.observe(*w, 1.0);
    by_hand[0].observe(w->speed_mps[slow3], 1, k, 1.0);
    by_hand[1].observe(3.0, 1, k, 1.0);  // the fast vehicle at 70 m is outside the zone
  }
  for (int b = 0; b < 2; ++b) {
    CHECK(d.rule(b).broke_down() == by_hand[b].broke_down());
    CHECK(d.rule(b).onset_s() == by_hand[b].onset_s());
  }
  CHECK(d.rule(1).onset_s() == Approx(0.0));
  CHECK_FALSE(d.rule(0).broke_down());
  CHECK(d.first_bottleneck() == first_breakdown(by_hand));
  CHECK(d.first_bottleneck() == 1);
}

TEST_CASE("first breakdown: the earliest onset, the lower index on a tie", "[unit][breakdown]") {
  BreakdownParams p;
  p.min_duration_s = 2.0;
  std::vector<BreakdownRule> rules(3, BreakdownRule(p));
  CHECK(first_breakdown(rules) == -1);
  for (int k = 1; k <= 5; ++k) {
    rules[1].observe(1.0, 1, k, 1.0);               // slow from 0 s
    if (k >= 3) rules[0].observe(1.0, 1, k, 1.0);   // slow from 2 s
    rules[2].observe(1.0, 1, k, 1.0);               // slow from 0 s, as rule 1
  }
  CHECK(rules[0].onset_s() == Approx(2.0));
  CHECK(first_breakdown(rules) == 1);
}
