// Junction situations traced against SUMO (three_way, four_way): each case is where fastsim first parted
// from SUMO in validate-against-sumo, with SUMO's numbers; and the order of vehicles inside the junction.
#include <catch2/catch.hpp>

#include "sim/junctions/approach.hpp"
#include "sim/junctions/crossing_leaders.hpp"
#include "sim/step/phases.hpp"
#include "sim/step/step.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using test::lane_index;
using test::route_index;

// The cases below are situations of validate-against-sumo --map M --demand D --episodes 1 --sigma 0
// --trajectories (ep0) where fastsim first parted from SUMO; the SUMO values are from its link output
// (cases/*.sumo.links.xml), and each blocker was confirmed by removing it through TraCI at that step.
namespace {
World& krauss_sigma0(World& w) {
  for (auto& c : w.cf) c.krauss.sigma = 0.0;
  return w;
}
}  // namespace

TEST_CASE("a main-road left turn announces its window at the internal junction, where minor vehicles yield to it",
          "[unit][priority][krauss]") {
  // four_way 1000, t = 292 (vehicles 74, 75, 85): S_W stands 11.03 m before its stop line and starts
  // (2.6 m/s) while the left turner ahead of it merges on :C_13_0. SUMO's foe of the minor E_W link is
  // the link out of the left turn's first internal lane (:C_8_0, 4.07 m, limit 8 m/s): the window there
  // starts 15.10 m away, reached at min(8.0, the speed after accelerating) = 8.0 m/s in
  // (8.0 - 2.6) / 2.6 = 2.077 s over 11.01 m, then 4.09 m at 8.0 m/s: 2.588 s. (In the episode the
  // right turner ahead on SC_0 held it to 2.6 m/s: 5.28 m/s at 3.12 s, as SUMO's link output shows.)
  // E_W, at its stop line after 27 s of waiting (impatience 0.15), yields to that window.
  auto w = test::empty_world("four_way");
  krauss_sigma0(*w);
  const int s = w->spawn_vehicle(route_index(*w, "S_W"), VehicleKind::Human, lane_index(*w, "SC_0"), 231.77, 0.0);
  w->spawn_vehicle(route_index(*w, "S_W"), VehicleKind::Human, lane_index(*w, ":C_13_0"), 7.70, 5.2);
  const int e = w->spawn_vehicle(route_index(*w, "E_W"), VehicleKind::Human, lane_index(*w, "EC_0"), 242.7, 0.0);
  w->waiting_s[e] = 27.0;
  plan_speeds(*w);
  REQUIRE(w->approach_link[s] >= 0);
  CHECK(w->approach_window_dist_m[s] == Approx(11.03 + 4.07).margin(0.01));
  CHECK(w->approach_arrival_speed_mps[s] == Approx(8.0));
  CHECK(w->approach_arrival_s[s] == Approx(2.588).margin(0.001));
  step(*w);
  CHECK(w->lane[e] == lane_index(*w, "EC_0"));
  // Without the waiting left turner it goes (behind the one merging ahead).
  auto alone = test::empty_world("four_way");
  krauss_sigma0(*alone);
  alone->spawn_vehicle(route_index(*alone, "S_W"), VehicleKind::Human, lane_index(*alone, ":C_13_0"), 7.70, 5.2);
  const int e2 = alone->spawn_vehicle(route_index(*alone, "E_W"), VehicleKind::Human, lane_index(*alone, "EC_0"), 242.7, 0.0);
  alone->waiting_s[e2] = 27.0;
  step(*alone);
  CHECK(alone->lane[e2] == lane_index(*alone, ":C_4_0"));
}

