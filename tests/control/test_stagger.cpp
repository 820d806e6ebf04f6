// The staggered meter: each link's green at its own offset of the cycle, on hand-computed steps, and
// the state string it sets on the lane drop's meter light.
#include <catch2/catch.hpp>

#include "control/stagger.hpp"
#include "control/stagger_meter.hpp"
#include "sim/common/error.hpp"
#include "sim/step/step.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::control;

namespace {

// The links that show green at each step of `steps` 1 s steps under a fixed cycle.
std::vector<std::string> greens(Stagger& s, double cycle_s, int steps) {
  std::vector<std::string> out;
  for (int k = 0; k < steps; ++k) {
    std::string g;
    for (int l = 0; l < s.links(); ++l)
      g += s.light(l, cycle_s) == MeterLight::Green ? 'G' : s.light(l, cycle_s) == MeterLight::Yellow ? 'y' : 'r';
    out.push_back(g);
    s.advance(1.0, cycle_s);
  }
  return out;
}

}  // namespace

TEST_CASE("stagger: lanes 0, 2, 1, 3 in turn, a quarter cycle apart", "[unit][stagger]") {
  Stagger s(default_stagger_offsets(4), 1.0, 0.0);
  // Cycle 8 s: link 0 at t = 0, link 2 at 0.25 * 8 = 2, link 1 at 4, link 3 at 6; again from t = 8.
  const std::vector<std::string> expect = {"Grrr", "rrrr", "rrGr", "rrrr", "rGrr", "rrrr", "rrrG", "rrrr", "Grrr"};
  CHECK(greens(s, 8.0, 9) == expect);
}

TEST_CASE("stagger: a cycle that is no multiple of the step still gives every link one green per cycle", "[unit][stagger]") {
  Stagger s(default_stagger_offsets(4), 1.0, 0.0);
  // Cycle 7.5 s: greens due at 0 (link 0), 1.875 (link 2), 3.75 (link 1), 5.625 (link 3), then 7.5,
  // 9.375, 11.25, 13.125; a link is green in the step whose start lies within [due, due + 1): t = 0, 2,
  // 4, 6, 8, 10, 12, 14.
  const std::vector<std::string> g = greens(s, 7.5, 15);
  int per_link[4] = {0, 0, 0, 0};
  for (const std::string& st : g)
    for (int l = 0; l < 4; ++l) per_link[l] += st[l] == 'G';
  for (int l = 0; l < 4; ++l) CHECK(per_link[l] == 2);  // 15 s hold two cycles
  CHECK(g[0] == "Grrr");
  CHECK(g[2] == "rrGr");
  CHECK(g[4] == "rGrr");
  CHECK(g[6] == "rrrG");
  CHECK(g[8] == "Grrr");
  CHECK(g[10] == "rrGr");
  CHECK(g[12] == "rGrr");
  CHECK(g[14] == "rrrG");
}

TEST_CASE("stagger: yellow follows each link's own green and wraps past the cycle's end", "[unit][stagger]") {
  Stagger s({0.0, 0.75}, 1.0, 2.0);
  // Cycle 8 s: link 1 green at 6, yellow at 7 and 8 (= 0 of the next cycle), red at 9. The schedule is
  // periodic, so at t = 0 link 1 is still in the yellow of the green due at -2 s (harmless: yellow
  // lets pass only who cannot stop).
  const std::vector<std::string> g = greens(s, 8.0, 10);
  CHECK(g[0] == "Gy");
  CHECK(g[1] == "yr");
  CHECK(g[2] == "yr");
  CHECK(g[3] == "rr");
  CHECK(g[6] == "rG");
  CHECK(g[7] == "ry");
  CHECK(g[8] == "Gy");
  CHECK(g[9] == "yr");
}

