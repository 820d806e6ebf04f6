// Priority intersections scene by scene against SUMO 1.15's trajectories of the same scenes (Krauss,
// sigma 0), and the junction geometry and foe-braking formulas on hand values.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <string>

#include "sim/junctions/approach.hpp"
#include "sim/junctions/crossing_leaders.hpp"
#include "sim/traffic/episode.hpp"
#include "sim/net/junction_conflicts.hpp"
#include "sim/metrics/metrics.hpp"
#include "sim/step/phases.hpp"
#include "sim/junctions/priority.hpp"
#include "sim/step/step.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using test::lane_index;
using test::route_index;

namespace {

// A scripted scene against SUMO 1.15's FCD of the same scene (sumo --step-length 1, each vehicle
// departing at the given time, lane, position and speed, Krauss with sigma 0, speedDev 0).
struct SceneDepart {
  const char* route;
  const char* lane;
  double pos, speed;
  int t;
};
struct SceneFcd {
  int t, vehicle;
  const char* lane;
  double pos, speed;
};
void check_scene_against_sumo(World& w, const std::vector<SceneDepart>& departs, const std::vector<SceneFcd>& sumo) {
  constexpr double kFcdRounding = 0.011;  // SUMO writes FCD to 2 decimals
  for (auto& c : w.cf) c.krauss.sigma = 0.0;
  std::vector<int> slot(departs.size(), -1);
  int t = 0;
  for (const SceneFcd& f : sumo) {
    while (true) {
      for (size_t k = 0; k < departs.size(); ++k)
        if (departs[k].t == t && slot[k] < 0)
          slot[k] = w.spawn_vehicle(test::route_index(w, departs[k].route), VehicleKind::Human,
                                    lane_index(w, departs[k].lane), departs[k].pos, departs[k].speed);
      if (t == f.t) break;
      step(w);
      ++t;
    }
    const int i = slot[f.vehicle];
    INFO("t = " << f.t << " s, vehicle " << f.vehicle);
    CHECK(w.net.lanes[w.lane[i]].id == f.lane);
    CHECK(w.pos_m[i] == Approx(f.pos).margin(kFcdRounding));
    CHECK(w.speed_mps[i] == Approx(f.speed).margin(kFcdRounding));
  }
  CHECK(w.stats.collisions == 0);
}

}  // namespace

TEST_CASE("three_way under Krauss: a minor road's two turns and the main road's streams as in SUMO",
          "[scenario][priority][krauss]") {
  // The left-turner m0 starts 7.8 m before the minor road's end: while farther than the 4.5 m
  // visibility it stays ready to stop (SUMO's vLinkWait: 4.8 m/s at t = 2, not the free 5.2), then goes.
  // Main-road vehicle a0 meets b0 (E_W), which entered CW through its own junction lane and hangs over
  // that one, not over the left turn's: a0 passes at 13.89 m/s (it stopped for a phantom occupation before).
  auto w = test::empty_world("three_way");
  enum { m0, a0, a1, a2, b0, b1, m1 };
  check_scene_against_sumo(*w,
                           {{"S_W", "SC_0", 235, 0, 0}, {"W_E", "WC_0", 100, 13.89, 0}, {"W_E", "WC_0", 60, 13.89, 0},
                            {"W_E", "WC_0", 5, 13.89, 2}, {"E_W", "EC_0", 120, 13.89, 0}, {"E_W", "EC_0", 50, 13.89, 0},
                            {"S_E", "SC_0", 200, 0, 0}},
                           {{2, m0, "SC_0", 242.40, 4.80}, {3, m0, ":C_3_0", 7.00, 7.40}, {4, m0, "CW_0", 0.81, 8.00},
                            {4, m1, "SC_0", 226.00, 10.40}, {9, b0, ":C_0_0", 2.21, 13.89}, {9, m1, "CE_0", 11.93, 9.11},
                            {11, a0, ":C_5_0", 9.99, 13.89}, {11, b0, "CW_0", 15.59, 13.89}, {12, a0, "CE_0", 9.48, 13.89},
                            {12, a1, "WC_0", 226.68, 13.89}, {13, a1, "WC_0", 240.57, 13.89}, {13, a2, "WC_0", 157.79, 13.89}});
}