TEST_CASE("a vehicle whose back still hangs over a merging junction lane is a junction leader, as in SUMO",
          "[unit][priority][krauss]") {
  // three_way 2500, t = 39: E_W is 2.11 m into CW_0 at 13.38 m/s, its back 2.89 m over :C_0_0. The
  // minor left turner S_W at its stop line follows it from standstill (SUMO's link leaders count partial
  // occupants): leave speed 2.60 (the step's acceleration), as SUMO announces, not the free 8.0 (SUMO's
  // 8.52 there is that vehicle's speed factor).
  auto w = test::empty_world("three_way");
  krauss_sigma0(*w);
  const int m = w->spawn_vehicle(route_index(*w, "S_W"), VehicleKind::Human, lane_index(*w, "SC_0"), 242.7, 0.0);
  const int a = w->spawn_vehicle(route_index(*w, "E_W"), VehicleKind::Human, lane_index(*w, "CW_0"), 2.11, 13.38);
  w->back_lane[a] = lane_index(*w, ":C_0_0");
  plan_speeds(*w);
  REQUIRE(w->approach_link[m] >= 0);
  CHECK(w->approach_leave_speed_mps[m] == Approx(2.6));
  w->back_lane[a] = -1;  // wholly on CW_0: no junction leader
  plan_speeds(*w);
  CHECK(w->approach_leave_speed_mps[m] == Approx(8.0));
}

TEST_CASE("a right turner whose back hangs over its junction lane is followed until the lanes part, as in SUMO",
          "[unit][priority][krauss]") {
  // four_way 1000, t = 303: E_N has left :C_3_0 (front 1.03 m into CN_0 at 6.08 m/s), its back 5.06 m
  // into :C_3_0, 0.74 m short of where :C_3_0 parts from E_W's :C_4_0 (5.797 m). E_W, 3.52 m before the
  // stop line at 5.89 m/s, follows it over a bumper gap of 3.52 + 5.797 - 0.74 = 8.58 m: 6.08 m/s, as in
  // SUMO (it accelerated to 8.49 before).
  auto w = test::empty_world("four_way");
  krauss_sigma0(*w);
  const int s = w->spawn_vehicle(route_index(*w, "E_W"), VehicleKind::Human, lane_index(*w, "EC_0"), 239.28, 5.89);
  const int r = w->spawn_vehicle(route_index(*w, "E_N"), VehicleKind::Human, lane_index(*w, "CN_0"), 1.03, 6.08);
  w->back_lane[r] = lane_index(*w, ":C_3_0");
  plan_speeds(*w);
  CHECK(w->v_pass_mps[s] == Approx(6.08).margin(0.01));
}

TEST_CASE("a left turn waiting inside goes once the crossing vehicle's back has cleared the crossing point",
          "[unit][priority][krauss]") {
  // four_way 2500, t = 42: N_E waits at its internal junction (:C_2_0, 3.97 m). S_N is 0.28 m into CN_0,
  // its back 9.68 m into :C_7_0, past the crossing point with :C_12_0 (5.6 m) by more than a lane width:
  // SUMO lets N_E go (we had kept its link closed while :C_7_0 was occupied at all). A S_N vehicle whose
  // back is at 7.0 m still keeps it.
  for (const double front_on_cn : {0.28, -2.4}) {
    auto w = test::empty_world("four_way");
    krauss_sigma0(*w);
    const int l = w->spawn_vehicle(route_index(*w, "N_E"), VehicleKind::Human, lane_index(*w, ":C_2_0"), 3.97, 0.0);
    if (front_on_cn > 0.0) {
      const int c = w->spawn_vehicle(route_index(*w, "S_N"), VehicleKind::Human, lane_index(*w, "CN_0"), front_on_cn, 12.1);
      w->back_lane[c] = lane_index(*w, ":C_7_0");
    } else {
      w->spawn_vehicle(route_index(*w, "S_N"), VehicleKind::Human, lane_index(*w, ":C_7_0"), 14.4 + front_on_cn, 12.1);
    }
    step(*w);
    INFO("S_N front " << front_on_cn << " m into CN_0");
    CHECK((w->lane[l] == lane_index(*w, ":C_12_0")) == (front_on_cn > 0.0));
  }
}

