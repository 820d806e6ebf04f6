// CVTSC's environment (SPEC 8): the movements of the intersections, their tokens in the state, and the
// virtual signals a decision sets, which only AVs obey.
#include <catch2/catch.hpp>
#include <vector>

#include "rl/movements.hpp"
#include "rl/signal_yield_rule.hpp"
#include "rl/ppo/train_config.hpp"
#include "rl/vec_env.hpp"
#include "sim/common/error.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::rl;

namespace {

// An env whose evaluation episode brings (almost) no vehicles: scenes are spawned by hand.
EnvConfig signal_config() {
  EnvConfig cfg;
  cfg.split = EpisodeSplit::Eval;
  cfg.eval_condition_vph = 1e-9;
  cfg.av_share = 1.0;
  cfg.virtual_signals = true;
  return cfg;
}

}  // namespace

TEST_CASE("movements: every (incoming, outgoing) edge pair through an intersection", "[unit][rl][cvtsc]") {
  // three_way: W and E each go straight and turn into S, S turns both ways; four_way: three per approach.
  CHECK(junction_movements(test::loaded_map("three_way").map.net).size() == 6);
  CHECK(junction_movements(test::loaded_map("four_way").map.net).size() == 12);
  CHECK(junction_movements(test::loaded_map("lane_drop").map.net).empty());  // merges within one road
  const Network& net = test::loaded_map("three_way").map.net;
  int left = 0, right = 0;
  for (const Movement& m : junction_movements(net)) {
    REQUIRE(!m.links.empty());
    for (int l : m.links) {
      CHECK(net.lanes[net.links[l].from_lane].edge == m.from_edge);
      CHECK(net.links[l].to_edge == m.to_edge);
    }
    left += m.turn == 1;
    right += m.turn == -1;
  }
  CHECK(left == 2);   // E into S, S into W (driving on the right)
  CHECK(right == 2);  // W into S, S into E
}

TEST_CASE("virtual signals: movement tokens see every vehicle and may only stop or go", "[unit][rl][cvtsc]") {
  const test::LoadedMap& m = test::loaded_map("three_way");
  Env env(m.map, m.routes, signal_config());
  const int M = static_cast<int>(env.movements().size()), C = env.C(), N = env.N();
  World& w = env.world();
  const int r = test::route_index(w, "W_E");
  const int entry = w.net.edges[w.sc.routes[r].edges.front()].lanes.front();
  w.spawn_vehicle(r, VehicleKind::Av, entry, 50.0, 10.0);
  w.spawn_vehicle(r, VehicleKind::Human, entry, 20.0, 10.0);
  BatchBuffers buf(1, C, N);
  env.observe(buf.view().at(0));
  int present = 0;
  for (int row = 0; row < C - M; ++row) present += buf.state_mask[row] > 0;
  CHECK(present == 2);
  for (int s = 0; s < N; ++s) {
    INFO("slot " << s);
    if (s >= M) {
      CHECK(buf.av_mask[s] == 0.0f);
      continue;
    }
    CHECK(buf.av_mask[s] == 1.0f);
    const int row = buf.av_row[s];
    CHECK(row == C - M + s);
    CHECK(buf.state_mask[row] == 1.0f);
    CHECK(buf.features[row * kFeatures + 4] == 1.0f);  // go
    CHECK(buf.features[row * kFeatures + 6] == 1.0f);  // the policy's token
    for (int j = 0; j < C; ++j) CHECK(buf.obs_mask[s * C + j] == buf.state_mask[j]);
    for (int a = 0; a < kActions; ++a)
      CHECK(buf.action_mask[s * kActions + a] == (a == kFirstSpeedAction || a == kFullSpeedAction ? 1.0f : 0.0f));
  }
}

TEST_CASE("virtual signals: stop holds the AVs at the stop line, go releases them", "[scenario][rl][cvtsc]") {
  const test::LoadedMap& m = test::loaded_map("three_way");
  Env env(m.map, m.routes, signal_config());
  World& w = env.world();
  const int M = static_cast<int>(env.movements().size());
  const int r = test::route_index(w, "W_E");
  const int entry = w.net.edges[w.sc.routes[r].edges.front()].lanes.front();
  const int av = w.spawn_vehicle(r, VehicleKind::Av, entry, 60.0, 10.0);
  const int trip = w.trip[av];
  std::vector<int32_t> stop(env.N(), -1), go(env.N(), -1);
  for (int s = 0; s < M; ++s) {
    stop[s] = kFirstSpeedAction;
    go[s] = kFullSpeedAction;
  }
  for (int t = 0; t < 60; ++t) env.step(stop.data());
  for (int s = 0; s < M; ++s) {
    CHECK(env.movement_stopped(s));
    for (int l : env.movements()[s].links) CHECK(w.link_av_stop[l] == 1);
  }
  REQUIRE(w.trip[av] == trip);
  CHECK(w.lane[av] == entry);
  CHECK(w.speed_mps[av] == Approx(0.0).margin(0.1));
  CHECK(w.pos_m[av] > w.net.lanes[entry].length_m - 3.0);
  CHECK(w.stats.collisions == 0);
  for (int t = 0; t < 15; ++t) env.step(go.data());
  CHECK((w.trip[av] != trip || w.lane[av] != entry));
  std::vector<int32_t> masked(env.N(), -1);
  masked[0] = kActionLeft;
  CHECK_THROWS_AS(env.step(masked.data()), InvariantError);
}