TEST_CASE("an impatient minor vehicle does not lead a main-road vehicle that would have to brake hard, as in SUMO",
          "[scenario][priority][krauss]") {
  // m stands at the minor stop line (S_E, merging into CE) while a passes; b follows 75 m behind a.
  // When a has passed, b is 63 m away (4.6 s): m's window (3 s from standstill, + 1 s) ends before b
  // arrives, and b could stop with its full deceleration, but m has waited (impatience > 0) and so counts
  // on b braking with decel x impatience only (SUMO's computeFoeArrivalTimeBraking): b would arrive at
  // ~11 m/s, too fast to follow m, so m waits for b and enters in the step after b has passed (t = 10).
  auto w = test::empty_world("three_way");
  enum { m, a, b };
  check_scene_against_sumo(*w, {{"S_E", "SC_0", 242.7, 0, 0}, {"W_E", "WC_0", 212.8, 13.89, 0}, {"W_E", "WC_0", 137.8, 13.89, 0}},
                           {{3, a, ":C_5_0", 11.67, 13.89}, {4, m, "SC_0", 242.70, 0.0}, {4, a, "CE_0", 11.16, 13.89},
                            {8, b, ":C_5_0", 6.12, 13.89}, {9, m, "SC_0", 242.70, 0.0}, {10, m, ":C_2_0", 2.50, 2.60},
                            {11, m, ":C_2_0", 7.70, 5.20}, {12, m, "CE_0", 5.18, 6.51}});
}


TEST_CASE("a minor left turn enters while the oncoming vehicle still crosses, braking for the crossing point, as in SUMO",
          "[scenario][priority][krauss]") {
  // o (E_W) starts from the minor stop line into the junction; l (W_N, minor left, yielding to o) comes
  // up behind the oncoming lane. SUMO does not keep l at its stop line while o is inside: o is a link
  // leader, and l enters at a speed that reaches the crossing point (6.66 m into :C_11_0) just after o
  // has cleared it (SUMO's adaptToJunctionLeader). Reference: sumo on this scene, sigma 0.
  auto w = test::empty_world("four_way");
  enum { o, l };
  check_scene_against_sumo(*w, {{"E_W", "EC_0", 242.7, 0, 0}, {"W_N", "WC_0", 220, 12, 0}},
                           {{1, o, ":C_4_0", 2.50, 2.60}, {1, l, "WC_0", 232.07, 12.07}, {2, o, ":C_4_0", 7.70, 5.20},
                            {2, l, "WC_0", 239.63, 7.57}, {3, o, "CW_0", 1.10, 7.80}, {3, l, ":C_11_0", 2.75, 5.91},
                            {4, l, ":C_11_0", 10.75, 8.00}, {5, l, "CN_0", 4.56, 8.00}});
}

TEST_CASE("a vehicle starting at a minor stop line announces a slow crossing while a merging vehicle is inside",
          "[unit][priority][krauss]") {
  // four_way, as in SUMO's link output (validate-against-sumo --map four_way --demand 1000 --episodes 1
  // --sigma 0 --trajectories, vehicles 7 and 14 at t = 60): E_W stands at its stop line while the N_W
  // right turner merging into CW is 7.08 m into :C_0_0 at 7.08 m/s. Following it from standstill allows
  // 2.6 m/s (the step's acceleration), and SUMO announces that as the leave speed (adaptLeaveSpeed):
  // leaveSpeed 2.60, a window of (14.4 + 5) / 2.65 = 7.3 s, where the free crossing would leave at 9.06.
  auto w = test::empty_world("four_way");
  for (auto& c : w->cf) c.krauss.sigma = 0.0;
  const int e = w->spawn_vehicle(test::route_index(*w, "E_W"), VehicleKind::Human, lane_index(*w, "EC_0"), 242.7, 0.0);
  w->spawn_vehicle(test::route_index(*w, "N_W"), VehicleKind::Human, lane_index(*w, ":C_0_0"), 7.08, 7.08);
  plan_speeds(*w);
  REQUIRE(w->approach_link[e] >= 0);
  CHECK(w->approach_leave_speed_mps[e] == Approx(2.6));
  CHECK(w->approach_leave_s[e] - w->approach_arrival_s[e] > 7.0);
}

