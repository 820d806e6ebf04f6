// The per-map defaults of PPO alone: applied where the user gave nothing, never over a given option,
// never to a run with a teacher.
#include <catch2/catch.hpp>
#include <set>

#include "rl/ppo/ppo_alone_defaults.hpp"

using namespace fastsim::rl;

namespace {
TrainConfig on_map(const std::string& map, bool virtual_signals = false) {
  TrainConfig c;
  c.map = map;
  c.env.virtual_signals = virtual_signals;
  return c;
}
auto given_none = [](const std::string&) { return false; };
}  // namespace

TEST_CASE("PPO alone on the lane drop: eta_a 0, one pass of 12 minibatches, 1600 iterations unless given", "[unit]") {
  TrainConfig c = on_map("lane_drop");
  const double spec_eta_a = c.env.eta_a;
  REQUIRE(spec_eta_a == Approx(1.0 / 300.0));  // SPEC 5's default, which the lane drop's PPO alone replaces
  apply_ppo_alone_defaults(c, given_none);
  CHECK(c.env.eta_a == 0.0);
  CHECK(c.iterations == 1600);
  CHECK(c.epochs == 1);
  CHECK(c.minibatches == 12);
  CHECK(c.ppo.persist == 0.9);
  CHECK(c.init_full_speed_prob == 0.7);
  CHECK(c.teacher.select_episodes == 2);

  TrainConfig told = on_map("lane_drop");
  told.env.eta_a = 0.01;
  told.iterations = 7;
  told.ppo.persist = 0.0;
  told.epochs = 5;
  const std::set<std::string> given = {"--eta-a", "--iterations", "--persist", "--epochs"};
  apply_ppo_alone_defaults(told, [&](const std::string& n) { return given.count(n) > 0; });
  CHECK(told.env.eta_a == 0.01);
  CHECK(told.iterations == 7);
  CHECK(told.ppo.persist == 0.0);
  CHECK(told.epochs == 5);
  CHECK(told.minibatches == 12);  // not given: the default
  CHECK(told.init_full_speed_prob == 0.7);  // not given: the default
}

TEST_CASE("PPO alone's minibatches never exceed a tiny batch's samples", "[unit]") {
  TrainConfig c = on_map("lane_drop");
  c.envs = 1;
  c.steps = 5;
  c.env.episodes.duration_s = 5;  // checkpoints where every episode ends
  c.checkpoint_every = 1;
  apply_ppo_alone_defaults(c, given_none);
  CHECK(c.minibatches == 5);
  CHECK_NOTHROW(validated(c));
}

TEST_CASE("PPO alone at the intersections: the measured budgets, SPEC 5's reward", "[unit]") {
  TrainConfig dvc = on_map("three_way");
  apply_ppo_alone_defaults(dvc, given_none);
  CHECK(dvc.iterations == 1600);
  CHECK(dvc.env.eta_a == Approx(1.0 / 300.0));
  TrainConfig cvtsc = on_map("three_way", true);
  apply_ppo_alone_defaults(cvtsc, given_none);
  CHECK(cvtsc.iterations == 400);
  TrainConfig four_way = on_map("four_way");
  apply_ppo_alone_defaults(four_way, given_none);
  CHECK(four_way.iterations == 1600);
  TrainConfig other = on_map("on_ramp");
  apply_ppo_alone_defaults(other, given_none);
  CHECK(other.iterations == 800);
  CHECK(other.epochs == TrainConfig{}.epochs);  // the general PPO settings elsewhere
  CHECK(other.minibatches == TrainConfig{}.minibatches);
}

TEST_CASE("A run with a teacher keeps every setting", "[unit]") {
  TrainConfig c = on_map("lane_drop");
  c.teacher.iterations = 10;
  const TrainConfig before = c;
  apply_ppo_alone_defaults(c, given_none);
  CHECK(run_difference(before, c).empty());
  CHECK(c.iterations == before.iterations);
}

TEST_CASE("--help names every map's PPO-alone defaults as the table sets them", "[unit]") {
  const std::string help = ppo_alone_defaults_help();
  CHECK(help.find("lane_drop 1600 with --eta-a 0 --epochs 1 --minibatches 12") != std::string::npos);
  CHECK(help.find("three_way 1600;") != std::string::npos);
  CHECK(help.find("three_way with --controller cvtsc 400") != std::string::npos);
  CHECK(help.find("four_way 1600;") != std::string::npos);
  CHECK(help.find("any other map 800") != std::string::npos);
}
