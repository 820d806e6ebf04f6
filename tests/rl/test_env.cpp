// The RL environment on hand-built scenes: features, masks, slots, actions, reward; vectorised envs.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "rl/av_hold_rule.hpp"
#include "rl/av_merge_rule.hpp"
#include "rl/av_rules.hpp"
#include "rl/av_stagger_rule.hpp"
#include "rl/av_yield_rule.hpp"
#include "rl/vec_env.hpp"
#include "sim/step/step.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::rl;

namespace {

constexpr float kFeatTol = 1e-5f;  // features are float32 of double arithmetic

// An env on lane_drop whose episode brings (almost) no vehicles: scenes are spawned by hand.
EnvConfig quiet_config(double range_m = 100.0) {
  EnvConfig cfg;
  cfg.split = EpisodeSplit::Eval;
  cfg.eval_condition_vph = 1e-9;
  cfg.obs_range_m = range_m;
  cfg.av_share = 1.0;
  return cfg;
}

// The AV slot holding world vehicle `vehicle`, -1 if none.
int slot_of(const Env& env, int vehicle) {
  for (int s = 0; s < env.N(); ++s)
    if (env.slot_vehicle(s) == vehicle) return s;
  return -1;
}

struct Scene {
  explicit Scene(double range_m)
      : env(test::loaded_map("lane_drop").map, test::loaded_map("lane_drop").routes, quiet_config(range_m)) {
    World& w = env.world();
    const int route = 0;
    auto put = [&](const char* lane, double pos, VehicleKind k) {
      const int s = w.spawn_vehicle(route, k, test::lane_index(w, lane), pos, 0.0);
      set_speed_cap(w, s, 0.0);  // hold the scene still
      return s;
    };
    // Edge 4 is 280 m long on a 240 m shape (570..810): positions scale by 6/7 onto it.
    av1 = put("4_0", 50.0, VehicleKind::Av);      // (612.86, -1.6), in the zone
    hv1 = put("4_0", 110.0, VehicleKind::Human);  // (664.29, -1.6): 51.4 m ahead of av1
    av2 = put("4_1", 120.0, VehicleKind::Av);     // (672.86, 1.6): 60.1 m from av1
    hv2 = put("2_0", 100.0, VehicleKind::Human);  // far upstream
    av3 = put("2_1", 100.0, VehicleKind::Av);     // outside the zones (edges 3, 4 and the start of 5)
    std::vector<int32_t> none(env.N(), -1);
    env.step(none.data());
    buffers = std::make_unique<BatchBuffers>(1, env.C(), env.N());
    env.observe(buffers->view().at(0));
  }
  int row_of(int slot) const {
    for (int r = 0; r < env.C(); ++r) {
      const float* f = &buffers->features[r * kFeatures];
      const Point p = env.world().net.position_at(env.world().lane[slot], env.world().pos_m[slot]);
      if (buffers->state_mask[r] > 0 && std::fabs(f[0] * 985.0 - p.x) < 1e-3 &&
          std::fabs(f[1] * 16.0 - 8.0 - p.y) < 1e-3)
        return r;
    }
    return -1;
  }
  Env env;
  int av1, hv1, av2, hv2, av3;
  std::unique_ptr<BatchBuffers> buffers;
};

}  // namespace

TEST_CASE("features of a hand-built scene", "[unit][env]") {
  Scene s(100.0);
  const BatchBuffers& b = *s.buffers;
  int present = 0;
  for (float m : b.state_mask) present += m > 0;
  CHECK(present == 5);
  const int r1 = s.row_of(s.av1);
  REQUIRE(r1 >= 0);
  const float* f = &b.features[r1 * kFeatures];
  CHECK(f[0] == Approx((570.0 + 50.0 * 6.0 / 7.0) / 985.0).margin(kFeatTol));  // x by the box [0, 985]
  CHECK(f[1] == Approx((-1.6 + 8.0) / 16.0).margin(kFeatTol));                  // y by [-8, 8]
  CHECK(f[2] == Approx(0.0).margin(kFeatTol));                   // heading east: sin 0, cos 1
  CHECK(f[3] == Approx(1.0).margin(kFeatTol));
  CHECK(f[4] == Approx(0.0).margin(kFeatTol));          // standing
  CHECK(f[5] == 0.0f);                                  // no turn signal
  CHECK(f[6] == 1.0f);                                  // activated AV
  CHECK(f[7] == Approx(1.0 / 300.0).margin(kFeatTol));  // 1 s since entering, / 300
  CHECK(b.features[s.row_of(s.hv1) * kFeatures + 6] == -1.0f);
  CHECK(b.features[s.row_of(s.hv1) * kFeatures + 7] == -1.0f);
  CHECK(b.features[s.row_of(s.av3) * kFeatures + 6] == 0.0f);  // AV outside the zone: not activated
}