TEST_CASE("virtual signals need an intersection; run.json keeps the choice", "[unit][rl][cvtsc]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  CHECK_THROWS_WITH(Env(m.map, m.routes, signal_config()), Catch::Contains("has no intersection"));
  TrainConfig c;
  c.env.virtual_signals = true;
  CHECK(train_config_from_json(to_json(c), "run.json").env.virtual_signals);
  nlohmann::json old = to_json(TrainConfig{});
  CHECK(!old.at("env").contains("virtual_signals"));  // AV runs read and write as before
  CHECK(!train_config_from_json(old, "run.json").env.virtual_signals);
}

TEST_CASE("the signal-yield rule stops the streams a waiting vehicle yields to, for at most its hold",
          "[unit][rl][cvtsc]") {
  const test::LoadedMap& m = test::loaded_map("three_way");
  Env env(m.map, m.routes, signal_config());
  World& w = env.world();
  const int r = test::route_index(w, "S_W");  // the minor road's left turn yields to both main streams
  const int entry = w.net.edges[w.sc.routes[r].edges.front()].lanes.front();
  w.spawn_vehicle(r, VehicleKind::Human, entry, w.net.lanes[entry].length_m - 1.0, 0.0);
  AvYieldParams p;
  p.waiting_s = 0.0;  // standing at its stop line now counts as waiting
  p.max_hold_s = 3.0;
  SignalYieldRule rule(p);
  std::vector<int32_t> a(env.N(), -1);
  const std::vector<Movement>& ms = env.movements();
  const int minor_edge = w.net.lanes[entry].edge;
  auto stopped = [&]() {
    int n = 0;
    for (size_t k = 0; k < ms.size(); ++k) {
      CHECK((a[k] == kFirstSpeedAction || a[k] == kFullSpeedAction));
      if (a[k] == kFirstSpeedAction) {
        CHECK(ms[k].from_edge != minor_edge);  // never the waiting vehicle's own road
        ++n;
      }
    }
    for (int s = static_cast<int>(ms.size()); s < env.N(); ++s) CHECK(a[s] == -1);
    return n;
  };
  // The decision interval is 1 s: three decisions of stop, then three of go, then stop again.
  for (int k = 0; k < 3; ++k) {
    rule.act(env, a.data());
    CHECK(stopped() > 0);
  }
  for (int k = 0; k < 3; ++k) {
    rule.act(env, a.data());
    CHECK(stopped() == 0);
  }
  rule.act(env, a.data());
  CHECK(stopped() > 0);
  // Nobody waiting: everything goes.
  Env empty(m.map, m.routes, signal_config());
  SignalYieldRule fresh(p);
  fresh.act(empty, a.data());
  for (size_t k = 0; k < ms.size(); ++k) CHECK(a[k] == kFullSpeedAction);
  // It needs the virtual signals.
  EnvConfig avs = signal_config();
  avs.virtual_signals = false;
  Env plain(m.map, m.routes, avs);
  CHECK_THROWS_WITH(fresh.act(plain, a.data()), Catch::Contains("--controller cvtsc"));
}

TEST_CASE("an AV stopping for a virtual signal does not request its link: the minor road goes",
          "[scenario][rl][cvtsc]") {
  // SUMO: a vehicle that must stop for its signal registers its approach without a request
  // (setRequest false), and blockedByFoe skips it. Without that the waiting minor vehicle would wait
  // for the stopped AV as for one about to pass.
  const test::LoadedMap& m = test::loaded_map("three_way");
  Env env(m.map, m.routes, signal_config());
  World& w = env.world();
  const int main_r = test::route_index(w, "W_E"), minor_r = test::route_index(w, "S_W");
  const int main_lane = w.net.edges[w.sc.routes[main_r].edges.front()].lanes.front();
  const int minor_lane = w.net.edges[w.sc.routes[minor_r].edges.front()].lanes.front();
  const int av = w.spawn_vehicle(main_r, VehicleKind::Av, main_lane, w.net.lanes[main_lane].length_m - 40.0, 8.0);
  const int minor = w.spawn_vehicle(minor_r, VehicleKind::Human, minor_lane, w.net.lanes[minor_lane].length_m - 1.0, 0.0);
  const int av_trip = w.trip[av], minor_trip = w.trip[minor];
  std::vector<int32_t> a(env.N(), -1);
  for (size_t k = 0; k < env.movements().size(); ++k)
    a[k] = env.movements()[k].from_edge == w.net.lanes[main_lane].edge ? kFirstSpeedAction : kFullSpeedAction;
  bool minor_entered = false;
  for (int t = 0; t < 20 && !minor_entered; ++t) {
    env.step(a.data());
    minor_entered = w.trip[minor] != minor_trip || w.lane[minor] != minor_lane;
  }
  CHECK(minor_entered);
  REQUIRE(w.trip[av] == av_trip);
  CHECK(w.lane[av] == main_lane);  // still held at its stop line
  CHECK(w.stats.collisions == 0);
}
