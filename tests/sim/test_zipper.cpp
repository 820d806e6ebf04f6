// Zipper merging on the lane_drop map: two standing queues discharge into one lane taking turns.
#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <set>
#include <vector>

#include "sim/step.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using test::lane_index;

namespace {

// Spawns two queues on e2 (side by side, or staggered by `offset_m`) and returns the origin lane of
// each vehicle in the order they enter e1.
std::vector<int> merge_order(double offset_m, int per_lane) {
  auto w = test::empty_world("lane_drop");
  const int route = test::route_index(*w, "through");
  const int l0 = lane_index(*w, "e2_0"), l1 = lane_index(*w, "e2_1"), out = lane_index(*w, "e1_0");
  std::map<int, int> origin;
  for (int k = 0; k < per_lane; ++k) {
    origin[w->spawn_vehicle(route, VehicleKind::Human, l0, 185.0 - 8.0 * k, 0.0)] = 0;
    origin[w->spawn_vehicle(route, VehicleKind::Human, l1, 185.0 - offset_m - 8.0 * k, 0.0)] = 1;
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
