// PPO training end to end on a tiny configuration: outputs, exact resume, divergence guard.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "rl/nn/checkpoint.hpp"
#include "rl/ppo/evaluate.hpp"
#include "rl/ppo/schedule.hpp"
#include "rl/ppo/trainer.hpp"
#include "sim/common/error.hpp"
#include "tests/rl/ppo/trainer_fixtures.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::rl;
using namespace fastsim::test;


TEST_CASE("a tiny training run writes its outputs and a usable policy", "[scenario][ppo]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  const std::string dir = fresh_dir("train");
  Trainer t(m.map, m.routes, tiny(), dir, false);
  // The parameters sit at Eigen's alignment, so that reductions over them sum in one order whatever
  // address malloc gives (nn::ParamVector; the native build's runs differed without it).
  CHECK(reinterpret_cast<uintptr_t>(t.params().data()) % EIGEN_MAX_ALIGN_BYTES == 0);
  int calls = 0;
  const RunOutcome outcome = t.run([&](const IterationLog& log) {
    ++calls;
    CHECK(log.env_steps == calls * 20);
    CHECK(std::isfinite(log.policy_loss));
  });
  CHECK(outcome == RunOutcome::Done);
  CHECK(calls == 4);
  CHECK(std::filesystem::exists(dir + "/run.json"));
  CHECK(std::filesystem::exists(dir + "/checkpoint.bin"));
  CHECK(count_lines(dir + "/train.csv") == 5);  // header + 4 iterations
  const nn::Checkpoint policy = nn::load_checkpoint(dir + "/policy.bin");
  CHECK(policy.adam.m.empty());
  CHECK(std::equal(policy.params.begin(), policy.params.end(), t.params().begin(), t.params().end()));
  // The policy drives the AVs of an evaluation episode without collisions.
  nn::ActorCritic<float> model(policy.model);
  EnvConfig env = tiny().env;
  const Metrics metrics = evaluate(m.map, m.routes, env, 2000.0, 2, PolicyRef{&model, policy.params.data()}).metrics;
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


TEST_CASE("the collapse guard stops a policy that blocks the road, not one that drives", "[scenario][ppo]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  SECTION("AVs that almost never drive at full speed") {
    const std::string dir = fresh_dir("collapse");
    Trainer t(m.map, m.routes, guard_config(0.001, 0.8), dir, false);
    std::vector<IterationLog> logs;
    CHECK(t.run([&](const IterationLog& l) { logs.push_back(l); }) == RunOutcome::Collapsed);
    REQUIRE(logs.size() == 2);  // the first round of episodes ends at iteration 2
    CHECK(logs.back().nc_throughput_pct > logs.back().episode_throughput_pct + 5.0);
    CHECK_THAT(t.collapse_message(), Catch::Contains("collapse guard") && Catch::Contains("no checkpoint"));
    CHECK_FALSE(std::filesystem::exists(dir + "/policy.bin"));
  }
  SECTION("the default prior at the main job's 20 % AVs: the first policy drives like no control") {
    const std::string dir = fresh_dir("no_collapse");
    Trainer t(m.map, m.routes, guard_config(TrainConfig{}.init_full_speed_prob, 0.2), dir, false);
    std::vector<IterationLog> logs;
    CHECK(t.run([&](const IterationLog& l) { logs.push_back(l); }) == RunOutcome::Done);
    for (const IterationLog& l : logs)
      if (l.episodes_finished > 0) CHECK(l.episode_throughput_pct > l.nc_throughput_pct - 5.0);
    CHECK(std::filesystem::exists(dir + "/checkpoint-good.bin"));
  }
}

TEST_CASE("the collapse guard judges PPO rounds only, not rounds of imitating a teacher", "[scenario][ppo]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = guard_config(0.001, 0.8);  // a policy that blocks the road, whatever it imitates
  c.teacher.rule.name = "av-hold";
  c.teacher.iterations = 2;
  c.teacher.relabel_iterations = 2;
  c.teacher.rule.hold.hold_edge = "3";
  c.teacher.rule.hold.density_edge = "3";
  c.teacher.rule.hold.on = c.teacher.rule.hold.off = 0.0;  // every AV on edge 3 stops: the road is blocked
  const std::string dir = fresh_dir("guard_teacher");
  std::vector<IterationLog> logs;
  c.iterations = 4;
  {
    Trainer t(m.map, m.routes, c, dir, false);
    CHECK(t.run([&](const IterationLog& l) { logs.push_back(l); }) == RunOutcome::Done);
  }
  REQUIRE(logs.size() == 4);
  CHECK(logs[1].episodes_finished > 0);
  CHECK(logs[1].nc_throughput_pct > logs[1].episode_throughput_pct + 5.0);  // the guard would have fired
  CHECK_FALSE(std::filesystem::exists(dir + "/checkpoint-good.bin"));      // teacher rounds are never "good"
  c.iterations = 6;  // two PPO iterations after the imitation: one round of the policy's own episodes
  Trainer resumed(m.map, m.routes, c, dir, true);
  CHECK(resumed.run(nullptr) == RunOutcome::Collapsed);
  CHECK_THAT(resumed.collapse_message(), Catch::Contains("iteration 6") && Catch::Contains("no checkpoint"));
}

