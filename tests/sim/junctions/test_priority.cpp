// Priority intersections (three_way, four_way): every route drivable, gap acceptance at minor links and
// for main-road left turns waiting inside the junction, no two vehicles inside crossing conflict lanes at
// once, minor throughput falling with the main flow, turn signals.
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

// Travel time of one vehicle alone on a route from its insertion at the entry, s.
double drive_alone(const std::string& map, const std::string& route) {
  auto w = test::empty_world(map);
  const int r = route_index(*w, route);
  const int entry = w->net.edges[w->sc.routes[r].edges.front()].lanes.front();
  const int slot = w->spawn_vehicle(r, VehicleKind::Human, entry, 5.1, w->net.lanes[entry].speed_mps);
  const int trip = w->trip[slot];
  for (int t = 0; t < 300 && w->trips.exit_s[trip] < 0.0; ++t) step(*w);
  REQUIRE(w->stats.collisions == 0);
  return w->trips.exit_s[trip];
}

double route_length(const World& w, int r) {
  double len = 0.0;
  int lane = w.net.edges[w.sc.routes[r].edges.front()].lanes.front();
  for (int guard = 0; guard < 16 && lane >= 0; ++guard) {
    len += w.net.lanes[lane].length_m;
    const RouteStep& st = w.routes.step(r, lane);
    lane = st.next_lane >= 0 ? st.next_lane : -1;
  }
  return len;
}

}  // namespace

TEST_CASE("intersection nets: minor links yield, main left turns wait inside", "[unit][net][priority]") {
  const Network& net = test::loaded_map("four_way").map.net;
  auto link = [&](const std::string& from, const std::string& to_edge) {
    return net.links[net.link_towards(net.lane_by_id.at(from), net.edge_index(to_edge))];
  };
  CHECK(link("NC_0", "CS").state == LinkState::Major);  // main straight: never yields
  CHECK(link("NC_0", "CS").must_yield.empty());
  CHECK(link("WC_0", "CE").state == LinkState::Minor);  // side road: yields to the main road
  CHECK(link("WC_0", "CE").must_yield.size() >= 2);
  CHECK(link("NC_0", "CE").dir == TurnDir::Left);
  CHECK(link("NC_0", "CW").dir == TurnDir::Right);
  // The main-road left turn enters without yielding and yields inside, at its internal junction.
  const Link& left = link("NC_0", "CE");
  CHECK(left.must_yield.empty());
  const Lane& waiting = net.lanes[left.next_lane];
  REQUIRE(waiting.internal);
  REQUIRE(waiting.links.size() == 1);
  const Link& inside = net.links[waiting.links.front()];
  CHECK(inside.state == LinkState::Minor);
  bool yields_to_oncoming_straight = false;
  for (int f : inside.must_yield)
    yields_to_oncoming_straight |=
        net.links[f].from_lane == net.lane_by_id.at("SC_0") && net.links[f].to_edge == net.edge_index("CN");
  CHECK(yields_to_oncoming_straight);
}

TEST_CASE("every route of the intersection maps is drivable at its free-flow time", "[scenario][priority]") {
  // Alone, a vehicle slows only to turn (none here: internal lanes keep 13.89 m/s or less) and for minor
  // links, where it approaches as if to stop and passes from 4.5 m: allow that stop.
  constexpr double kStopAllowance_s = 12.0;  // decelerating to ~0 and accelerating back to 13.89 m/s
  for (const char* map : {"three_way", "four_way"}) {
    auto w = test::empty_world(map);
    for (size_t r = 0; r < w->sc.routes.size(); ++r) {
      const std::string id = w->sc.routes[r].id;
      INFO(map << " route " << id);
      const double t = drive_alone(map, id);
      REQUIRE(t > 0.0);
      const double free_flow = (route_length(*w, static_cast<int>(r)) - 5.1) / 13.89;
      CHECK(t >= free_flow - 1.0);
      CHECK(t <= free_flow + kStopAllowance_s);
    }
  }
}