TEST_CASE("AV slots, observation masks at 100 m and 50 m, action masks", "[unit][env]") {
  for (double range : {100.0, 50.0}) {
    Scene s(range);
    const BatchBuffers& b = *s.buffers;
    const int C = s.env.C();
    int active = 0;
    for (float m : b.av_mask) active += m > 0;
    CHECK(active == 2);              // av1 and av2; av3 is outside the zones
    const int slot1 = 0, slot2 = 1;  // lane order: 4_0 before 4_1
    REQUIRE(s.env.slot_vehicle(slot1) == s.av1);
    REQUIRE(s.env.slot_vehicle(slot2) == s.av2);
    const float* see1 = &b.obs_mask[slot1 * C];
    const float* see2 = &b.obs_mask[slot2 * C];
    CHECK(see1[s.row_of(s.av1)] == 1.0f);  // sees itself
    CHECK(see1[s.row_of(s.hv1)] == (range >= 51.5 ? 1.0f : 0.0f));
    CHECK(see1[s.row_of(s.av2)] == (range >= 60.1 ? 1.0f : 0.0f));
    CHECK(see1[s.row_of(s.hv2)] == 0.0f);
    CHECK(see2[s.row_of(s.hv1)] == 1.0f);  // 9.2 m
    // Action masks: 4_0 has no lane to its right, 4_1 none to its left; speeds always allowed.
    const float* am1 = &b.action_mask[slot1 * kActions];
    const float* am2 = &b.action_mask[slot2 * kActions];
    CHECK(am1[kActionLeft] == 1.0f);
    CHECK(am1[kActionRight] == 0.0f);
    CHECK(am2[kActionLeft] == 0.0f);
    CHECK(am2[kActionRight] == 1.0f);
    for (int a = kFirstSpeedAction; a < kActions; ++a) CHECK(am1[a] == 1.0f);
    for (int k = 2; k < s.env.N(); ++k) CHECK(b.av_mask[k] == 0.0f);
  }
}

TEST_CASE("a speed action of 0 stops an AV comfortably", "[scenario][env]") {
  Env env(test::loaded_map("lane_drop").map, test::loaded_map("lane_drop").routes, quiet_config());
  World& w = env.world();
  const int av = w.spawn_vehicle(0, VehicleKind::Av, test::lane_index(w, "4_0"), 20.0, 20.0);
  std::vector<int32_t> actions(env.N(), -1);
  env.step(actions.data());  // activates it
  REQUIRE(env.slot_vehicle(0) == av);
  actions[0] = kFirstSpeedAction;  // target speed 0
  double v = w.speed_mps[av];
  for (int t = 0; t < 12; ++t) {
    env.step(actions.data());
    REQUIRE(w.speed_mps[av] >= v - w.type_of(av).decel_mps2 - 1e-9);  // never harder than decel
    v = w.speed_mps[av];
  }
  CHECK(v == 0.0);
  CHECK(w.stats.collisions == 0);
}

TEST_CASE("speed actions: fractions of the lane's limit, or of the driver's own allowed speed", "[unit][env]") {
  for (SpeedReference ref : {SpeedReference::Limit, SpeedReference::Driver}) {
    EnvConfig cfg = quiet_config();
    cfg.speed_reference = ref;
    Env env(test::loaded_map("lane_drop").map, test::loaded_map("lane_drop").routes, cfg);
    World& w = env.world();
    constexpr double kFastDriver = 1.2;  // speedFactor: 20 % above the limit, as a tenth of drivers are
    const int av = w.spawn_vehicle(0, VehicleKind::Av, test::lane_index(w, "4_0"), 20.0, 20.0, kFastDriver);
    std::vector<int32_t> actions(env.N(), -1);
    env.step(actions.data());  // activates it
    REQUIRE(env.slot_vehicle(0) == av);
    const double limit = w.net.lanes[w.lane[av]].speed_mps;
    actions[0] = kFirstSpeedAction + 2;  // 0.66
    env.step(actions.data());
    const double own = ref == SpeedReference::Driver ? kFastDriver : 1.0;
    CHECK(w.speed_cap_mps[av] == Approx(0.66 * limit * own));
    actions[0] = kFullSpeedAction;
    env.step(actions.data());
    if (ref == SpeedReference::Driver)
      CHECK(w.speed_cap_mps[av] == kNoCap);  // full speed: the driver's own, as without control
    else
      CHECK(w.speed_cap_mps[av] == Approx(limit));  // a fast driver is slowed to the limit
  }
}

