// Lane changing on scripted scenes of the on_ramp map: assertiveness, speed gain, strategic changes
// before the dead-end acceleration lane, and lane-change commands (IDM: the reference trajectories are
// SUMO's IDM runs of the same scenes); and a commanded cut-in at the lane drop's zipper (Krauss).
#include <catch2/catch.hpp>
#include <cmath>

#include "sim/models/car_following.hpp"
#include "sim/step/step.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using test::lane_index;
using test::route_index;

TEST_CASE("a conservative AV rejects a merge gap an assertive driver takes", "[scenario][lane_change]") {
  for (VehicleKind kind : {VehicleKind::Human, VehicleKind::ConservativeAv}) {
    auto w = test::empty_world("on_ramp", test::idm_config());
    // Follower on the target lane 30 m (net of minGap) behind the merger's back, both at 20 m/s:
    // more than the follower's secure gap (~22 m after one step), less than ten times it.
    const int ego = w->spawn_vehicle(route_index(*w, "ramp"), kind, lane_index(*w, "merge_0"), 100.0, 20.0);
    w->spawn_vehicle(route_index(*w, "freeway"), VehicleKind::Human, lane_index(*w, "merge_1"),
                     100.0 - 5.0 - 2.5 - 30.0, 20.0);
    step(*w);
    if (kind == VehicleKind::Human)
      CHECK(w->lane[ego] == lane_index(*w, "merge_1"));
    else
      CHECK(w->lane[ego] == lane_index(*w, "merge_0"));
  }
}

TEST_CASE("speed-gain changes vanish with lcSpeedGain 0", "[scenario][lane_change]") {
  for (VehicleKind kind : {VehicleKind::Human, VehicleKind::ConservativeAv}) {
    auto w = test::empty_world("on_ramp", test::idm_config());
    const int route = route_index(*w, "freeway");
    const int slow = w->spawn_vehicle(route, VehicleKind::Human, lane_index(*w, "main_in_0"), 120.0, 5.0);
    set_speed_cap(*w, slow, 5.0);
    const int ego = w->spawn_vehicle(route, kind, lane_index(*w, "main_in_0"), 40.0, 15.0);
    bool went_left = false;
    for (int t = 0; t < 12 && w->alive[ego]; ++t) {
      step(*w);
      went_left |= w->lane[ego] == lane_index(*w, "main_in_1");
    }
    CHECK(went_left == (kind == VehicleKind::Human));
    CHECK(w->stats.collisions == 0);
  }
}

TEST_CASE("a ramp vehicle changes lane before the acceleration lane ends", "[scenario][lane_change]") {
  auto w = test::empty_world("on_ramp", test::idm_config());
  const int acc = lane_index(*w, "merge_0");
  const int merge_edge = w->net.edge_index("merge");
  const int ego = w->spawn_vehicle(route_index(*w, "ramp"), VehicleKind::Human, lane_index(*w, "ramp_0"), 10.0, 15.0);
  double first_pos_on_merge = -1.0, max_pos_on_acc = 0.0;
  int lane_after = -1;
  while (w->alive[ego] && w->time_s < 120.0) {
    step(*w);
    if (!w->alive[ego]) break;
    if (w->net.lanes[w->lane[ego]].edge != merge_edge) continue;
    if (first_pos_on_merge < 0.0) first_pos_on_merge = w->pos_m[ego];
    if (w->lane[ego] == acc) max_pos_on_acc = std::max(max_pos_on_acc, w->pos_m[ego]);
    lane_after = w->lane[ego];
  }
  // The change is urgent at once on a 266 m acceleration lane: made in the first steps on it.
  CHECK(first_pos_on_merge >= 0.0);
  CHECK(max_pos_on_acc < 0.5 * w->net.lanes[acc].length_m);
  CHECK(lane_after != acc);
  CHECK(w->trips.exit_s[0] > 0.0);
  CHECK(w->stats.dead_end_overruns == 0);
}

// Reference trajectories from SUMO 1.15 (IDM, same net, same scene scripted with TraCI: followers held
// by setSpeed, lane-change mode 0 for the column), FCD precision 0.01.
constexpr double kSumoFcdTolerance = 0.011;  // SUMO prints 2 decimals; ours agree to rounding