TEST_CASE("large returns: the value loss stays O(1) and the policy's per-AV KL bounded", "[scenario][ppo]") {
  // The cause of issue 15 in miniature: returns in the hundreds (eta_b = 10) and many activated AVs.
  // Unnormalised, the squared value error is in the thousands and sets the gradient's scale.
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = guard_config(TrainConfig{}.init_full_speed_prob, 0.8);
  c.collapse.on = false;
  c.env.eta_b = 10.0;
  c.adam.lr = 3e-3;  // ten times the default: a step large enough to leave the trust region
  constexpr double kMaxNormalisedValueLoss = 10.0;  // targets have unit variance; the first values are ~0
  // The KL is measured before each minibatch's step and a step is refused above 1.5 x target: the last
  // epoch's KL can exceed the stop level only by the minibatches that ran before the stop.
  const double kMaxKl = 2.0 * c.target_kl;
  std::vector<IterationLog> logs;
  Trainer t(m.map, m.routes, c, fresh_dir("large_returns"), false);
  t.run([&](const IterationLog& l) { logs.push_back(l); });
  double max_value_loss = 0.0;
  for (const IterationLog& l : logs) {
    max_value_loss = std::max(max_value_loss, l.value_loss);
    CHECK(l.kl_per_av < kMaxKl);
  }
  CHECK(max_value_loss < kMaxNormalisedValueLoss);
  CHECK(t.return_stats().mean > 50.0);  // the returns really are large
  // Without normalisation the same run's value loss is far above that: the test sees the cause.
  c.value_norm = false;
  logs.clear();
  Trainer raw(m.map, m.routes, c, fresh_dir("large_returns_raw"), false);
  raw.run([&](const IterationLog& l) { logs.push_back(l); });
  double raw_max = 0.0;
  for (const IterationLog& l : logs) raw_max = std::max(raw_max, l.value_loss);
  CHECK(raw_max > 100.0 * kMaxNormalisedValueLoss);
}

TEST_CASE("linear schedules: start at the first iteration, end at the last, constant without an end", "[unit][ppo]") {
  CHECK(linear_schedule(3e-4, std::nullopt, 5, 10) == 3e-4);
  CHECK(linear_schedule(3e-4, 1e-4, 0, 5) == 3e-4);
  CHECK(linear_schedule(3e-4, 1e-4, 4, 5) == Approx(1e-4).epsilon(1e-12));
  CHECK(linear_schedule(0.01, 0.0, 1, 5) == Approx(0.0075).epsilon(1e-12));  // a quarter of the way
  CHECK(linear_schedule(0.01, 0.0, 9, 5) == 0.0);                            // a resumed run beyond its end
  CHECK(linear_schedule(0.01, 0.0, 0, 1) == 0.01);                           // one iteration: the start
}

TEST_CASE("scheduled learning rate and entropy: logged per iteration, kept in run.json, resumed exactly",
          "[scenario][ppo][determinism]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = tiny();
  c.lr_final = 1e-4;
  c.entropy_coef_final = 0.0;
  const std::string a = fresh_dir("sched_straight"), b = fresh_dir("sched_resumed");
  std::vector<double> lr, ent;
  Trainer straight(m.map, m.routes, c, a, false);
  straight.run([&](const IterationLog& log) {
    lr.push_back(log.lr);
    ent.push_back(log.entropy_coef);
  });
  REQUIRE(lr.size() == 4);
  CHECK(lr[0] == Approx(3e-4));
  CHECK(lr[1] == Approx(3e-4 - 2e-4 / 3));
  CHECK(lr[3] == Approx(1e-4));
  CHECK(ent[0] == Approx(c.ppo.entropy_coef));
  CHECK(ent[3] == 0.0);
  std::ifstream in(a + "/run.json");
  const TrainConfig back = train_config_from_json(nlohmann::json::parse(in), a + "/run.json");
  CHECK(back.lr_final == c.lr_final);
  CHECK(back.entropy_coef_final == c.entropy_coef_final);
  {
    // Stopped after the checkpoint of iteration 2, as an interrupted run, then resumed.
    std::atomic<bool> stop{false};
    Trainer first(m.map, m.routes, c, b, false);
    first.run([&](const IterationLog& log) { stop = log.iteration == 2; }, &stop);
    CHECK(first.iteration() == 2);
  }
  Trainer resumed(m.map, m.routes, c, b, true);
  resumed.run(nullptr);
  CHECK(std::memcmp(resumed.params().data(), straight.params().data(), straight.params().size() * sizeof(float)) == 0);
}