TEST_CASE("stagger: bad offsets are refused", "[unit][stagger]") {
  CHECK_THROWS_AS(Stagger({}, 1.0, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(Stagger({0.0, 1.0}, 1.0, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(Stagger({0.0}, 0.0, 0.0), std::invalid_argument);
  const Map& map = test::loaded_map("lane_drop").map;
  StaggerParams p;
  p.offsets = {0.0, 0.5};  // the light has 4 links
  CHECK_THROWS_AS(StaggerMeter(map, p, 1.0), InputError);
}

TEST_CASE("stagger meter: sets one state per link of the lane drop's light", "[unit][stagger]") {
  const Map& map = test::loaded_map("lane_drop").map;
  auto w = test::empty_world("lane_drop");
  StaggerParams p;
  p.rate.gain_vph = 0.0;  // a fixed 8 s cycle (4 vehicles per green at 1800 veh/h)
  p.rate.yellow_s = 0.0;
  p.rate.initial_rate_vph = 1800.0;
  StaggerMeter m(map, p, 1.0);
  std::vector<std::string> states;
  for (int k = 0; k < 8; ++k) {
    m.before_step(*w);
    states.push_back(m.state());
    step(*w);
    m.after_step(*w);
  }
  const std::vector<std::string> expect = {"Grrr", "rrrr", "rrGr", "rrrr", "rGrr", "rrrr", "rrrG", "rrrr"};
  CHECK(states == expect);
  CHECK(m.alinea().cycle_s() == Approx(8.0));
}

TEST_CASE("stagger meter: pair choice finds the zipper partners, the guard lengthens the cycle", "[unit][stagger]") {
  const Map& map = test::loaded_map("lane_drop").map;
  StaggerParams p;
  p.rate.gain_vph = 0.0;
  p.rate.yellow_s = 0.0;
  p.rate.initial_rate_vph = 1800.0;  // 8 s
  p.pair_choice = true;
  p.guard_speed_mps = 14.0;
  p.guard_release_mps = 17.0;
  p.guard_cycle_s = 10.0;
  StaggerMeter m(map, p, 1.0);
  // Lanes i -> floor(i / 2): lanes 0 and 1 of edge 3 merge, and so do 2 and 3.
  CHECK(m.partner(0) == 1);
  CHECK(m.partner(1) == 0);
  CHECK(m.partner(2) == 3);
  CHECK(m.partner(3) == 2);
  auto w = test::empty_world("lane_drop");
  const int route = test::route_index(*w, "through");
  // Link 0's green is due first; its lane (2_0) is empty and its partner's (2_1) has a vehicle waiting
  // 20 m before the stop line, so the green goes to link 1.
  w->spawn_vehicle(route, VehicleKind::Human, test::lane_index(*w, "2_1"), 290.0, 0.0);
  // Two crawling vehicles past the detectors (edge 4 beyond 100 m): the guard starts after this step.
  w->spawn_vehicle(route, VehicleKind::Human, test::lane_index(*w, "4_0"), 200.0, 2.0);
  w->spawn_vehicle(route, VehicleKind::Human, test::lane_index(*w, "4_1"), 150.0, 3.0);
  m.before_step(*w);
  CHECK(m.state() == "rGrr");
  step(*w);
  m.after_step(*w);
  CHECK(m.guarding());
  CHECK(m.alinea().cycle_s() == Approx(8.0));  // ALINEA's cycle is kept for when the guard lets go
}

namespace {

// A fixed 8 s cycle (gain 0, 4 vehicles per green at 1800 veh/h), 1 s green, 2 s yellow, the pair choice
// and the guard (below 14 m/s a 10 s cycle until above 17 m/s): the lane drop's recipe on round numbers.
StaggerParams controller_params() {
  StaggerParams p;
  p.rate.gain_vph = 0.0;
  p.rate.initial_rate_vph = 1800.0;
  p.rate.green_s = 1.0;
  p.rate.yellow_s = 2.0;
  p.pair_choice = true;
  p.guard_speed_mps = 14.0;
  p.guard_release_mps = 17.0;
  p.guard_cycle_s = 10.0;
  return p;
}

const std::vector<int> kLaneDropPartners = {1, 0, 3, 2};  // lanes 0+1 and 2+3 merge (test above)

}  // namespace

TEST_CASE("stagger controller: a due green goes to the partner with the longer queue, asked only when due",
          "[unit][stagger]") {
  StaggerController c(controller_params(), kLaneDropPartners);
  // Queues per link; link 0's green is due at t = 0 (partner 1 holds more: link 1 gets it), link 2's at
  // 2 (a tie: itself), link 1's at 4 (partner 0 holds more: link 0), link 3's at 6 (both empty: itself).
  const std::vector<std::vector<int>> queues = {{0, 2, 0, 0}, {}, {0, 0, 3, 3}, {}, {1, 0, 0, 0}, {}, {0, 0, 0, 0}, {}};
  // Each green is 1 s, then 2 s of yellow on the link that got it.
  const std::vector<std::string> expect = {"rGrr", "ryrr", "ryGr", "rryr", "Gryr", "yrrr", "yrrG", "rrry"};
  std::vector<std::string> states;
  int asked = 0;
  for (size_t k = 0; k < expect.size(); ++k) {
    states.push_back(c.before_step([&](int link) {
      ++asked;
      REQUIRE(!queues[k].empty());  // only at the steps a green is due
      return queues[k][link];
    }));
    c.after_step(0.0, 0.0, 0, 1.0);
  }
  CHECK(states == expect);
  CHECK(asked == 8);  // two links per due green, four greens
  CHECK_FALSE(c.guarding());
}

TEST_CASE("stagger controller: spare slots give a green both lanes of a pair leave empty to the longest queue",
          "[unit][stagger]") {
  StaggerParams p = controller_params();
  p.spare_slots = true;
  StaggerController c(p, kLaneDropPartners);
  // t = 0: link 0's green, links 0 and 1 empty, link 3 holds the most: link 3 gets it. t = 2: link 2's
  // green, its pair holds vehicles: the pair choice alone (partner 3 holds more). t = 4: link 1's green,
  // every link empty: link 1 keeps it. t = 6: link 3's green, its pair empty, links 0 and 1 tie: link 0.
  const std::vector<std::vector<int>> queues = {{0, 0, 1, 4}, {}, {0, 0, 1, 2}, {}, {0, 0, 0, 0}, {}, {2, 2, 0, 0}, {}};
  const std::vector<std::string> expect = {"rrrG", "rrry", "rrrG", "rrry", "rGry", "ryrr", "Gyrr", "yrrr"};
  std::vector<std::string> states;
  for (size_t k = 0; k < expect.size(); ++k) {
    states.push_back(c.before_step([&](int link) {
      REQUIRE(!queues[k].empty());
      return queues[k][link];
    }));
    c.after_step(0.0, 0.0, 0, 1.0);
  }
  CHECK(states == expect);
  p.pair_choice = false;
  CHECK_THROWS_AS(StaggerController(p, kLaneDropPartners), std::invalid_argument);
}

TEST_CASE("stagger controller: the guard's cycle from the first slow step until the speed is back above release",
          "[unit][stagger]") {
  StaggerController c(controller_params(), kLaneDropPartners);
  auto none = [](int) { return 0; };
  constexpr double kPhaseTol = 1e-12;  // sums of two or three fractions of the cycle
  c.before_step(none);
  CHECK(c.step_cycle_s() == 8.0);
  c.after_step(0.0, 2 * 13.0, 2, 1.0);  // two vehicles at 13 m/s: below 14
  CHECK(c.guarding());
  CHECK(c.stagger().phase() == Approx(1.0 / 8.0).margin(kPhaseTol));  // that step ran under 8 s
  c.before_step(none);
  CHECK(c.step_cycle_s() == 10.0);
  c.after_step(0.0, 3 * 16.0, 3, 1.0);  // 16 m/s: not yet above 17
  CHECK(c.guarding());
  CHECK(c.stagger().phase() == Approx(1.0 / 8.0 + 1.0 / 10.0).margin(kPhaseTol));
  c.before_step(none);
  c.after_step(0.0, 17.5, 1, 1.0);  // above 17: released
  CHECK_FALSE(c.guarding());
  c.before_step(none);
  CHECK(c.step_cycle_s() == 8.0);
  CHECK(c.alinea().cycle_s() == 8.0);  // the gain is 0: ALINEA's cycle never moved
  c.after_step(0.0, 0.0, 0, 1.0);  // nobody past the detectors: nothing slowed
  CHECK_FALSE(c.guarding());
  c.reset();
  CHECK(c.stagger().phase() == 0.0);
}

TEST_CASE("stagger controller: bad partners, offsets and guard cycles are refused", "[unit][stagger]") {
  StaggerParams p = controller_params();
  CHECK_THROWS_AS(StaggerController(p, {1, 0, 3, 4}), std::invalid_argument);  // link 4 of 4
  p.offsets = {0.0, 0.5};
  CHECK_THROWS_WITH(StaggerController(p, kLaneDropPartners), Catch::Contains("2 offsets for a light of 4 links"));
  p = controller_params();
  p.guard_cycle_s = 2.5;  // shorter than the 1 s green and 2 s yellow
  CHECK_THROWS_WITH(StaggerController(p, kLaneDropPartners), Catch::Contains("guard's cycle"));
  p.guard_speed_mps = 0.0;  // no guard: its cycle is never used
  CHECK_NOTHROW(StaggerController(p, kLaneDropPartners));
}
