// Insertion: best lane, highest safe speed, FIFO backlog per entry.
#include <catch2/catch.hpp>

#include "sim/step/phases.hpp"
#include "sim/step/step.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;

namespace {

// A world on `map` with one trip on `route`, scheduled at 0 s.
std::unique_ptr<World> one_trip_world(const std::string& map, const std::string& route, double speed_factor) {
  auto w = test::empty_world(map);
  std::vector<TripSpec> trips(1);
  trips[0].route = test::route_index(*w, route);
  trips[0].scheduled_s = 0.0;
  trips[0].speed_factor = speed_factor;
  w->reset(trips);
  return w;
}

// The slot of trip 0 once inserted, -1 before.
int slot_of_first_trip(const World& w) {
  for (int i = 0; i < w.capacity; ++i)
    if (w.alive[i] && w.trip[i] == 0) return i;
  return -1;
}

}  // namespace

TEST_CASE("insertion uses the freest lane at the highest safe speed", "[scenario][insertion]") {
  auto w = one_trip_world("lane_drop", "through", 1.0);
  const int route = test::route_index(*w, "through");
  // Lanes 0..2 of the first edge hold a slow vehicle near the start; lane 3 is free.
  for (int l = 0; l < 3; ++l)
    w->spawn_vehicle(route, VehicleKind::Human, w->net.edges[w->net.edge_index("1")].lanes[l], 30.0, 5.0);
  step(*w);
  REQUIRE(w->trips.inserted_s[0] == 0.0);
  const int slot = slot_of_first_trip(*w);
  REQUIRE(slot >= 0);
  CHECK(w->lane[slot] == test::lane_index(*w, "1_3"));
  CHECK(w->speed_mps[slot] == Approx(23.0));  // departSpeed="max": speed limit x speedFactor 1
}

TEST_CASE("a blocked entry keeps a FIFO backlog and counts the waiting in travel time", "[scenario][insertion]") {
  auto w = test::empty_world("lane_drop");
  const int route = test::route_index(*w, "through");
  std::vector<TripSpec> trips(40);
  for (size_t k = 0; k < trips.size(); ++k) {
    trips[k].route = route;
    trips[k].scheduled_s = 0.0;  // all at once: four lanes take at most four per step
    trips[k].speed_factor = 1.0;
  }
  w->reset(trips);
  step(*w);
  CHECK(w->num_present() <= 4);
  CHECK(w->num_waiting() == 40 - w->num_present());
  run_until(*w, 120.0);
  // FIFO: insertion times never decrease along the schedule order of one entry.
  for (size_t k = 1; k < trips.size(); ++k) CHECK(w->trips.inserted_s[k] >= w->trips.inserted_s[k - 1]);
  CHECK(w->trips.inserted_s.back() > 0.0);
}

TEST_CASE("Krauss inserts behind a leader at SUMO's safe speed", "[unit][insertion][krauss]") {
  // three_way 1500, t = 65 (vehicles 26, 27): the leader is 16.85 m into EC_0 at 11.75 m/s, the new
  // vehicle enters at 5.10 m: net gap 16.85 - 5 - 5.10 - 2.5 = 4.25 m. SUMO's insertion speed is the
  // Euler safe follow speed: stop within 4.25 + brakeGap(11.75) = 14.25 m with tau 1, i.e. two braking
  // steps (13.5 m) plus (14.25 - 13.5) / 3: 9.25 m/s, as SUMO inserts it (our IDM margin gave 5.65).
  constexpr double kFcdPrecision_mps = 0.005;  // SUMO's FCD rounds to 0.01; its gap is 0.001 m short (NUMERICAL_EPS)
  auto w = one_trip_world("three_way", "E_W", 0.88282);
  w->spawn_vehicle(test::route_index(*w, "E_W"), VehicleKind::Human, test::lane_index(*w, "EC_0"), 16.85, 11.75);
  insert_vehicles(*w);
  REQUIRE(w->trips.inserted_s[0] == 0.0);
  const int slot = slot_of_first_trip(*w);
  REQUIRE(slot >= 0);
  CHECK(w->speed_mps[slot] == Approx(9.25).margin(kFcdPrecision_mps));
}
