// Traffic signals on the lane drop's light at node 3 (edge 2's four lanes into edge 3): red holds the
// vehicles at the stop line, green releases them, yellow stops only those that can still brake, and
// a static program switches by itself.
#include <catch2/catch.hpp>

#include "sim/common/error.hpp"
#include "sim/junctions/signals.hpp"
#include "sim/step/step.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using test::lane_index;

namespace {

constexpr double kEdge2Length_m = 310.0;
// SUMO's vehicles wait 1 m (jmStoplineGap) before the stop line; Krauss's Euler stop lands within a
// few decimetres more.
constexpr double kStopTolerance_m = 1.5;

int light(const World& w) { return w.net.traffic_light_index("3"); }

int count_on_edge(const World& w, const std::string& edge) {
  int n = 0;
  for (int l : w.net.edges[w.net.edge_index(edge)].lanes) n += static_cast<int>(w.lane_vehicles[l].size());
  return n;
}

}  // namespace

TEST_CASE("signals: the lane drop's light controls the four links of node 3", "[sim][signals]") {
  auto w = test::empty_world("lane_drop");
  const int tl = light(*w);
  REQUIRE(tl >= 0);
  const TrafficLight& t = w->net.traffic_lights[tl];
  REQUIRE(t.links.size() == 4);
  for (int k = 0; k < 4; ++k) {
    const Link& link = w->net.links[t.links[k]];
    CHECK(w->net.lanes[link.from_lane].id == "2_" + std::to_string(k));
    CHECK(link.signal == tl);
    CHECK(link.signal_index == k);
    CHECK(w->link_signal[t.links[k]] == SignalState::Green);  // the map's static program: always green
  }
}

TEST_CASE("signals: red holds vehicles at the stop line, green releases them", "[sim][signals]") {
  auto w = test::empty_world("lane_drop");
  const int route = test::route_index(*w, "through");
  for (int k = 0; k < 4; ++k)
    for (int q = 0; q < 3; ++q)
      w->spawn_vehicle(route, VehicleKind::Human, lane_index(*w, "2_" + std::to_string(k)), 200.0 - 20.0 * q, 20.0);
  set_signal_state(*w, light(*w), "rrrr");
  for (int t = 0; t < 60; ++t) {
    step(*w);
    REQUIRE(w->stats.collisions == 0);
  }
  CHECK(count_on_edge(*w, "3") == 0);
  CHECK(count_on_edge(*w, "2") == 12);
  for (int k = 0; k < 4; ++k) {
    const std::vector<int>& lv = w->lane_vehicles[lane_index(*w, "2_" + std::to_string(k))];
    REQUIRE(lv.size() == 3);
    const int front = lv.back();
    CHECK(w->speed_mps[front] == 0.0);
    CHECK(w->pos_m[front] <= kEdge2Length_m - 1.0 + 1e-9);
    CHECK(w->pos_m[front] >= kEdge2Length_m - 1.0 - kStopTolerance_m);
  }
  set_signal_state(*w, light(*w), "GGGG");
  for (int t = 0; t < 30; ++t) step(*w);
  CHECK(count_on_edge(*w, "2") == 0);
  CHECK(w->stats.collisions == 0);
}

TEST_CASE("signals: each letter of the state string sets its own link", "[sim][signals]") {
  auto w = test::empty_world("lane_drop");
  set_signal_state(*w, light(*w), "GryO");
  const std::vector<int>& links = w->net.traffic_lights[light(*w)].links;
  CHECK(w->link_signal[links[0]] == SignalState::Green);
  CHECK(w->link_signal[links[1]] == SignalState::Red);
  CHECK(w->link_signal[links[2]] == SignalState::Yellow);
  CHECK(w->link_signal[links[3]] == SignalState::Off);
}

TEST_CASE("signals: at yellow a vehicle that can still brake stops, one that cannot passes", "[sim][signals]") {
  auto w = test::empty_world("lane_drop");
  const int route = test::route_index(*w, "through");
  // At 20 m/s and decel 4.5 m/s^2 the Euler braking distance is 36 m (1 s steps).
  const int near = w->spawn_vehicle(route, VehicleKind::Human, lane_index(*w, "2_0"), kEdge2Length_m - 15.0, 20.0);
  const int far = w->spawn_vehicle(route, VehicleKind::Human, lane_index(*w, "2_3"), kEdge2Length_m - 120.0, 20.0);
  set_signal_state(*w, light(*w), "yyyy");
  CHECK_FALSE(signal_stops(*w, near, w->net.traffic_lights[light(*w)].links[0], 15.0));
  for (int t = 0; t < 3; ++t) step(*w);
  REQUIRE(w->alive[near]);  // still on the map (edge 3 or beyond), not removed yet
  CHECK(w->net.lanes[w->lane[near]].edge != w->net.edge_index("2"));
  for (int t = 3; t < 40; ++t) step(*w);
  CHECK(w->net.lanes[w->lane[far]].edge == w->net.edge_index("2"));  // it may keep right meanwhile
  CHECK(w->speed_mps[far] == 0.0);
}