TEST_CASE("a blocked merger stops short of the dead end where SUMO does and waits", "[scenario][lane_change]") {
  auto w = test::empty_world("on_ramp", test::idm_config());
  const int target = lane_index(*w, "merge_1");
  const int route = route_index(*w, "freeway");
  // A standing column on the target lane (vehicles 7.5 m apart, held by speed caps of 0; as in the SUMO
  // run they make no lane changes of their own: SUMO's laneChangeMode 0, our policy_controlled flag).
  for (double pos = 7.0; pos < w->net.lanes[target].length_m; pos += 7.5) {
    const int c = w->spawn_vehicle(route, VehicleKind::Human, target, pos, 0.0);
    set_speed_cap(*w, c, 0.0);
    w->policy_controlled[c] = 1;
  }
  const int acc = lane_index(*w, "merge_0");
  const int ego = w->spawn_vehicle(route_index(*w, "ramp"), VehicleKind::Human, acc, 150.0, 15.0);
  // SUMO: it cannot overtake the column in the time left (LC2013 informLeader), so it falls in behind
  // a standing car at full braking: 15.08, 11.10, 6.60, 2.10, 0 m/s and waits at 248.85 m.
  const double sumo_speed[] = {16.75, 14.80, 16.10, 16.32, 15.08, 11.10, 6.60, 2.10, 0.0};
  for (double v_ref : sumo_speed) {
    step(*w);
    CHECK(w->speed_mps[ego] == Approx(v_ref).margin(kSumoFcdTolerance));
  }
  for (int t = 0; t < 50; ++t) step(*w);
  CHECK(w->lane[ego] == acc);
  CHECK(w->speed_mps[ego] < 0.1);
  CHECK(w->pos_m[ego] == Approx(248.85).margin(kSumoFcdTolerance));
  CHECK(w->stats.dead_end_overruns == 0);
  CHECK(w->stats.collisions == 0);
}

TEST_CASE("a merger into a moving stream changes where and when SUMO does", "[scenario][lane_change]") {
  auto w = test::empty_world("on_ramp", test::idm_config());
  const int m1 = lane_index(*w, "merge_1"), in0 = lane_index(*w, "main_in_0");
  const int route = route_index(*w, "freeway");
  // A platoon at 8 m/s, 16 m apart, on the target lane and upstream of it; its head is held at 8 m/s.
  int head = -1;
  for (int p = 250; p >= 0; p -= 16) {
    const int s = w->spawn_vehicle(route, VehicleKind::Human, m1, p, 8.0);
    if (head < 0) head = s;
  }
  for (int p = 270; p >= 0; p -= 16) w->spawn_vehicle(route, VehicleKind::Human, in0, p, 8.0);
  set_speed_cap(*w, head, 8.0);
  const int ego = w->spawn_vehicle(route_index(*w, "ramp"), VehicleKind::Human, lane_index(*w, "merge_0"), 20.0, 15.0);
  // SUMO: negotiates along the lane (overtaking, falling behind), changes in step 7 at 131.85 m.
  const double sumo_pos[] = {37.20, 52.45, 69.83, 85.27, 102.74, 118.27, 131.85, 145.80};
  for (int t = 0; t < 8; ++t) {
    step(*w);
    CHECK(w->pos_m[ego] == Approx(sumo_pos[t]).margin(kSumoFcdTolerance));
    CHECK(w->lane[ego] == (t < 6 ? lane_index(*w, "merge_0") : m1));
  }
  CHECK(w->stats.collisions == 0);
}

TEST_CASE("a lane-change command is executed when safe and expires otherwise", "[scenario][lane_change]") {
  auto w = test::empty_world("on_ramp", test::idm_config());
  const int route = route_index(*w, "freeway");
  const int l0 = lane_index(*w, "main_in_0"), l1 = lane_index(*w, "main_in_1");
  const int free_ego = w->spawn_vehicle(route, VehicleKind::Av, l0, 50.0, 20.0);
  request_lane_change(*w, free_ego, +1, 5.0);
  // A second AV with a vehicle right beside it on the target lane, moving at the same speed.
  const int boxed = w->spawn_vehicle(route, VehicleKind::Av, l0, 150.0, 20.0);
  const int beside = w->spawn_vehicle(route, VehicleKind::Human, l1, 151.0, 20.0);
  set_speed_cap(*w, beside, 20.0);
  set_speed_cap(*w, boxed, 20.0);
  w->policy_controlled[boxed] = 1;  // no speed gain or keep right of its own
  request_lane_change(*w, boxed, +1, 3.0);
  step(*w);
  CHECK(w->lane[free_ego] == l1);
  CHECK(w->lc_request_dir[free_ego] == 0);
  CHECK(w->lane[boxed] == l0);
  for (int t = 0; t < 4; ++t) step(*w);
  CHECK(w->lane[boxed] == l0);
  CHECK(w->lc_request_dir[boxed] == 0);  // expired after 3 s
}