TEST_CASE("a lane action changes lane when a gap exists and expires otherwise", "[scenario][env]") {
  Env env(test::loaded_map("lane_drop").map, test::loaded_map("lane_drop").routes, quiet_config());
  World& w = env.world();
  const int av = w.spawn_vehicle(0, VehicleKind::Av, test::lane_index(w, "4_0"), 20.0, 10.0);
  std::vector<int32_t> actions(env.N(), -1);
  env.step(actions.data());
  actions[0] = kActionLeft;
  env.step(actions.data());
  CHECK(w.lane[av] == test::lane_index(w, "4_1"));

  Env boxed_env(test::loaded_map("lane_drop").map, test::loaded_map("lane_drop").routes, quiet_config());
  World& b = boxed_env.world();
  const int ego = b.spawn_vehicle(0, VehicleKind::Av, test::lane_index(b, "4_0"), 20.0, 10.0);
  const int beside = b.spawn_vehicle(0, VehicleKind::Human, test::lane_index(b, "4_1"), 21.0, 10.0);
  set_speed_cap(b, beside, 10.0);
  std::vector<int32_t> act(boxed_env.N(), -1);
  boxed_env.step(act.data());
  set_speed_cap(b, ego, 10.0);  // side by side at the same speed: the left lane stays blocked
  act[0] = kActionLeft;
  boxed_env.step(act.data());
  act[0] = -1;
  for (int t = 0; t < 6; ++t) {
    CHECK(b.lane[ego] == test::lane_index(b, "4_0"));
    boxed_env.step(act.data());
  }
  CHECK(b.lc_request_dir[ego] == 0);  // the 5 s request expired
}

TEST_CASE("reward in both forms for a scripted release", "[unit][env]") {
  for (RewardForm form : {RewardForm::PerVehicle, RewardForm::Paper}) {
    EnvConfig cfg = quiet_config();
    cfg.reward_form = form;
    Env env(test::loaded_map("on_ramp").map, test::loaded_map("on_ramp").routes, cfg);
    World& w = env.world();
    // Two vehicles leave the two exit lanes within the first second; scheduled at t = 0, so tau = 1 s.
    for (const char* lane : {"main_out_0", "main_out_1"})
      w.spawn_vehicle(0, VehicleKind::Human, test::lane_index(w, lane), 290.0, 27.0);
    std::vector<int32_t> actions(env.N(), -1);
    const StepResult r = env.step(actions.data());
    REQUIRE(r.released == 2);
    if (form == RewardForm::PerVehicle)
      CHECK(r.reward == Approx(2 * (1.0 + 1.0 / 300.0)));
    else
      CHECK(r.reward == Approx(1.0 + 2.0 / 300.0));
    const StepResult none = env.step(actions.data());
    CHECK(none.released == 0);
    CHECK(none.reward == 0.0);
  }
}

TEST_CASE("episodes end by truncation and the env moves on to its next episode", "[scenario][env]") {
  EnvConfig cfg;
  cfg.episodes.duration_s = 30.0;
  VecEnv venv(test::loaded_map("on_ramp").map, test::loaded_map("on_ramp").routes, cfg, 2);
  BatchBuffers obs(2, venv.C(), venv.N()), fin(2, venv.C(), venv.N());
  std::vector<int32_t> actions(2 * venv.N(), -1);
  std::vector<float> rewards(2);
  std::vector<uint8_t> trunc(2);
  const EpisodeId first = venv.env(1).episode();
  CHECK(first.index == 1);
  for (int t = 0; t < 30; ++t) {
    const BatchView fv = fin.view();
    venv.step(actions.data(), rewards.data(), trunc.data(), obs.view(), &fv);
    CHECK(trunc[1] == (t == 29 ? 1 : 0));
  }
  CHECK(venv.env(1).episode().index == 3);  // env 1 of 2 takes episodes 1, 3, 5, ...
  CHECK(venv.env(1).world().time_s == 0.0);
}