TEST_CASE("gap acceptance: a minor vehicle waits for an approaching major one, and goes into a big gap",
          "[scenario][priority]") {
  auto scene = [](double major_pos) {
    auto w = test::empty_world("three_way");
    const int minor = w->spawn_vehicle(route_index(*w, "S_E"), VehicleKind::Human, lane_index(*w, "SC_0"), 238.0, 0.0);
    if (major_pos >= 0.0)
      w->spawn_vehicle(route_index(*w, "W_E"), VehicleKind::Human, lane_index(*w, "WC_0"), major_pos, 13.89);
    double entered = -1.0;
    for (int t = 0; t < 60 && entered < 0.0; ++t) {
      step(*w);
      if (w->net.lanes[w->lane[minor]].internal) entered = w->time_s;
      REQUIRE(w->stats.collisions == 0);
    }
    return entered;
  };
  const double alone = scene(-1.0);
  REQUIRE(alone > 0.0);
  // A major vehicle 40 m before the junction at 13.89 m/s arrives in ~3 s: the minor vehicle must wait.
  const double with_close_major = scene(200.0);
  CHECK(with_close_major > alone + 2.0);
  // One 200 m away (~14 s) leaves a gap the minor vehicle takes as if alone.
  CHECK(scene(40.0) == Approx(alone));
}

TEST_CASE("a main-road left turn waits inside the junction for oncoming traffic and blocks its lane",
          "[scenario][priority]") {
  auto w = test::empty_world("three_way");
  // E -> S left turn near the junction; a stream of oncoming W -> E vehicles.
  const int left = w->spawn_vehicle(route_index(*w, "E_S"), VehicleKind::Human, lane_index(*w, "EC_0"), 225.0, 8.0);
  const int behind = w->spawn_vehicle(route_index(*w, "E_W"), VehicleKind::Human, lane_index(*w, "EC_0"), 205.0, 8.0);
  for (int k = 0; k < 6; ++k)
    w->spawn_vehicle(route_index(*w, "W_E"), VehicleKind::Human, lane_index(*w, "WC_0"), 220.0 - 25.0 * k, 13.0);
  const int left_trip = w->trip[left];  // the slot is freed when the vehicle leaves
  bool waited_inside = false, behind_held = true;
  for (int t = 0; t < 40 && w->trips.exit_s[left_trip] < 0.0; ++t) {
    step(*w);
    REQUIRE(w->stats.collisions == 0);
    if (w->trips.exit_s[left_trip] >= 0.0 || !w->alive[behind]) break;
    const bool inside = w->net.lanes[w->lane[left]].internal;
    const bool oncoming_near = !w->lane_vehicles[lane_index(*w, "WC_0")].empty();
    if (inside && w->speed_mps[left] < 0.1 && oncoming_near) waited_inside = true;
    // While the left turn waits, the vehicle behind it cannot pass.
    if (waited_inside && inside && w->net.lanes[w->lane[behind]].edge == w->net.edge_index("CW")) behind_held = false;
  }
  CHECK(waited_inside);
  CHECK(behind_held);
  CHECK(w->trips.exit_s[left_trip] > 0.0);  // and turned once the stream had passed
}