TEST_CASE("junction leaders brake an approaching vehicle at most to stopping before its link, as in SUMO",
          "[unit][priority][krauss]") {
  // three_way 1000, t = 70 (vehicles 16, 17, 20): the main-road left turner E_S is 2.27 m before its stop
  // line at 9.87 m/s; W_S turns right ahead of it into the same target (0.91 m into :C_4_0 at 5.55 m/s,
  // its leader 4.93 m into CS_0). SUMO checks link leaders only at links out of internal lanes, each
  // floored by the wait speed at the link before; E_S can still stop before its internal junction
  // (6.34 m ahead, 0.1 m before it: Euler stop speed 4.5 + (6.24 - 4.5) / 2 = 5.37 m/s) and does so,
  // 3.10 m into :C_1_0 at 5.37 m/s as in SUMO (following W_S over its merge gave 1.89 m/s). SUMO's
  // speed is the same with W_S removed (TraCI).
  auto w = test::empty_world("three_way");
  krauss_sigma0(*w);
  const int e = w->spawn_vehicle(route_index(*w, "E_S"), VehicleKind::Human, lane_index(*w, "EC_0"), 240.53, 9.87);
  w->spawn_vehicle(route_index(*w, "W_S"), VehicleKind::Human, lane_index(*w, ":C_4_0"), 0.91, 5.55);
  w->spawn_vehicle(route_index(*w, "W_S"), VehicleKind::Human, lane_index(*w, "CS_0"), 4.93, 5.55);
  step(*w);
  CHECK(w->lane[e] == lane_index(*w, ":C_1_0"));
  CHECK(w->speed_mps[e] == Approx(5.37).margin(0.005));
  CHECK(w->pos_m[e] == Approx(3.10).margin(0.005));
}

TEST_CASE("a vehicle merging inside the junction brakes an approaching one at most to its stop line, as in SUMO",
          "[unit][priority][krauss]") {
  // four_way 1500, t = 185 (vehicles 16, 45): W_S (a minor right turn) is 4.90 m before its stop line at
  // 2.60 m/s; the left turner E_S has just entered :C_5_0 (0.20 m, 0.30 m/s), merging into the same
  // target, its back farther from the merge point than W_S's front. SUMO counts it as a junction leader
  // of W_S's link out of the junction, floored by the wait speed at the stop line: W_S drives up to the
  // line (4.70 m/s, to 242.50 m) and waits there; following over the negative gap stopped it at once.
  auto w = test::empty_world("four_way");
  krauss_sigma0(*w);
  const int m = w->spawn_vehicle(route_index(*w, "W_S"), VehicleKind::Human, lane_index(*w, "WC_0"), 237.80, 2.60);
  const int l = w->spawn_vehicle(route_index(*w, "E_S"), VehicleKind::Human, lane_index(*w, ":C_5_0"), 0.20, 0.30);
  w->back_lane[l] = lane_index(*w, "EC_0");
  step(*w);
  CHECK(w->speed_mps[m] == Approx(4.70).margin(0.005));
  CHECK(w->pos_m[m] == Approx(242.50).margin(0.005));
}

TEST_CASE("inside the junction the vehicle with the right of way leads from its entry, as SUMO's isLeader",
          "[unit][priority]") {
  // four_way: W_N (minor left) and S_N (major straight) entered in the same step and merge into CN. The
  // major one leads (it counts from its junction entry, the minor one from its conflict entry), so the
  // minor one waits behind it even when it is nearer the merge point; and a vehicle whose front has left
  // the junction leads anyone inside.
  auto w = test::empty_world("four_way");
  const int minor = w->spawn_vehicle(route_index(*w, "W_N"), VehicleKind::Human, lane_index(*w, ":C_11_0"), 3.37, 0.0);
  const int major = w->spawn_vehicle(route_index(*w, "S_N"), VehicleKind::Human, lane_index(*w, ":C_7_0"), 0.13, 0.0);
  w->junction_entry_s[minor] = w->conflict_entry_s[minor] = 676.0;
  w->junction_entry_s[major] = w->conflict_entry_s[major] = 676.0;
  CHECK(foe_leads_inside(*w, minor, major, lane_index(*w, ":C_7_0")));
  CHECK_FALSE(foe_leads_inside(*w, major, minor, lane_index(*w, ":C_11_0")));
  // Entered earlier, the minor one leads the major one (which counts from its entry into the junction).
  w->junction_entry_s[minor] = w->conflict_entry_s[minor] = 670.0;
  CHECK(foe_leads_inside(*w, major, minor, lane_index(*w, ":C_11_0")));
  CHECK_FALSE(foe_leads_inside(*w, minor, major, lane_index(*w, ":C_7_0")));
  const int gone = w->spawn_vehicle(route_index(*w, "E_N"), VehicleKind::Human, lane_index(*w, "CN_0"), 1.0, 6.0);
  w->back_lane[gone] = lane_index(*w, ":C_3_0");
  CHECK(foe_leads_inside(*w, major, gone, lane_index(*w, ":C_3_0")));
}