TEST_CASE("vectorised envs are bit-identical with 1 and 2 threads", "[property][env][determinism]") {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    EnvConfig cfg;
    VecEnv venv(test::loaded_map("lane_drop").map, test::loaded_map("lane_drop").routes, cfg, 4);
    BatchBuffers obs(4, venv.C(), venv.N());
    std::vector<int32_t> actions(4 * venv.N(), -1);
    std::vector<float> rewards(4), total(4, 0.0f);
    std::vector<uint8_t> trunc(4);
    for (int t = 0; t < 200; ++t) {
      // A fixed action pattern: slow every third AV to 0.66 of the limit.
      for (int k = 0; k < 4 * venv.N(); ++k) actions[k] = obs.av_mask[k] > 0 && k % 3 == 0 ? kFirstSpeedAction + 2 : -1;
      venv.step(actions.data(), rewards.data(), trunc.data(), obs.view());
      for (int b = 0; b < 4; ++b) total[b] += rewards[b];
    }
    std::vector<uint64_t> h;
    for (int b = 0; b < 4; ++b) h.push_back(test::state_hash(venv.env(b).world()));
    return std::make_pair(h, obs.features);
  };
  const auto one = run(1), two = run(2);
  CHECK(one.first == two.first);
  CHECK(one.second == two.second);
}

TEST_CASE("action masks forbid changes off the route", "[unit][env]") {
  Env env(test::loaded_map("on_ramp").map, test::loaded_map("on_ramp").routes, quiet_config());
  World& w = env.world();
  // A freeway AV on the right freeway lane of the merge section: its right neighbour is the
  // acceleration lane (a dead end for every route), its left neighbour continues.
  const int fw =
      w.spawn_vehicle(test::route_index(w, "freeway"), VehicleKind::Av, test::lane_index(w, "merge_1"), 60.0, 0.0);
  set_speed_cap(w, fw, 0.0);
  // A ramp AV on the acceleration lane: left is its way back to the route, right does not exist.
  const int rp =
      w.spawn_vehicle(test::route_index(w, "ramp"), VehicleKind::Av, test::lane_index(w, "merge_0"), 30.0, 0.0);
  set_speed_cap(w, rp, 0.0);
  std::vector<int32_t> none(env.N(), -1);
  env.step(none.data());
  BatchBuffers b(1, env.C(), env.N());
  env.observe(b.view().at(0));
  const int slot_fw = slot_of(env, fw), slot_rp = slot_of(env, rp);
  REQUIRE(slot_fw >= 0);
  REQUIRE(slot_rp >= 0);
  CHECK(b.action_mask[slot_fw * kActions + kActionRight] == 0.0f);
  CHECK(b.action_mask[slot_fw * kActions + kActionLeft] == 1.0f);
  CHECK(b.action_mask[slot_rp * kActions + kActionLeft] == 1.0f);
  CHECK(b.action_mask[slot_rp * kActions + kActionRight] == 0.0f);
  std::vector<int32_t> bad(env.N(), -1);
  bad[slot_fw] = kActionRight;
  CHECK_THROWS(env.step(bad.data()));  // a masked action is a caller bug, not silently ignored
}

