// Zipper merging on the lane_drop map (node 5: edge 4's two lanes into edge 5): two standing queues
// discharge into one lane taking turns. IDM with speed factor 1, so that SUMO's run of the same scene
// is deterministic and comparable.
#include <algorithm>
#include <cmath>
#include <catch2/catch.hpp>
#include <map>
#include <set>
#include <vector>

#include "sim/step/step.hpp"
#include "sim/junctions/zipper.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using test::lane_index;

namespace {

// Spawns two queues on edge 4 (side by side, or staggered by `offset_m`) and returns the origin lane
// of each vehicle in the order they enter edge 5.
std::vector<int> merge_order(double offset_m, int per_lane) {
  auto w = test::empty_world("lane_drop", test::idm_config());
  const int route = test::route_index(*w, "through");
  const int l0 = lane_index(*w, "4_0"), l1 = lane_index(*w, "4_1"), out = lane_index(*w, "5_0");
  std::map<int, int> origin;
  for (int k = 0; k < per_lane; ++k) {
    origin[w->spawn_vehicle(route, VehicleKind::Human, l0, 275.0 - 8.0 * k, 0.0)] = 0;
    origin[w->spawn_vehicle(route, VehicleKind::Human, l1, 275.0 - offset_m - 8.0 * k, 0.0)] = 1;
  }
  std::vector<int> order;
  std::set<int> seen;
  for (int t = 0; t < 200 && static_cast<int>(order.size()) < 2 * per_lane; ++t) {
    step(*w);
    REQUIRE(w->stats.collisions == 0);
    std::vector<int> entered;
    for (int i : w->lane_vehicles[out])
      if (!seen.count(i)) entered.push_back(i);
    std::sort(entered.begin(), entered.end(), [&](int a, int b) { return w->pos_m[a] > w->pos_m[b]; });
    for (int i : entered) {
      seen.insert(i);
      order.push_back(origin.at(i));
    }
  }
  return order;
}

int longest_run(const std::vector<int>& order) {
  int best = 0, run = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    run = (k > 0 && order[k] == order[k - 1]) ? run + 1 : 1;
    best = std::max(best, run);
  }
  return best;
}

}  // namespace

TEST_CASE("zipper: vehicles from the two merging lanes alternate", "[scenario][zipper]") {
  for (double offset : {0.0, 3.0, -3.0}) {
    const std::vector<int> order = merge_order(offset, 6);
    REQUIRE(order.size() == 12);
    INFO("offset " << offset);
    CHECK(longest_run(order) == 1);
    CHECK(std::count(order.begin(), order.end(), 0) == 6);
  }
}

TEST_CASE("minimal arrival time: SUMO's getMinimalArrivalTime by hand", "[unit][zipper]") {
  // Accelerating from 2 m/s to 10 m/s at 2.6: 3.077 s over 18.46 m, then 10 m/s for the rest.
  CHECK(minimal_arrival_time_s(50.0, 2.0, 10.0, 2.6, 4.5) == Approx(8.0 / 2.6 + (50.0 - 8.0 / 2.6 * 6.0) / 10.0));
  // Not reaching the arrival speed: x with x (2 v + a x) / 2 = d  ->  x = (-v + sqrt(v^2 + 2 a d)) / a.
  CHECK(minimal_arrival_time_s(5.0, 2.0, 10.0, 2.6, 4.5) == Approx((-2.0 + std::sqrt(4.0 + 26.0)) / 2.6));
  // A queued vehicle announces its current pace; standing still counts as 0.1 m/s (SUMO's halting speed).
  CHECK(minimal_arrival_time_s(15.0, 0.3, 0.3, 2.6, 4.5) == Approx(50.0));
  CHECK(minimal_arrival_time_s(15.0, 0.0, 0.0, 2.6, 4.5) == Approx(150.0));
  CHECK(minimal_arrival_time_s(0.0, 5.0, 5.0, 2.6, 4.5) == 0.0);
}