TEST_CASE("a vehicle held inside the junction by a leader waiting over 5 s withdraws its entry, as in SUMO",
          "[unit][priority]") {
  // SUMO's JUNCTION_BLOCKAGE_TIME: W_N (minor) stands on :C_11_0 behind S_N, which leads it inside (same
  // entry step, the right of way) and stands itself. Once S_N has waited over 5 s, W_N withdraws its
  // request and its entry stops counting (SUMO sets its junction entry time to the end of time): it
  // leads nobody inside any more, which breaks a circle of vehicles waiting for each other.
  for (const double leader_waited : {3.0, 6.0}) {
    auto w = test::empty_world("four_way");
    const int minor = w->spawn_vehicle(route_index(*w, "W_N"), VehicleKind::Human, lane_index(*w, ":C_11_0"), 3.37, 0.0);
    const int major = w->spawn_vehicle(route_index(*w, "S_N"), VehicleKind::Human, lane_index(*w, ":C_7_0"), 0.13, 0.0);
    for (const int v : {minor, major}) w->junction_entry_s[v] = w->conflict_entry_s[v] = 676.0;
    w->waiting_s[major] = leader_waited;
    plan_speeds(*w);
    decide_junctions(*w);
    INFO("leader waited " << leader_waited << " s");
    CHECK(w->entry_yielded[minor] == (leader_waited > 5.0 ? 1 : 0));
    CHECK(w->entry_yielded[major] == 0);
    const int straight = w->spawn_vehicle(route_index(*w, "E_W"), VehicleKind::Human, lane_index(*w, ":C_4_0"), 1.0, 0.0);
    w->junction_entry_s[straight] = w->conflict_entry_s[straight] = 680.0;
    // E_W entered later and is minor as W_N: W_N leads it only while its entry counts.
    CHECK(foe_leads_inside(*w, straight, minor, lane_index(*w, ":C_11_0")) == (leader_waited <= 5.0));
  }
}

TEST_CASE("a vehicle that withdrew its entry still holds those behind it where the merging lanes overlap",
          "[unit][priority]") {
  // three_way: S_W (minor left) stands on :C_3_0 with its entry withdrawn (a leader waited over 5 s), its
  // front 3.77 m before the merge point with E_W's :C_0_0, where the two lanes already overlap. E_W,
  // inside on :C_0_0 7.4 m before the merge, must not run into it (the soak's collision); with S_W still
  // short of the overlap (front 1 m into its lane), E_W goes by SUMO's order (S_W leads nobody).
  for (const double sw_front : {10.425, 1.0}) {
    auto w = test::empty_world("three_way");
    krauss_sigma0(*w);
    const int sw = w->spawn_vehicle(route_index(*w, "S_W"), VehicleKind::Human, lane_index(*w, ":C_3_0"), sw_front, 0.0);
    const int ew = w->spawn_vehicle(route_index(*w, "E_W"), VehicleKind::Human, lane_index(*w, ":C_0_0"), 7.0, 7.3);
    w->junction_entry_s[sw] = w->conflict_entry_s[sw] = 751.0;
    w->entry_yielded[sw] = 1;
    w->junction_entry_s[ew] = w->conflict_entry_s[ew] = 767.0;
    plan_speeds(*w);
    INFO("S_W front " << sw_front << " m into :C_3_0");
    CHECK((w->v_pass_mps[ew] < 1.0) == (sw_front > 5.0));
  }
}
