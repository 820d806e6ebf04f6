// The trainer's KL penalty: RLlib's adaptive coefficient towards the rollout policy, and a fixed student
// as the reference; both logged, kept in run.json and resumed exactly.
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "rl/nn/checkpoint.hpp"
#include "rl/ppo/trainer.hpp"
#include "sim/common/error.hpp"
#include "tests/rl/ppo/trainer_fixtures.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::rl;
using namespace fastsim::test;

namespace {

// A minute per episode: the AVs reach the activation zones, so that there is a policy to penalise.
TrainConfig penalised() {
  TrainConfig c = tiny();
  c.env.episodes.duration_s = 60.0;
  c.steps = 30;
  c.ppo.kl_coef = 0.2;
  return c;
}

bool same_params(const Trainer& a, const Trainer& b) {
  return a.params().size() == b.params().size() &&
         std::memcmp(a.params().data(), b.params().data(), a.params().size() * sizeof(float)) == 0;
}

}  // namespace

TEST_CASE("the adaptive KL coefficient follows RLlib's rule, is logged, kept in run.json and resumed exactly",
          "[scenario][ppo][determinism]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = penalised();
  c.kl_adapt_target = 1e-4;
  const std::string a = fresh_dir("kl_straight"), b = fresh_dir("kl_resumed"), p = fresh_dir("kl_none");
  std::vector<IterationLog> logs;
  Trainer straight(m.map, m.routes, c, a, false);
  straight.run([&](const IterationLog& log) { logs.push_back(log); });
  REQUIRE(logs.size() == 4);
  CHECK(logs[0].kl_coef == 0.2);
  int raised = 0, lowered = 0;
  for (size_t k = 0; k + 1 < logs.size(); ++k) {
    const double kl = logs[k].kl_ref_per_av, next = logs[k + 1].kl_coef;
    INFO("iteration " << k + 1 << " KL " << kl << " coefficient " << logs[k].kl_coef << " -> " << next);
    if (kl > 2 * c.kl_adapt_target) {
      CHECK(next == Approx(1.5 * logs[k].kl_coef));
      ++raised;
    } else if (kl < 0.5 * c.kl_adapt_target) {
      CHECK(next == Approx(0.5 * logs[k].kl_coef));
      ++lowered;
    } else {
      CHECK(next == logs[k].kl_coef);
    }
  }
  CHECK(raised + lowered > 0);  // the rule acted at least once
  CHECK(straight.kl_coef() != 0.2);
  std::ifstream in(a + "/run.json");
  const TrainConfig back = train_config_from_json(nlohmann::json::parse(in), a + "/run.json");
  CHECK(back.ppo.kl_coef == 0.2);
  CHECK(back.kl_adapt_target == 1e-4);
  CHECK(back.kl_reference == "rollout");
  {
    TrainConfig half = c;
    half.iterations = 2;
    Trainer first(m.map, m.routes, half, b, false);
    first.run(nullptr);
  }
  Trainer resumed(m.map, m.routes, c, b, true);
  resumed.run(nullptr);
  CHECK(same_params(resumed, straight));
  CHECK(resumed.kl_coef() == straight.kl_coef());
  // The penalty changes what PPO learns.
  TrainConfig plain = c;
  plain.ppo.kl_coef = 0.0;
  plain.kl_adapt_target = 0.0;
  Trainer t(m.map, m.routes, plain, p, false);
  t.run(nullptr);
  CHECK_FALSE(same_params(t, straight));
  for (const std::string& d : {a, b, p}) std::filesystem::remove_all(d);
}

TEST_CASE("the KL to the rollout policy is measured where the policy sampled: 0 before the first step",
          "[scenario][ppo]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = penalised();
  c.epochs = 1;  // one step per iteration, taken at the rollout's parameters
  c.minibatches = 1;
  constexpr double kFloatKl = 1e-6;  // the same float logits in the rollout and the update
  int with_avs = 0;
  Trainer t(m.map, m.routes, c, fresh_dir("kl_aligned"), false);
  t.run([&](const IterationLog& log) {
    CHECK(std::fabs(log.kl_ref_per_av) < kFloatKl);
    with_avs += log.avs_per_decision > 0;
  });
  CHECK(with_avs > 0);
  std::filesystem::remove_all(test::scratch_path("kl_aligned"));
}

TEST_CASE("a KL penalty towards the student: the reference is the best student the imitation ended with, fixed, "
          "and resumed",
          "[scenario][ppo][determinism]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = penalised();
  c.iterations = 8;
  select_hold_students(c, 2);  // the teacher drives 2 iterations, labels 2; the best student is kept
  c.kl_reference = "student";
  c.ppo.kl_coef = 1.0;
  c.kl_coef_final = 0.0;
  const std::string a = fresh_dir("kls_straight"), b = fresh_dir("kls_resumed");
  std::vector<IterationLog> logs;
  std::vector<float> student;
  Trainer straight(m.map, m.routes, c, a, false);
  straight.run([&](const IterationLog& log) {
    logs.push_back(log);
    // After the imitation's last iteration and its selection: the student PPO starts from.
    if (log.iteration == 4) student.assign(straight.params().begin(), straight.params().end());
  });
  REQUIRE(logs.size() == 8);
  // No penalty while imitating; then the coefficient decays over PPO's 4 iterations, and the KL to the
  // student is measured at the last one too, where the coefficient is 0.
  CHECK(logs[3].kl_coef == 0.0);
  CHECK(logs[4].kl_coef == 1.0);
  CHECK(logs[5].kl_coef == Approx(2.0 / 3));
  CHECK(logs[7].kl_coef == 0.0);
  CHECK(logs[7].kl_ref_per_av > 0.0);
  const nn::Checkpoint ref = nn::load_checkpoint(straight.kl_reference_path());
  CHECK(std::equal(ref.params.begin(), ref.params.end(), student.begin(), student.end()));
  {
    // Stopped at iteration 6, after the reference was fixed (it is read back from kl-reference.bin), as an
    // interrupted run: the same --iterations, so that the coefficient's schedule is the same.
    std::atomic<bool> stop{false};
    Trainer first(m.map, m.routes, c, b, false);
    first.run([&](const IterationLog& log) { stop = log.iteration == 6; }, &stop);
    REQUIRE(first.iteration() == 6);
  }
  Trainer resumed(m.map, m.routes, c, b, true);
  resumed.run(nullptr);
  CHECK(same_params(resumed, straight));
  for (const std::string& d : {a, b}) std::filesystem::remove_all(d);
}

TEST_CASE("KL penalty options are checked", "[unit][ppo]") {
  TrainConfig c = tiny();
  c.kl_adapt_target = 0.01;
  CHECK_THROWS_WITH(validated(c), Catch::Contains("--kl-adapt-target adapts --kl-coef"));
  c.ppo.kl_coef = 0.2;
  CHECK_NOTHROW(validated(c));
  c.kl_coef_final = 0.0;
  CHECK_THROWS_WITH(validated(c), Catch::Contains("no --kl-coef-final"));
  c.kl_adapt_target = 0.0;
  c.kl_reference = "student";
  CHECK_THROWS_WITH(validated(c), Catch::Contains("--kl-reference student needs a student"));
  c.ppo.kl_coef = -1.0;
  CHECK_THROWS_WITH(validated(c), Catch::Contains("--kl-coef must be"));
  c.ppo.kl_coef = 0.0;
  CHECK_THROWS_WITH(validated(c), Catch::Contains("need a KL penalty"));
}
