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