TEST_CASE("zipper: two standing queues discharge at SUMO's rate", "[scenario][zipper]") {
  // The queue-discharge scene (two queues of 20, side by side 8 m apart on edge 4): SUMO 1.15 empties
  // it at 1768 veh/h over exits 6..34 (examples/queue-discharge --rou-out, then sumo -n ... -r ...
  // --tripinfo-output), a single-lane queue at 2057 veh/h. Before queued vehicles announced their
  // arrival at their current pace (as SUMO does), our zipper serialised both queues into one virtual
  // queue and discharged ~15 % slower.
  constexpr double kSumoDischargeVph = 1768.0;
  constexpr double kDischargeTolRel = 0.03;  // a vehicle-second of rounding over 28 headways
  auto w = test::empty_world("lane_drop", test::idm_config());
  const int route = test::route_index(*w, "through");
  for (int k = 0; k < 20; ++k) {
    w->spawn_vehicle(route, VehicleKind::Human, lane_index(*w, "4_0"), 275.0 - 8.0 * k, 0.0);
    w->spawn_vehicle(route, VehicleKind::Human, lane_index(*w, "4_1"), 275.0 - 8.0 * k, 0.0);
  }
  run_until(*w, 200.0);
  std::vector<double> exits = w->trips.exit_s;
  std::sort(exits.begin(), exits.end());
  REQUIRE(exits.front() >= 0.0);
  CHECK(w->stats.collisions == 0);
  CHECK(3600.0 * 28 / (exits[34] - exits[6]) == Approx(kSumoDischargeVph).epsilon(kDischargeTolRel));
}

TEST_CASE("zipper under Krauss: a platoon of four released side by side merges twice as in SUMO",
          "[scenario][zipper][krauss]") {
  // Four vehicles standing side by side 10 m before the end of edge 2 start together (as a green of the
  // lane drop's meter releases them), Krauss with sigma 0 (deterministic). Expected: SUMO 1.15's FCD of
  // the same scene (sumo --step-length 1, vehicles departPos 300 departSpeed 0 on lanes 0-3, route
  // 2 3 4 5). At node 4 the left vehicle of each pair falls in behind the right one (braking into a
  // negative gap: the emergency branch of maximumSafeFollowSpeed); at node 5 the two pairs zip again.
  constexpr double kFcdRounding = 0.011;  // SUMO writes FCD to 2 decimals
  auto w = test::empty_world("lane_drop");
  for (auto& c : w->cf) c.krauss.sigma = 0.0;
  const int route = test::route_index(*w, "through");
  std::vector<int> v;
  for (int l = 0; l < 4; ++l) v.push_back(w->spawn_vehicle(route, VehicleKind::Human, lane_index(*w, "2_" + std::to_string(l)), 300.0, 0.0));
  struct Fcd {
    int t, vehicle;
    const char* lane;
    double pos, speed;
  };
  const std::vector<Fcd> sumo = {
      {7, 1, "3_1", 54.38, 9.88},    {7, 0, "3_0", 62.70, 18.20},   {8, 3, "3_3", 66.86, 12.48},
      {12, 1, ":4_0_1", 2.78, 22.88}, {22, 2, "4_1", 218.51, 16.08}, {23, 1, "4_0", 210.97, 18.25},
      {23, 2, "4_1", 228.02, 9.50},  {24, 1, "4_0", 222.02, 11.05}, {24, 3, "4_1", 218.27, 9.48},
      {25, 3, "4_1", 222.06, 3.79},  {26, 1, "4_0", 247.82, 14.20}, {27, 2, ":5_0_1", 12.03, 19.90},
      {28, 1, ":5_0_0", 4.03, 19.40}, {30, 3, ":5_0_1", 0.01, 16.79}, {30, 1, "5_0", 9.00, 23.00}};
  int t = 0;
  for (const Fcd& f : sumo) {
    while (t < f.t) {
      step(*w);
      ++t;
    }
    const int i = v[f.vehicle];
    INFO("t = " << f.t << " s, vehicle " << f.vehicle);
    CHECK(w->net.lanes[w->lane[i]].id == f.lane);
    CHECK(w->pos_m[i] == Approx(f.pos).margin(kFcdRounding));
    CHECK(w->speed_mps[i] == Approx(f.speed).margin(kFcdRounding));
  }
  CHECK(w->stats.collisions == 0);
}