TEST_CASE("on the lane drop drivers keep their lane (SUMO laneChangeMode 0); commands still change it",
          "[scenario][lane_change]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  REQUIRE_FALSE(m.map.scenario.own_lane_changes);  // Flow's bottleneck: every vehicle has mode 0
  Scenario with_own_changes = m.map.scenario;
  with_own_changes.own_lane_changes = true;
  const Scenario* both[] = {&m.map.scenario, &with_own_changes};
  for (const Scenario* sc : both) {
    World w(m.map.net, *sc, m.routes, test::idm_config());
    const int l0 = test::lane_index(w, "2_0"), l2 = test::lane_index(w, "2_2"), l3 = test::lane_index(w, "2_3");
    // A fast driver behind a slow one on the right lane: LC2013 overtakes it on the left.
    const int slow = w.spawn_vehicle(0, VehicleKind::Human, l0, 150.0, 5.0);
    set_speed_cap(w, slow, 5.0);
    const int ego = w.spawn_vehicle(0, VehicleKind::Human, l0, 60.0, 15.0);
    const int av = w.spawn_vehicle(0, VehicleKind::Av, l2, 100.0, 15.0);
    request_lane_change(w, av, +1, 5.0);
    bool went_left = false;
    for (int t = 0; t < 12; ++t) {
      step(w);
      if (t == 0) CHECK(w.lane[av] == l3);
      went_left |= w.lane[ego] != l0;
    }
    CHECK(went_left == sc->own_lane_changes);
    CHECK(w.stats.collisions == 0);
  }
}

TEST_CASE("a conservative AV's requested change is judged with the default driver's lcAssertive",
          "[scenario][lane_change]") {
  // SPEC 5: the policy's lane request is the controller's command. The gap of the first test (30 m
  // behind, between the follower's secure gap and ten times it): the conservative AV refuses it on its
  // own and takes it when the policy requests the change, on the freeway and at the ramp's merge.
  struct Scene {
    const char* route;
    const char* from;
    const char* to;
  };
  for (const Scene sc : {Scene{"freeway", "main_in_0", "main_in_1"}, Scene{"ramp", "merge_0", "merge_1"}})
    for (bool requested : {false, true}) {
      INFO(sc.from << (requested ? " with" : " without") << " a request");
      auto w = test::empty_world("on_ramp", test::idm_config());
      const int ego =
          w->spawn_vehicle(route_index(*w, sc.route), VehicleKind::ConservativeAv, lane_index(*w, sc.from), 100.0, 20.0);
      w->spawn_vehicle(route_index(*w, "freeway"), VehicleKind::Human, lane_index(*w, sc.to), 100.0 - 5.0 - 2.5 - 30.0,
                       20.0);
      w->policy_controlled[ego] = 1;
      if (requested) request_lane_change(*w, ego, +1, 5.0);
      step(*w);
      CHECK(w->lane[ego] == lane_index(*w, requested ? sc.to : sc.from));
      CHECK(w->stats.collisions == 0);
    }
}

