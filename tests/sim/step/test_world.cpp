// The world's vehicle columns: every column is listed once in its group's each_column, sized to the
// capacity from that list, and a reused slot starts from the listed values (nothing of the slot's
// previous vehicle stays).
#include <catch2/catch.hpp>
#include <set>
#include <type_traits>

#include "sim/step/world.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;

namespace {

// A value of the column's type that differs from `start`.
template <class T, class S>
T other_than(S start) {
  return static_cast<T>(start) == T{0} ? T{1} : T{0};
}

}  // namespace

TEST_CASE("every vehicle column is listed once, sized to the capacity", "[unit][world]") {
  auto w = test::empty_world("lane_drop");
  std::set<const void*> seen;
  size_t listed = 0;
  w->each_vehicle_column([&](auto& col, auto) {
    ++listed;
    seen.insert(&col);
    CHECK(static_cast<int>(col.size()) == w->capacity);
  });
  CHECK(seen.size() == listed);
  // The groups hold nothing but their columns (all std::vector, of one size whatever the element):
  // a column declared in a group and not listed in its each_column makes the groups bigger than the list.
  static_assert(sizeof(std::vector<uint8_t>) == sizeof(std::vector<double>), "columns of one size");
  const size_t group_bytes = sizeof(VehicleColumns) + sizeof(LaneChangeColumns) + sizeof(PlanColumns) +
                             sizeof(JunctionColumns) + sizeof(CommandColumns);
  CHECK(listed * sizeof(std::vector<double>) == group_bytes);
  CHECK(listed == 45);
}

TEST_CASE("a reused slot starts from the listed values, whatever its last vehicle left", "[unit][world]") {
  auto w = test::empty_world("lane_drop");
  const int route = test::route_index(*w, "through");
  const int lane = w->net.edges[w->net.edge_index("1")].lanes[2];
  const int first = w->spawn_vehicle(route, VehicleKind::Av, lane, 40.0, 7.0, 1.1);
  w->remove_vehicle(first);
  // Whatever the last vehicle and the phases left in the slot.
  w->each_vehicle_column([&](auto& col, auto start) {
    using T = typename std::decay_t<decltype(col)>::value_type;
    col[first] = other_than<T>(start);
  });
  const int s = w->spawn_vehicle(route, VehicleKind::Human, lane, 30.0, 5.0, 0.9);
  REQUIRE(s == first);  // the slot freed last is reused first
  // What add_vehicle sets from the trip; every other column is its listed start value.
  CHECK(w->alive[s] == 1);
  CHECK(w->trip[s] == 1);
  CHECK(w->route[s] == route);
  CHECK(w->kind[s] == static_cast<uint8_t>(VehicleKind::Human));
  CHECK(w->lane[s] == lane);
  CHECK(w->pos_m[s] == 30.0);
  CHECK(w->speed_mps[s] == 5.0);
  CHECK(w->length_m[s] == w->types[0].length_m);
  CHECK(w->speed_factor[s] == 0.9);
  CHECK(w->lookahead_speed_mps[s] == 5.0);
  CHECK(w->rank[s] == 0);
  const std::set<const void*> set_by_add = {&w->alive, &w->trip,   &w->route,        &w->kind,
                                            &w->lane,  &w->pos_m,  &w->speed_mps,    &w->length_m,
                                            &w->speed_factor, &w->lookahead_speed_mps, &w->rank};
  int checked = 0;
  w->each_vehicle_column([&](auto& col, auto start) {
    using T = typename std::decay_t<decltype(col)>::value_type;
    if (set_by_add.count(&col)) return;
    ++checked;
    CHECK(col[s] == static_cast<T>(start));
  });
  CHECK(checked == 45 - 11);
}
