// The simulator-neutral AV slots: stable while an AV stays in its zone, lowest free slot first, in the
// order the vehicles are reported, and no more AVs than slots.
#include <catch2/catch.hpp>

#include "rl/activation_slots.hpp"

using namespace fastsim::rl;

namespace {
std::vector<int> keys(const ActivationSlots& s) {
  std::vector<int> k;
  for (int i = 0; i < s.size(); ++i) k.push_back(s.key(i));
  return k;
}
}  // namespace

TEST_CASE("AV slots: stable while in the zone, freed on leaving it, refilled lowest first", "[unit][env]") {
  ActivationSlots slots(2);
  slots.reset(10);
  std::vector<int> released;
  std::vector<SlotActivation> activated;
  // Key 4 is a human, 7 an AV outside the zone: neither is activated. 3 and 5 are, in the order given.
  slots.update({{4, false, true}, {5, true, true}, {7, true, false}, {3, true, true}}, released, activated);
  CHECK(keys(slots) == std::vector<int>{5, 3});
  REQUIRE(activated.size() == 2);
  CHECK(activated[0].slot == 0);
  CHECK(activated[0].candidate == 1);
  CHECK(activated[1].candidate == 3);
  CHECK(released.empty());
  // 9 enters the zone but both slots are taken: it keeps driving by default.
  slots.update({{5, true, true}, {3, true, true}, {9, true, true}}, released, activated);
  CHECK(keys(slots) == std::vector<int>{5, 3});
  CHECK(activated.empty());
  // 5 leaves its zone and 3 leaves the road in the same update: both slots are freed, 9 takes slot 0.
  slots.update({{9, true, true}, {5, true, false}}, released, activated);
  CHECK(released == std::vector<int>{0, 1});
  CHECK(keys(slots) == std::vector<int>{9, -1});
  // Slot 0 stays 9's although 2 comes first now.
  slots.update({{2, true, true}, {9, true, true}}, released, activated);
  CHECK(keys(slots) == std::vector<int>{9, 2});
  slots.reset(10);
  CHECK(keys(slots) == std::vector<int>{-1, -1});
  slots.update({{12, true, true}}, released, activated);  // a key beyond reset()'s range still works
  CHECK(keys(slots) == std::vector<int>{12, -1});
  CHECK_THROWS(slots.update({{-1, true, true}}, released, activated));
}