TEST_CASE("a commanded change is refused behind a leader that a zipper foe makes brake hard", "[scenario][lane_change]") {
  // The lane drop's 3_2/3_3 zipper as an evaluation episode had it (2500 veh/h, t=976). A driver inside
  // the junction from 3_2 crawls (capped: the queue ahead on 4_1 in the episode), the foe on 3_3 creeps
  // 6 m before the zipper, the leader on 3_2 comes at 9 m/s, the AV on 3_1 is commanded to the left.
  // Step 1: the foe's announced arrival (8.6 s) is outside the leader's window, the leader keeps its
  // speed and the AV ends the move 0.3 m of net gap behind it. Step 2: the foe is in the window and the
  // leader, able to brake behind the nearer foe, yields at zipper_speed's decel/emergency-decel blend
  // (9.3 -> 1.2 m/s). Judged against the leader's comfortable decel the cut-in passes and the AV runs
  // into it; judged against its emergency decel (a commanded change behind a zipper approach) it waits.
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  World w(m.map.net, m.map.scenario, m.routes, SimConfig{});
  const int inside = w.spawn_vehicle(0, VehicleKind::Human, test::lane_index(w, ":4_0_2"), 2.2, 0.6);
  set_speed_cap(w, inside, 1.0);
  w.spawn_vehicle(0, VehicleKind::Human, test::lane_index(w, "3_3"), 134.0, 0.3);
  const int lead = w.spawn_vehicle(0, VehicleKind::Human, test::lane_index(w, "3_2"), 120.0, 9.0);
  const int av = w.spawn_vehicle(0, VehicleKind::Av, test::lane_index(w, "3_1"), 117.0, 2.0);
  w.policy_controlled[av] = 1;
  request_lane_change(w, av, +1, 5.0);
  step(w);
  CHECK(w.lane[av] == test::lane_index(w, "3_1"));
  step(w);
  REQUIRE(w.speed_mps[lead] < 2.0);  // the scene holds: the zipper braked the leader hard
  for (int t = 0; t < 3; ++t) step(w);
  CHECK(w.stats.collisions == 0);
}

TEST_CASE("a commanded change in front of a zipper leaves its follower room for the changer's emergency brake",
          "[scenario][lane_change]") {
  // zipper_speed may brake a vehicle within the zipper's visibility (100 m) at up to its emergency decel;
  // a commanded change that lands there must leave its new follower the secure gap for that (SUMO 1.15
  // judges the comfortable decel, and a policy that cut in before the lane drop's zipper collided with its
  // follower). The follower's net gap lies between its secure gap against the changer's comfortable decel
  // and against its emergency decel: after the step's 10 m of driving (changes come after the move), refused
  // 70 m before the 3_2 / 3_3 zipper, taken 110 m before it and on edge 2 (no zipper ahead). Both drive
  // capped at 10 m/s, so the gaps stay as placed.
  struct Scene {
    const char* from;
    const char* to;
    double pos_m;
    bool taken;
  };
  for (const Scene sc : {Scene{"3_1", "3_2", 60.0, false}, Scene{"3_1", "3_2", 20.0, true},
                         Scene{"2_1", "2_2", 60.0, true}}) {
    INFO(sc.from << " -> " << sc.to << " at " << sc.pos_m << " m");
    SimConfig krauss;  // Krauss: its secure gap grows with the leader's decel (IDM's does not)
    krauss.sigma = 0.0;  // no dawdling
    auto w = test::empty_world("lane_drop", krauss);
    const double v = 10.0;
    REQUIRE(std::abs(w->net.lanes[lane_index(*w, sc.to)].length_m - sc.pos_m - v - w->cfg.zipper_visibility_m) > 5.0);
    const int av = w->spawn_vehicle(0, VehicleKind::Av, lane_index(*w, sc.from), sc.pos_m, v);
    const VehicleType& t = w->type_of(av);
    const double dt = w->cfg.step_length_s;
    const double comfortable = cf_secure_gap(w->cf_of(av), v, v, t.decel_mps2, dt);
    const double emergency = cf_secure_gap(w->cf_of(av), v, v, t.emergency_decel_mps2, dt);
    REQUIRE(emergency > comfortable + 2.0);  // room for a gap between the two
    const double net = 0.5 * (comfortable + emergency);
    const int follower = w->spawn_vehicle(0, VehicleKind::Human, lane_index(*w, sc.to),
                                          sc.pos_m - w->length_m[av] - w->type_of(av).min_gap_m - net, v);
    // The follower's own model gives the same secure gaps (the check uses the follower's parameters).
    REQUIRE(w->type_of(follower).min_gap_m == w->type_of(av).min_gap_m);
    REQUIRE(cf_secure_gap(w->cf_of(follower), v, v, t.decel_mps2, dt) == Approx(comfortable));
    REQUIRE(cf_secure_gap(w->cf_of(follower), v, v, t.emergency_decel_mps2, dt) == Approx(emergency));
    set_speed_cap(*w, av, v);
    set_speed_cap(*w, follower, v);
    w->policy_controlled[av] = 1;
    request_lane_change(*w, av, +1, 5.0);
    step(*w);
    REQUIRE(w->speed_mps[av] == Approx(v));
    REQUIRE(w->speed_mps[follower] == Approx(v));
    CHECK(w->lane[av] == lane_index(*w, sc.taken ? sc.to : sc.from));
  }
}
