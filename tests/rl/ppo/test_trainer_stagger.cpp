// Staggered episode starts (--stagger-starts): episodes end at different iterations, and a checkpoint
// inside episodes resumes exactly by replaying their actions.
#include <catch2/catch.hpp>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rl/ppo/trainer.hpp"
#include "sim/common/error.hpp"
#include "tests/rl/ppo/trainer_fixtures.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::rl;
using namespace fastsim::test;

namespace {

// train.csv without the wall-clock columns (wall_s, env_steps_per_s), which no two runs share.
std::string csv_without_wall(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream out;
  for (std::string line; std::getline(in, line);) {
    std::stringstream fields(line);
    int k = 0;
    for (std::string f; std::getline(fields, f, ','); ++k)
      if (k != 2 && k != 3) out << f << ',';
    out << '\n';
  }
  return out.str();
}

std::string text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST_CASE("staggered starts: episodes end at different iterations; a checkpoint inside them resumes exactly",
          "[scenario][ppo][determinism]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = tiny();
  c.env.episodes.duration_s = 60.0;  // 60 decisions: env 1 starts 30 in
  c.steps = 10;
  c.iterations = 8;
  c.checkpoint_every = 1;  // 10 steps: inside episodes, which only staggered starts allow
  c.ppo.persist = 0.8;     // the last decisions are part of the state a checkpoint keeps
  c.teacher.rule.name = "av-hold";  // drives for 2 iterations, then labels (the replay steps it too)
  c.teacher.iterations = 2;
  c.teacher.rule.hold.hold_edge = "3";
  c.teacher.rule.hold.density_edge = "3";
  c.teacher.rule.hold.on = 0.1;  // holding from 10 % cover until edge 3 is empty: its state spans decisions
  c.teacher.rule.hold.off = 0.0;
  CHECK_THROWS_WITH(validated(c), Catch::Contains("or --stagger-starts"));
  c.stagger_starts = true;
  const std::string a = fresh_dir("stagger_straight"), b = fresh_dir("stagger_resumed");
  std::vector<IterationLog> logs;
  Trainer straight(m.map, m.routes, c, a, false);
  straight.run([&](const IterationLog& log) { logs.push_back(log); });
  REQUIRE(logs.size() == 8);
  // Env 1's first episode has 30 decisions left (iteration 3), env 0's 60 (iteration 6).
  for (int k = 0; k < 8; ++k) {
    INFO("iteration " << k + 1);
    CHECK(logs[k].episodes_finished == (k == 2 || k == 5 ? 1 : 0));
  }
  {
    std::atomic<bool> stop{false};
    Trainer first(m.map, m.routes, c, b, false);
    // Stopped in PPO, env 0 50 s and env 1 20 s into their episodes, with persistent decisions running.
    first.run([&](const IterationLog& log) { stop = log.iteration == 5; }, &stop);
    REQUIRE(first.iteration() == 5);
  }
  Trainer resumed(m.map, m.routes, c, b, true);
  resumed.run(nullptr);
  REQUIRE(resumed.params().size() == straight.params().size());
  CHECK(std::memcmp(resumed.params().data(), straight.params().data(), straight.params().size() * sizeof(float)) == 0);
  CHECK(csv_without_wall(a + "/train.csv") == csv_without_wall(b + "/train.csv"));
  CHECK(text(a + "/diagnostics.csv") == text(b + "/diagnostics.csv"));
  for (const std::string& d : {a, b}) std::filesystem::remove_all(d);
}

TEST_CASE("an episode's action log: steps in and out, and a damaged one is named", "[unit][ppo]") {
  EpisodeReplay log(3);
  const int32_t s0[3] = {-1, 5, 0}, s1[3] = {2, -1, -1};
  log.append(s0);
  log.append(s1);
  CHECK(log.steps() == 2);
  CHECK(log.text() == ".50" "2..");
  int32_t out[3];
  log.actions(1, out);
  CHECK((out[0] == 2 && out[1] == -1 && out[2] == -1));
  EpisodeReplay back(3);
  back.set_text(log.text(), "ckpt");
  back.actions(0, out);
  CHECK((out[0] == -1 && out[1] == 5 && out[2] == 0));
  CHECK_THROWS_WITH(back.set_text(".5", "ckpt"), Catch::Contains("ckpt: the episode's action log is not whole steps"));
  CHECK_THROWS_WITH(back.set_text("..6", "ckpt"), Catch::Contains("unknown action '6'"));  // kActions
}