TEST_CASE("a straight-on vehicle follows a right turner from its lane until their junction lanes part, as in SUMO",
          "[scenario][priority][krauss]") {
  // r (N_W) turns right from NC_0 onto :C_0_0; s (N_S) follows it onto :C_1_0. Both junction lanes
  // start at the same point and part 5.80 m in (SUMO's computeDistToDivergence): while r's back has not
  // passed that point, s follows r on the superimposed lanes (SUMO's same-source link leader) and
  // slows to 6.54 m/s at t = 4 instead of accelerating into the junction. Reference: sumo, sigma 0.
  auto w = test::empty_world("four_way");
  enum { r, s };
  check_scene_against_sumo(*w, {{"N_W", "NC_0", 221.2, 13.5, 0}, {"N_S", "NC_0", 200, 13.5, 0}},
                           {{1, r, "NC_0", 234.25, 13.05}, {2, r, "NC_0", 242.80, 8.55}, {3, r, ":C_0_0", 6.51, 6.51},
                            {3, s, "NC_0", 235.25, 8.60}, {4, s, "NC_0", 241.78, 6.54}, {5, s, ":C_1_0", 8.12, 9.14},
                            {6, s, "CS_0", 5.46, 11.74}});
}

TEST_CASE("opposite main-road left turns enter their waiting lanes together, as in SUMO", "[scenario][priority][krauss]") {
  // a (N_E) and b (S_W) turn left from the main road; each waits, if it must, at its internal junction.
  // A link into such a split turn is always open in SUMO (a cont link): b enters :C_8_0 while a is on
  // :C_2_0 (t = 4 -> 5), where we had kept b at its stop line. Reference: sumo on this scene, sigma 0.
  auto w = test::empty_world("four_way");
  enum { a, b };
  check_scene_against_sumo(*w, {{"N_E", "NC_0", 200, 11.6, 0}, {"S_W", "SC_0", 190, 13.89, 0}},
                           {{3, a, "NC_0", 238.61, 10.83}, {3, b, "SC_0", 231.67, 13.89}, {4, a, ":C_2_0", 2.14, 6.33},
                            {4, b, "SC_0", 241.20, 9.53}, {5, a, ":C_12_0", 6.07, 8.00}, {5, b, ":C_8_0", 3.44, 5.03},
                            {6, b, ":C_13_0", 7.00, 7.63}, {7, b, "CW_0", 4.87, 8.00}});
}

TEST_CASE("crossing points of a junction's internal lanes: SUMO's intersection less half the foe's width",
          "[unit][priority]") {
  // four_way: the W_N left turn :C_11_0 (-7.2,-1.6 -3.35,-1.05 -0.60,0.60 1.05,3.35 1.60,7.20; 14.19 m)
  // meets the E_W straight :C_4_0 (7.2,1.6 -7.2,1.6) at (0, 1.6): 3.889 + 3.207 + 1.166 = 8.262 m along
  // the turn, 7.2 m along the straight; less half the other's 3.2 m width: 6.662 and 5.6.
  constexpr double kHand = 0.002;  // the hand values are rounded to 3 decimals
  auto w = test::empty_world("four_way");
  const Network& net = w->net;
  const int turn = net.link_towards(lane_index(*w, "WC_0"), net.edge_index("CN"));
  const int straight_lane = lane_index(*w, ":C_4_0");
  const Link& lk = net.links[turn];
  const auto it = std::find(lk.blocking_lanes.begin(), lk.blocking_lanes.end(), straight_lane);
  REQUIRE(it != lk.blocking_lanes.end());
  const Conflict& c = lk.conflicts[it - lk.blocking_lanes.begin()];
  CHECK(c.kind == ConflictKind::Cross);
  CHECK(c.own_m == Approx(6.662).margin(kHand));
  CHECK(c.foe_m == Approx(5.6).margin(kHand));
  // The right turn N_W merges into CW with the straight: followed, not crossed.
  const int right = net.link_towards(lane_index(*w, "NC_0"), net.edge_index("CW"));
  const Link& rk = net.links[right];
  for (size_t k = 0; k < rk.blocking_lanes.size(); ++k)
    if (rk.blocking_lanes[k] == straight_lane) CHECK(rk.conflicts[k].kind == ConflictKind::Follow);
  // The straight :C_1_0 (-1.6,7.2 -1.6,-7.2) and the right turn :C_0_0 (-1.60,7.20 -1.95,4.75 -3.00,3.00
  // -4.75,1.95 -7.20,1.60; 9.03 m) start together; the turn's points are 0.35, 1.4, 3.15 and 5.6 m from
  // the straight: it comes within 2.5 m (1.1 / 1.75 of the way back along its second segment of 2.04 m)
  // 2.475 + 0.758 = 3.233 m before its end: they part 9.03 - 3.233 = 5.797 m in (the straight's own
  // measure, 3.72 m, is the smaller one; SUMO takes the larger).
  const int straight = net.link_towards(lane_index(*w, "NC_0"), net.edge_index("CS"));
  bool found = false;
  for (const Sibling& sb : net.links[straight].siblings)
    if (sb.lane == lane_index(*w, ":C_0_0")) {
      found = true;
      CHECK(sb.own_m == Approx(5.797).margin(kHand));
      CHECK(sb.foe_m == Approx(5.797).margin(kHand));
    }
  CHECK(found);
  // Polyline intersections: a square's diagonal crosses the other diagonal halfway.
  const std::vector<double> at = intersections_along({{0, 0}, {2, 2}}, {{0, 2}, {2, 0}});
  REQUIRE(at.size() == 1);
  CHECK(at[0] == Approx(std::sqrt(2.0)));
  CHECK(intersections_along({{0, 0}, {1, 0}}, {{0, 1}, {1, 1}}).empty());
}