TEST_CASE("a valid checkpoint of a model with other features or actions does not fit the env", "[unit][ppo]") {
  nn::ModelConfig m;
  m.features = 9;  // a crafted header: the checksum is valid, the model is not the env's
  nn::ActorCritic<float> model(m);
  nn::Checkpoint c;
  c.model = m;
  c.tensors = model.layout().tensors();
  c.params.assign(model.num_params(), 0.0f);
  const std::string path = fresh_dir("crafted") + ".bin";
  nn::save_checkpoint(path, c);
  const nn::Checkpoint back = nn::load_checkpoint(path);
  CHECK_THROWS_WITH(check_policy_fits_env(back.model, path), Catch::Contains("reads 9 features"));
  m.features = kFeatures;
  m.actions = 7;
  CHECK_THROWS_WITH(check_policy_fits_env(m, path), Catch::Contains("gives 7 actions"));
  CHECK_NOTHROW(check_policy_fits_env(nn::ModelConfig{}, path));
  std::filesystem::remove(path);
}

TEST_CASE("integers read from run.json are range-checked, never cast from out-of-range numbers", "[unit][ppo]") {
  using nlohmann::json;
  CHECK(json_integer<int>(json(5), "x") == 5);
  CHECK(json_integer<int>(json(-5), "x") == -5);
  CHECK(json_integer<uint64_t>(json(18446744073709551615ull), "seed") == 18446744073709551615ull);
  CHECK_THROWS_WITH(json_integer<int>(json(8.7e134), "run.json: seed"), Catch::Contains("run.json: seed must be an integer"));
  CHECK_THROWS_WITH(json_integer<uint64_t>(json(-1), "seed"), Catch::Contains("must be an integer in [0,"));
  CHECK_THROWS_AS(json_integer<int>(json(3000000000ll), "x"), InputError);
  CHECK_THROWS_AS(json_integer<int>(json(2.5), "x"), InputError);
  CHECK_THROWS_AS(json_integer<int>(json("4"), "x"), InputError);
}

TEST_CASE("persistent exploration and the diagnostics resume exactly; persistence changes what is sampled",
          "[scenario][ppo][determinism]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = tiny();
  c.env.episodes.duration_s = 60.0;  // long enough for AVs to reach the activation zones
  c.steps = 30;
  c.ppo.persist = 0.8;
  c.teacher.rule.name = "av-hold";  // labels only (no teacher iterations): the diagnostics' rule split
  c.teacher.rule.hold.hold_edge = "3";
  c.teacher.rule.hold.density_edge = "3";
  const std::string a = fresh_dir("persist_straight"), b = fresh_dir("persist_resumed"), p = fresh_dir("no_persist");
  Trainer straight(m.map, m.routes, c, a, false);
  straight.run(nullptr);
  {
    TrainConfig half = c;
    half.iterations = 2;
    Trainer first(m.map, m.routes, half, b, false);
    first.run(nullptr);
  }
  Trainer resumed(m.map, m.routes, c, b, true);
  resumed.run(nullptr);
  REQUIRE(resumed.params().size() == straight.params().size());
  CHECK(std::memcmp(resumed.params().data(), straight.params().data(), straight.params().size() * sizeof(float)) == 0);
  auto text = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string diagnostics = text(a + "/diagnostics.csv");
  CHECK(diagnostics == text(b + "/diagnostics.csv"));
  CHECK(diagnostics.find("\n4,") != std::string::npos);  // a row for every iteration, the last one too
  TrainConfig plain = c;
  plain.ppo.persist = 0.0;
  Trainer t(m.map, m.routes, plain, p, false);
  t.run(nullptr);
  CHECK(std::memcmp(t.params().data(), straight.params().data(), straight.params().size() * sizeof(float)) != 0);
  for (const std::string& d : {a, b, p}) std::filesystem::remove_all(d);
}

TEST_CASE("virtual signals persist too: a movement's slot keeps its previous action", "[scenario][ppo][cvtsc]") {
  const test::LoadedMap& m = test::loaded_map("three_way");
  TrainConfig c = tiny();
  c.map = "three_way";
  c.env.virtual_signals = true;
  c.env.av_share = 0.8;
  c.env.episodes.duration_s = 60.0;
  c.steps = 30;
  c.iterations = 2;
  c.init_full_speed_prob = 0.5;  // stops are sampled often enough for persistence to show in two iterations
  const std::string a = fresh_dir("cvtsc_persist"), b = fresh_dir("cvtsc_no_persist");
  TrainConfig p = c;
  p.ppo.persist = 0.9;
  Trainer persistent(m.map, m.routes, p, a, false);
  persistent.run(nullptr);
  Trainer plain(m.map, m.routes, c, b, false);
  plain.run(nullptr);
  // A movement's slot has no vehicle: were its identity lost, persistence would change nothing.
  CHECK(std::memcmp(persistent.params().data(), plain.params().data(), plain.params().size() * sizeof(float)) != 0);
  for (const std::string& d : {a, b}) std::filesystem::remove_all(d);
}