TEST_CASE("the AV hold rule: AVs on the hold edge stop while the density edge is dense, with hysteresis",
          "[unit][env]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  Env env(m.map, m.routes, quiet_config());
  World& w = env.world();
  // Edge 4: 2 lanes x 280 m. 12 vehicles cover 12 x 7.5 / 560 = 0.161 of it.
  const int av = w.spawn_vehicle(0, VehicleKind::Av, test::lane_index(w, "3_0"), 60.0, 0.0);
  set_speed_cap(w, av, 0.0);
  std::vector<int> on_edge4;
  for (int k = 0; k < 12; ++k) {
    on_edge4.push_back(w.spawn_vehicle(0, VehicleKind::Human, test::lane_index(w, k % 2 ? "4_1" : "4_0"),
                                       20.0 + 20.0 * (k / 2), 0.0));
    set_speed_cap(w, on_edge4.back(), 0.0);
  }
  std::vector<int32_t> none(env.N(), -1);
  env.step(none.data());  // activates the AV
  REQUIRE(env.slot_vehicle(0) == av);
  std::vector<int32_t> a(env.N(), -1);
  AvHoldRule below(m.map, {"3", "4", 0.17, 0.10});
  below.act(env, a.data());
  CHECK(a[0] == kFullSpeedAction);  // 0.161 < on
  AvHoldRule rule(m.map, {"3", "4", 0.15, 0.10});
  rule.act(env, a.data());
  CHECK(a[0] == kFirstSpeedAction);  // 0.161 > on: hold
  for (int k = 0; k < 4; ++k) w.remove_vehicle(on_edge4[k]);
  rule.act(env, a.data());  // 8 vehicles: 0.107, between off and on: still holding
  CHECK(a[0] == kFirstSpeedAction);
  for (int k = 4; k < 6; ++k) w.remove_vehicle(on_edge4[k]);
  rule.act(env, a.data());  // 6 vehicles: 0.080 < off: drive on
  CHECK(a[0] == kFullSpeedAction);
  CHECK_THROWS_WITH(AvHoldRule(m.map, {"9", "4", 0.2, 0.1}), Catch::Contains("--hold-edge"));
  CHECK_THROWS_WITH(AvHoldRule(m.map, {"3", "4", 0.1, 0.2}), Catch::Contains("off <= on"));
}

TEST_CASE("the AV staggered meter: an AV after the light stops until its lane's virtual green, then drives on",
          "[unit][env]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  Env env(m.map, m.routes, quiet_config());
  World& w = env.world();
  auto put = [&](const char* lane, double pos) {
    const int v = w.spawn_vehicle(0, VehicleKind::Av, test::lane_index(w, lane), pos, 0.0);
    set_speed_cap(w, v, 0.0);  // standing: queued for the pair choice
    return v;
  };
  const int a = put("3_0", 60.0), b = put("3_2", 60.0), c = put("4_0", 50.0);  // c before the guard's detectors
  std::vector<int32_t> none(env.N(), -1);
  env.step(none.data());  // activates the AVs
  const int sa = slot_of(env, a), sb = slot_of(env, b), sc = slot_of(env, c);
  REQUIRE((sa >= 0 && sb >= 0 && sc >= 0));
  // 600 veh/h: a 24 s cycle; link 0 (lane 3_0) green at 0 s, link 2 (lane 3_2) a quarter cycle later.
  AvStaggerRule rule(m.map, AvStaggerParams{600.0});
  std::vector<int32_t> act(env.N(), -1);
  for (int t = 0; t <= 7; ++t) {  // one decision (1 s) per call
    rule.act(env, act.data());
    INFO("t = " << t << " s, virtual state " << rule.virtual_state());
    CHECK(act[sa] == kFullSpeedAction);                                 // released at 0 s, for good
    CHECK(act[sb] == (t < 6 ? kFirstSpeedAction : kFullSpeedAction));  // its green at 6 s
    CHECK(act[sc] == kFullSpeedAction);                                 // past the zipper: not metered
  }
  rule.reset();
  rule.act(env, act.data());
  CHECK(act[sb] == kFirstSpeedAction);  // a new episode forgets the releases (b's lane is red at 0 s)
  CHECK_THROWS_WITH(AvStaggerRule(m.map, AvStaggerParams{0.0}), Catch::Contains("--av-stagger-rate"));
  CHECK(is_av_rule("av-stagger"));
  CHECK_FALSE(is_av_rule("stagger"));
  CHECK(av_rule_list() == "av-hold, av-yield, av-merge, av-stagger or signal-yield");
}