TEST_CASE("signals: a static program switches by itself, a command stops it", "[sim][signals]") {
  const test::LoadedMap& lm = test::loaded_map("lane_drop");
  Map map = lm.map;
  TrafficLight& t = map.net.traffic_lights[map.net.traffic_light_index("3")];
  t.phases = {{10.0, "GGGG"}, {3.0, "yyyy"}, {7.0, "rrrr"}};
  World w(map.net, map.scenario, lm.routes);
  const int link = t.links[2];
  auto shown_at = [&](double time_s) {
    while (w.time_s < time_s - 1e-9) step(w);
    switch_signals(w);  // the state the next step plans with
    return w.link_signal[link];
  };
  CHECK(shown_at(0) == SignalState::Green);
  CHECK(shown_at(9) == SignalState::Green);
  CHECK(shown_at(10) == SignalState::Yellow);
  CHECK(shown_at(12) == SignalState::Yellow);
  CHECK(shown_at(13) == SignalState::Red);
  CHECK(shown_at(19) == SignalState::Red);
  CHECK(shown_at(20) == SignalState::Green);
  CHECK(shown_at(53) == SignalState::Red);
  set_signal_state(w, 0, "GGGG");
  CHECK(shown_at(60) == SignalState::Green);
  w.reset({});
  CHECK(shown_at(15) == SignalState::Red);  // a new episode runs the program again
}

TEST_CASE("signals: a bad state command is an input error", "[sim][signals]") {
  auto w = test::empty_world("lane_drop");
  CHECK_THROWS_AS(set_signal_state(*w, light(*w), "GGG"), InputError);
  CHECK_THROWS_AS(set_signal_state(*w, light(*w), "GGgG"), InputError);
  CHECK_THROWS_AS(set_signal_state(*w, 7, "GGGG"), InputError);
}

TEST_CASE("virtual signals: automated vehicles stop for them, human drivers do not", "[sim][signals]") {
  auto w = test::empty_world("lane_drop");
  const int route = test::route_index(*w, "through");
  const TrafficLight& t = w->net.traffic_lights[light(*w)];
  const int av = w->spawn_vehicle(route, VehicleKind::Av, lane_index(*w, "2_0"), 200.0, 20.0);
  const int behind = w->spawn_vehicle(route, VehicleKind::Human, lane_index(*w, "2_0"), 150.0, 20.0);
  const int human = w->spawn_vehicle(route, VehicleKind::Human, lane_index(*w, "2_1"), 200.0, 20.0);
  const int av_trip = w->trip[av], behind_trip = w->trip[behind], human_trip = w->trip[human];
  set_av_stop(*w, t.links[0], true);
  set_av_stop(*w, t.links[1], true);  // a human on a stopped link drives on
  for (int s = 0; s < 60; ++s) {
    step(*w);
    REQUIRE(w->stats.collisions == 0);
  }
  CHECK(w->alive[av]);
  CHECK(w->trip[av] == av_trip);
  CHECK(w->lane[av] == lane_index(*w, "2_0"));
  CHECK(w->pos_m[av] == Approx(kEdge2Length_m).margin(kStopTolerance_m));
  CHECK(w->speed_mps[av] == Approx(0.0).margin(0.1));
  CHECK(w->lane[behind] == lane_index(*w, "2_0"));  // the human behind the AV queues
  CHECK(w->trip[behind] == behind_trip);
  CHECK(w->pos_m[behind] < w->pos_m[av] - w->length_m[av]);
  CHECK((w->trips.exit_s[human_trip] >= 0.0 || w->lane[human] != lane_index(*w, "2_1")));  // passed the line
  set_av_stop(*w, t.links[0], false);
  for (int s = 0; s < 10; ++s) step(*w);
  CHECK((!w->alive[av] || w->trip[av] != av_trip || w->lane[av] != lane_index(*w, "2_0")));
  CHECK_THROWS_WITH(set_av_stop(*w, static_cast<int>(w->net.links.size()), true), Catch::Contains("unknown link index"));
}

TEST_CASE("virtual signals: an AV too close to brake passes, and a reset clears them", "[sim][signals]") {
  auto w = test::empty_world("lane_drop");
  const int route = test::route_index(*w, "through");
  const int link = w->net.traffic_lights[light(*w)].links[0];
  // 3 m before the stop line at 20 m/s: far inside the braking distance (v^2 / 2b = 44 m at 4.5 m/s^2).
  const int av = w->spawn_vehicle(route, VehicleKind::Av, lane_index(*w, "2_0"), kEdge2Length_m - 3.0, 20.0);
  const int trip = w->trip[av];
  set_av_stop(*w, link, true);
  step(*w);
  CHECK(w->stats.collisions == 0);
  CHECK((w->trip[av] != trip || w->lane[av] != lane_index(*w, "2_0")));
  w->reset({}, 1);
  CHECK(w->link_av_stop[link] == 0);
}
