// PPO training end to end on a tiny configuration: outputs, exact resume, divergence guard.
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "rl/nn/checkpoint.hpp"
#include "rl/ppo/evaluate.hpp"
#include "rl/ppo/trainer.hpp"
#include "sim/error.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::rl;

namespace {

TrainConfig tiny() {
  TrainConfig c;
  c.map = "lane_drop";
  c.seed = 5;
  c.iterations = 4;
  c.envs = 2;
  c.steps = 10;
  c.epochs = 2;
  c.minibatches = 2;
  c.checkpoint_every = 2;
  c.env.episodes.duration_s = 20.0;  // two iterations per episode
  c.env.av_share = 0.5;
  c.model.d = 16;
  c.model.heads = 2;
  c.model.ff = 32;
  return c;
}

std::string fresh_dir(const std::string& name) {
  const std::string d = "/tmp/fastsim_test_" + name;
  std::filesystem::remove_all(d);
  return d;
}

int count_lines(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

}  // namespace

TEST_CASE("a tiny training run writes its outputs and a usable policy", "[scenario][ppo]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  const std::string dir = fresh_dir("train");
  Trainer t(m.map, m.routes, tiny(), dir, false);
  int calls = 0;
  t.run([&](const IterationLog& log) {
    ++calls;
    CHECK(log.env_steps == calls * 20);
    CHECK(std::isfinite(log.policy_loss));
  });
  CHECK(calls == 4);
  CHECK(std::filesystem::exists(dir + "/run.json"));
  CHECK(std::filesystem::exists(dir + "/checkpoint.bin"));
  CHECK(count_lines(dir + "/train.csv") == 5);  // header + 4 iterations
  const nn::Checkpoint policy = nn::load_checkpoint(dir + "/policy.bin");
  CHECK(policy.adam.m.empty());
  CHECK(policy.params == t.params());
  // The policy drives the AVs of an evaluation episode without collisions.
  nn::ActorCritic<float> model(policy.model);
  EnvConfig env = tiny().env;
  const Metrics metrics = evaluate(m.map, m.routes, env, 2000.0, 2, PolicyRef{&model, policy.params.data()});
  CHECK(metrics.collisions == 0);
  CHECK(metrics.scheduled > 0);
}

TEST_CASE("a resumed run ends exactly where an uninterrupted one does", "[scenario][ppo][determinism]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  const std::string a = fresh_dir("straight"), b = fresh_dir("resumed");
  Trainer straight(m.map, m.routes, tiny(), a, false);
  straight.run(nullptr);
  {
    TrainConfig half = tiny();
    half.iterations = 2;  // stops at the checkpoint of iteration 2 (as a killed run would restart)
    Trainer first(m.map, m.routes, half, b, false);
    first.run(nullptr);
  }
  Trainer resumed(m.map, m.routes, tiny(), b, true);
  CHECK(resumed.iteration() == 2);
  resumed.run(nullptr);
  REQUIRE(resumed.params().size() == straight.params().size());
  CHECK(std::memcmp(resumed.params().data(), straight.params().data(), straight.params().size() * sizeof(float)) == 0);
}

TEST_CASE("misaligned checkpoints and a missing checkpoint are refused", "[unit][ppo]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = tiny();
  c.checkpoint_every = 1;  // 10 steps: not a whole 20 s episode
  CHECK_THROWS_WITH(Trainer(m.map, m.routes, c, fresh_dir("misaligned"), false),
                    Catch::Contains("multiple of the episode"));
  CHECK_THROWS_WITH(Trainer(m.map, m.routes, tiny(), fresh_dir("nothing"), true),
                    Catch::Contains("cannot open checkpoint"));
}

TEST_CASE("NaN or Inf in training stops the run with the iteration named", "[unit][ppo]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = tiny();
  c.adam.lr = 1e30;            // parameters overflow in the first update
  c.adam.max_grad_norm = 0.0;  // no clipping
  Trainer t(m.map, m.routes, c, fresh_dir("nan"), false);
  CHECK_THROWS_WITH(t.run(nullptr), Catch::Contains("diverged at iteration"));
}