TEST_CASE("the AV yield rule: an AV on the main road stops for a minor-road vehicle waiting for its stream, "
          "for at most max_hold_s",
          "[unit][env]") {
  const test::LoadedMap& m = test::loaded_map("three_way");
  Env env(m.map, m.routes, quiet_config());
  World& w = env.world();
  const int sc = test::lane_index(w, "SC_0"), wc = test::lane_index(w, "WC_0"), ec = test::lane_index(w, "EC_0");
  const double len = w.net.lanes[sc].length_m;
  // S -> E turns right into the W -> E stream: it yields to the AV from the west, not to the one from the east.
  const int minor = w.spawn_vehicle(test::route_index(w, "S_E"), VehicleKind::Human, sc, len - 1.0, 0.0);
  const int from_w = w.spawn_vehicle(test::route_index(w, "W_E"), VehicleKind::Av, wc, w.net.lanes[wc].length_m - 40.0, 0.0);
  const int from_e = w.spawn_vehicle(test::route_index(w, "E_W"), VehicleKind::Av, ec, w.net.lanes[ec].length_m - 40.0, 0.0);
  for (int v : {minor, from_w, from_e}) set_speed_cap(w, v, 0.0);
  std::vector<int32_t> none(env.N(), -1);
  env.step(none.data());  // activates the AVs
  const int slot_w = slot_of(env, from_w), slot_e = slot_of(env, from_e);
  REQUIRE(slot_w >= 0);
  REQUIRE(slot_e >= 0);
  std::vector<int32_t> a(env.N(), -1);
  const AvYieldParams p{60.0, 40.0, 5.0};  // within 60 m, at most 40 s, waiting after 5 s
  AvYieldRule rule(m.map, p);
  w.waiting_s[minor] = 2.0;  // not yet waiting long enough
  rule.act(env, a.data());
  CHECK(a[slot_w] == kFullSpeedAction);
  w.waiting_s[minor] = 6.0;
  rule.act(env, a.data());
  CHECK(a[slot_w] == kFirstSpeedAction);
  CHECK(a[slot_e] == kFullSpeedAction);  // the right turn does not cross the eastern stream
  AvYieldParams near = p;
  near.within_m = 30.0;  // the AV 40 m away is too far to yield
  AvYieldRule short_range(m.map, near);
  short_range.act(env, a.data());
  CHECK(a[slot_w] == kFullSpeedAction);
  // Yielded once above; after max_hold_s of yielding it drives on, and does not yield again.
  for (int k = 1; k < static_cast<int>(p.max_hold_s); ++k) {
    rule.act(env, a.data());
    REQUIRE(a[slot_w] == kFirstSpeedAction);
  }
  rule.act(env, a.data());
  CHECK(a[slot_w] == kFullSpeedAction);
  rule.reset();  // a new episode forgets it
  rule.act(env, a.data());
  CHECK(a[slot_w] == kFirstSpeedAction);
  AvYieldParams bad = p;
  bad.within_m = 0.0;
  CHECK_THROWS_WITH(AvYieldRule(m.map, bad), Catch::Contains("--yield-within"));
}

TEST_CASE("the AV merge rule: an activated AV requests the lane to its left wherever its route continues there",
          "[unit][env]") {
  const test::LoadedMap& m = test::loaded_map("on_ramp");
  Env env(m.map, m.routes, quiet_config());
  World& w = env.world();
  // On the acceleration lane, on the freeway's right lane and on its left lane, far apart.
  const int ramp = w.spawn_vehicle(test::route_index(w, "ramp"), VehicleKind::ConservativeAv,
                                   test::lane_index(w, "merge_0"), 150.0, 0.0);
  const int right = w.spawn_vehicle(test::route_index(w, "freeway"), VehicleKind::ConservativeAv,
                                    test::lane_index(w, "merge_1"), 60.0, 0.0);
  const int left = w.spawn_vehicle(test::route_index(w, "freeway"), VehicleKind::ConservativeAv,
                                   test::lane_index(w, "merge_2"), 100.0, 0.0);
  for (int v : {ramp, right, left}) set_speed_cap(w, v, 0.0);
  std::vector<int32_t> none(env.N(), -1);
  env.step(none.data());  // activates the AVs
  std::vector<int32_t> a(env.N(), -7);
  AvMergeRule rule;
  rule.act(env, a.data());
  CHECK(a[slot_of(env, ramp)] == kActionLeft);
  CHECK(a[slot_of(env, right)] == kActionLeft);
  CHECK(a[slot_of(env, left)] == kFullSpeedAction);
  for (int s = 0; s < env.N(); ++s)
    if (env.slot_vehicle(s) < 0) CHECK(a[s] == -1);
  env.step(a.data());  // the requests are allowed actions
}