TEST_CASE("an impatient driver's view of a foe's braking: SUMO's computeFoeArrivalTimeBraking on hand values",
          "[unit][priority]") {
  constexpr double kHand = 0.005;  // the hand values below are rounded to 3 decimals
  double fasb = -1.0;
  // Times count from the step's start; SUMO's SIMSTEP is the step's end, so its v = dist / (foe's
  // arrival - SIMSTEP + DELTA_T) is dist / foe_arrival_s here, and the ego's rounded-up arrival lies
  // `arrival - dt` after SIMSTEP. The case of cases/three_way_1000_ep0 (vehicle 3 against vehicle 8 at
  // t = 41): impatience 0.03, m = 0.135 m/s2, v = 67.9 / 4.8 = 14.146 m/s; it cannot stop gently
  // (0.5 v^2 / m = 741 m > 67.9 m), x = 0.071 s, fasb = v - (3.8 + x) m = 13.623 m/s.
  CHECK(foe_arrival_braking_s(0.04, 4.5, 4.80, 0.03, 67.9, 1.0, &fasb) == Approx(4.871).margin(kHand));
  CHECK(fasb == Approx(13.623).margin(kHand));
  // cases/three_way_2500_ep0 at t = 40 (sigma 0): minor vehicle 2 (window 0.04 - 3.46 s, leave speed
  // 8.52 m/s, impatience 0.117) against main-road vehicle 24 at 134.75 m arriving at 9.16 s: m = 0.5265,
  // v = 14.711, x = 1.761 s, fasb = 9.488 m/s, too fast to brake behind 2 (8.52^2 / 4.5 <= 9.488^2 / 4.5):
  // 2 waits, as in SUMO (removing 24 there lets 2 go). The old v = dist / (arrival + dt) gave 7.68.
  CHECK(foe_arrival_braking_s(0.04, 4.5, 9.16, 0.117, 134.75, 1.0, &fasb) == Approx(10.921).margin(kHand));
  CHECK(fasb == Approx(9.488).margin(kHand));
  CHECK(unsafe_merge(8.52, fasb, 4.5, 4.5));
  // Far and impatient enough to stop gently (m = 2.25, 0.5 v^2 / m = 50 m <= 300 m): 30 s later, at 0.
  CHECK(foe_arrival_braking_s(0.04, 4.5, 20.0, 0.5, 300.0, 1.0, &fasb) == Approx(50.0));
  CHECK(fasb == 0.0);
  // Both enter in the same step: unchanged.
  fasb = 7.0;
  CHECK(foe_arrival_braking_s(0.3, 4.5, 0.8, 0.5, 10.0, 1.0, &fasb) == 0.8);
  CHECK(fasb == 7.0);
}
