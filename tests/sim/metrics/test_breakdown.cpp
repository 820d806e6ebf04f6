// The breakdown detector: the run-length rule on hand-made speed series, and the approach zones read
// from a hand-built lane drop world.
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