TEST_CASE("crossing vehicles never share their crossing point; crossing lanes are shared no more often than in SUMO",
          "[property][priority]") {
  // Paths that cross inside a junction (Link::conflicts of kind Cross): a vehicle may enter while a foe
  // is still crossing ahead of it (SUMO's link leaders) and waits before the crossing point, so both
  // lanes are occupied at once now and then, as in SUMO; both vehicles on the crossing point itself
  // (each one's body over the other's lane) would be a collision. Zero same-lane collisions and no
  // deadlock with both models.
  for (const CarFollowModel cf : {CarFollowModel::Krauss, CarFollowModel::Idm})
    for (const char* map : {"three_way", "four_way"}) {
      SimConfig cfg;
      cfg.car_follow = cf;
      auto w = test::empty_world(map, cfg);
      const Network& net = w->net;
      struct Pair {
        int own, foe;
        double own_m, foe_m;
      };
      std::vector<Pair> crossing;
      for (const Link& lk : net.links)
        for (size_t k = 0; k < lk.blocking_lanes.size(); ++k)
          if (lk.conflicts[k].kind == ConflictKind::Cross)
            crossing.push_back({lk.next_lane, lk.blocking_lanes[k], lk.conflicts[k].own_m, lk.conflicts[k].foe_m});
      REQUIRE_FALSE(crossing.empty());
      // Whether a vehicle on `lane` covers [at, at + width] with its body.
      auto covers = [&](int lane, double at, double width) {
        for (int v : w->lane_vehicles[lane])
          if (w->pos_m[v] > at && w->pos_m[v] - w->length_m[v] < at + width) return true;
        return false;
      };
      long long shared_lanes = 0, shared_points = 0;
      double simulated_s = 0.0;
      for (int seed = 1; seed <= 30; ++seed) {
        EpisodeSpec spec;
        spec.demand.demand_vph = w->sc.demand_levels_vph.back();
        spec.demand.duration_s = 1200.0;
        spec.seed = seed;
        start_episode(*w, spec);
        simulated_s += spec.demand.duration_s;
        double last_exit = 0.0;
        long long left = 0;
        while (w->time_s < spec.demand.duration_s - 1e-9) {
          step(*w);
          if (w->stats.left != left) last_exit = w->time_s, left = w->stats.left;
          for (const Pair& p : crossing) {
            if (w->lane_vehicles[p.own].empty() || w->lane_vehicles[p.foe].empty()) continue;
            ++shared_lanes;
            if (covers(p.own, p.own_m, net.lanes[p.foe].width_m) && covers(p.foe, p.foe_m, net.lanes[p.own].width_m))
              ++shared_points;
          }
        }
        INFO(map << " seed " << seed);
        REQUIRE(w->stats.collisions == 0);
        // No deadlock: the junction keeps discharging to the end at the highest input.
        constexpr double kMaxExitPause_s = 60.0;  // longer without any exit means the junction is stuck
        REQUIRE(last_exit > spec.demand.duration_s - kMaxExitPause_s);
      }
      INFO(map << (cf == CarFollowModel::Krauss ? " krauss" : " idm") << ": " << shared_lanes << " shared-lane steps, "
               << shared_points << " shared-point steps in " << simulated_s << " s");
      // IDM vehicles, as SUMO's, can creep over a stop line and into a crossing at crawling speed (the
      // issue notes count them); under Krauss nobody does.
      if (cf == CarFollowModel::Krauss) CHECK(shared_points == 0);
      // SUMO 1.15 at the top rate, 5 episodes of 1200 s, steps with two vehicles on internal lanes whose
      // shapes cross (validate-against-sumo --map M --demand 2500 --episodes 5 --trajectories, counted
      // over the SUMO FCD): three_way 12, four_way 105 (fastsim: 15 and 43). Each pair of lanes is
      // listed once per direction here, so a shared step counts twice.
      const double sumo_per_1000s = std::string(map) == "three_way" ? 12.0 / 6.0 : 105.0 / 6.0;
      if (cf == CarFollowModel::Krauss) CHECK(shared_lanes <= 2.0 * sumo_per_1000s * simulated_s / 1000.0);
    }
}

TEST_CASE("minor-road throughput falls as the main-road flow rises", "[scenario][priority]") {
  // Constant demand on the four_way: the minor share of vehicles released falls with the total input.
  double last = 101.0;
  for (double demand : {600.0, 2500.0, 3500.0}) {
    auto w = test::empty_world("four_way");
    MetricsAccumulator acc;
    for (int seed = 1; seed <= 3; ++seed) {
      EpisodeSpec spec;
      spec.demand.demand_vph = demand;
      spec.seed = seed;
      run_episode(*w, spec);
      acc.add(*w, spec.demand.duration_s);
    }
    const double minor = acc.result().throughput_by_group_pct.at("minor_hv");
    INFO("demand " << demand << ": minor throughput " << minor);
    CHECK(minor < last);
    last = minor;
  }
  CHECK(last < 50.0);
}

TEST_CASE("turn signals show the route's next turn near the junction", "[unit][priority]") {
  auto w = test::empty_world("four_way");
  const int l = w->spawn_vehicle(route_index(*w, "N_E"), VehicleKind::Human, lane_index(*w, "NC_0"), 200.0, 10.0);
  const int r = w->spawn_vehicle(route_index(*w, "S_E"), VehicleKind::Human, lane_index(*w, "SC_0"), 200.0, 10.0);
  const int s = w->spawn_vehicle(route_index(*w, "W_E"), VehicleKind::Human, lane_index(*w, "WC_0"), 200.0, 10.0);
  const int far = w->spawn_vehicle(route_index(*w, "E_N"), VehicleKind::Human, lane_index(*w, "EC_0"), 20.0, 10.0);
  step(*w);
  CHECK(w->turn_signal[l] == 1);    // left
  CHECK(w->turn_signal[r] == -1);   // right
  CHECK(w->turn_signal[s] == 0);    // straight
  CHECK(w->turn_signal[far] == 0);  // a right turn 220 m ahead: beyond the signalling distance
}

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
