// PPO training with a teacher: imitation, DAgger, the student selection; run.json's teacher and model fields.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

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

TEST_CASE("a teacher drives, then labels the student's states, then PPO runs; run.json and resume keep it",
          "[scenario][ppo][determinism]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = tiny();
  c.env.episodes.duration_s = 60.0;  // AVs reach the hold edge (3, from x = 410 m) after ~18 s
  c.steps = 30;
  c.iterations = 6;
  c.teacher.rule.name = "av-hold";
  c.teacher.iterations = 2;
  c.teacher.relabel_iterations = 2;
  c.teacher.rule.hold.hold_edge = "3";
  c.teacher.rule.hold.density_edge = "3";
  c.teacher.rule.hold.on = c.teacher.rule.hold.off = 0.0;  // hold whenever a vehicle is on edge 3: every AV there
  const std::string a = fresh_dir("teacher_straight"), b = fresh_dir("teacher_resumed");
  std::vector<IterationLog> logs;
  Trainer straight(m.map, m.routes, c, a, false);
  straight.run([&](const IterationLog& log) { logs.push_back(log); });
  REQUIRE(logs.size() == 6);
  for (int k = 0; k < 6; ++k) CHECK(logs[k].teacher == (k < 4));
  // While the teacher drives, the AVs take only its two actions, and it does hold.
  for (int k = 0; k < 2; ++k) {
    const auto& s = logs[k].action_share;
    CHECK(s[kFirstSpeedAction] > 0.0);
    CHECK(s[kFirstSpeedAction] + s[kFullSpeedAction] == Approx(1.0));
  }
  // Imitation lowers the cross-entropy of the teacher's labels (policy_loss while teaching).
  CHECK(logs[3].policy_loss < logs[0].policy_loss);
  std::ifstream in(a + "/run.json");
  const TrainConfig back = train_config_from_json(nlohmann::json::parse(in), a + "/run.json");
  CHECK(back.teacher.rule.name == "av-hold");
  CHECK(back.teacher.iterations == 2);
  CHECK(back.teacher.relabel_iterations == 2);
  CHECK(back.teacher.rule.hold.density_edge == "3");
  {
    TrainConfig half = c;
    half.iterations = 2;  // ends inside the teacher's part, at a checkpoint
    Trainer first(m.map, m.routes, half, b, false);
    first.run(nullptr);
  }
  Trainer resumed(m.map, m.routes, c, b, true);
  resumed.run(nullptr);
  CHECK(std::memcmp(resumed.params().data(), straight.params().data(), straight.params().size() * sizeof(float)) == 0);
}

TEST_CASE("a collapse after a selected imitation keeps the best student, judged greedily, or no policy",
          "[scenario][ppo]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = guard_config(0.001, 0.8);
  c.iterations = 6;
  select_hold_students(c, 2);
  SECTION("a teacher that never holds: its student drives; a PPO step to a uniform policy blocks the road") {
    c.teacher.rule.hold.on = c.teacher.rule.hold.off = 1.0;  // no density reaches 1: nobody stops
    c.init_full_speed_prob = TrainConfig{}.init_full_speed_prob;  // and the first policy drives
    const std::string dir = fresh_dir("collapse_student");
    c.iterations = 4;  // the imitation only, its student chosen at its end
    {
      Trainer t(m.map, m.routes, c, dir, false);
      REQUIRE(t.run(nullptr) == RunOutcome::Done);
    }
    // PPO then drives the policy to uniform (a third of the AVs stop): a huge entropy bonus, big steps, no KL stop.
    c.iterations = 8;
    c.ppo.entropy_coef = 100.0;
    c.adam.lr = 0.05;
    c.target_kl = 0.0;
    Trainer t(m.map, m.routes, c, dir, true);
    REQUIRE(t.run(nullptr) == RunOutcome::Collapsed);
    REQUIRE(t.best_student_iteration() == 4);
    CHECK(t.best_student_gain_pts() > -5.0);
    CHECK_THAT(t.collapse_message(), Catch::Contains("best student (iteration 4"));
    const nn::Checkpoint student = nn::load_checkpoint(dir + "/student-best.bin");
    const nn::Checkpoint policy = nn::load_checkpoint(dir + "/policy.bin");
    REQUIRE(student.params.size() == policy.params.size());
    CHECK(std::memcmp(student.params.data(), policy.params.data(), policy.params.size() * sizeof(float)) == 0);
  }
  SECTION("a teacher that blocks the road: its student is below the margin, so no policy") {
    c.teacher.rule.hold.on = c.teacher.rule.hold.off = 0.0;  // every AV on edge 3 stops
    const std::string dir = fresh_dir("collapse_no_student");
    Trainer t(m.map, m.routes, c, dir, false);
    REQUIRE(t.run(nullptr) == RunOutcome::Collapsed);
    CHECK(t.best_student_gain_pts() < -5.0);
    CHECK_THAT(t.collapse_message(), Catch::Contains("no policy was written"));
    CHECK_FALSE(std::filesystem::exists(dir + "/policy.bin"));
  }
}

TEST_CASE("student selection: the imitation ends with the best relabelled student; resume keeps the choice",
          "[scenario][ppo][determinism]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = tiny();
  c.env.episodes.duration_s = 60.0;
  c.steps = 30;
  c.iterations = 6;
  select_hold_students(c, 4);
  const std::string a = fresh_dir("select_straight"), b = fresh_dir("select_resumed");
  Trainer straight(m.map, m.routes, c, a, false);
  straight.run(nullptr);
  // Evaluated at the relabelling's checkpoints (every 2 iterations) and at its end: iterations 4 and 6.
  std::ifstream csv(a + "/student_selection.csv");
  std::vector<std::string> lines;
  for (std::string l; std::getline(csv, l);) lines.push_back(l);
  REQUIRE(lines.size() == 3);
  CHECK(lines[0] == "iteration,gain_pts_1500,gain_pts_2000,gain_pts_2500,gain_pts_3000,mean_gain_pts,best");
  CHECK(lines[1].rfind("4,", 0) == 0);
  CHECK(lines[2].rfind("6,", 0) == 0);
  const int best = straight.best_student_iteration();
  CHECK((best == 4 || best == 6));
  const nn::Checkpoint chosen = nn::load_checkpoint(a + "/student-best.bin");
  const nn::Checkpoint policy = nn::load_checkpoint(a + "/policy.bin");
  REQUIRE(chosen.params.size() == policy.params.size());
  CHECK(std::memcmp(chosen.params.data(), policy.params.data(), policy.params.size() * sizeof(float)) == 0);
  {
    TrainConfig half = c;
    half.iterations = 4;  // stops after the first selection
    Trainer first(m.map, m.routes, half, b, false);
    first.run(nullptr);
  }
  Trainer resumed(m.map, m.routes, c, b, true);
  resumed.run(nullptr);
  CHECK(resumed.best_student_iteration() == best);
  CHECK(std::memcmp(resumed.params().data(), straight.params().data(), straight.params().size() * sizeof(float)) == 0);
  c.teacher.relabel_iterations = 0;
  c.iterations = c.teacher.iterations;  // nothing but the teacher's own iterations: nothing to choose from
  CHECK_THROWS_WITH(validated(c), Catch::Contains("--teacher-select-episodes needs policies to choose from"));
}

TEST_CASE("selection through PPO: policy.bin is the best checkpoint judged greedily, with or without a teacher",
          "[scenario][ppo]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = tiny();
  c.env.episodes.duration_s = 60.0;
  c.steps = 30;
  c.iterations = 6;
  c.teacher.select_episodes = 1;  // PPO alone: its checkpoints at iterations 2, 4 and 6 compete
  const std::string a = fresh_dir("select_ppo");
  Trainer t(m.map, m.routes, c, a, false);
  REQUIRE(t.run(nullptr) == RunOutcome::Done);
  CHECK(count_lines(a + "/student_selection.csv") == 4);
  const int best = t.best_student_iteration();
  CHECK((best == 2 || best == 4 || best == 6));
  const nn::Checkpoint chosen = nn::load_checkpoint(a + "/student-best.bin");
  const nn::Checkpoint policy = nn::load_checkpoint(a + "/policy.bin");
  REQUIRE(chosen.params.size() == policy.params.size());
  CHECK(std::memcmp(chosen.params.data(), policy.params.data(), policy.params.size() * sizeof(float)) == 0);
  // After an imitation, PPO's checkpoints compete with the students: rows for the relabelling (4) and
  // for PPO (6, 8).
  TrainConfig d = c;
  d.iterations = 8;
  select_hold_students(d, 2);
  const std::string b = fresh_dir("select_after_dagger");
  Trainer u(m.map, m.routes, d, b, false);
  REQUIRE(u.run(nullptr) == RunOutcome::Done);
  CHECK(count_lines(b + "/student_selection.csv") == 4);
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

TEST_CASE("student selection by T_wait: each row is the cut of no control's T_wait, in %, on the selection episodes",
          "[scenario][ppo]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = tiny();
  c.env.episodes.duration_s = 60.0;
  c.steps = 30;
  c.iterations = 4;
  select_hold_students(c, 2);
  c.teacher.select_by = "t_wait";
  const std::string dir = fresh_dir("select_t_wait");
  Trainer t(m.map, m.routes, c, dir, false);
  t.run(nullptr);
  std::ifstream csv(dir + "/student_selection.csv");
  std::vector<std::string> lines;
  for (std::string l; std::getline(csv, l);) lines.push_back(l);
  REQUIRE(lines.size() == 2);  // the relabelling's end, iteration 4
  CHECK(lines[0] ==
        "iteration,t_wait_cut_pct_1500,t_wait_cut_pct_2000,t_wait_cut_pct_2500,t_wait_cut_pct_3000,mean_t_wait_cut_pct,best");
  // The chosen student and no control, evaluated here on the same training episodes.
  REQUIRE(t.best_student_iteration() == 4);
  const nn::Checkpoint student = nn::load_checkpoint(dir + "/student-best.bin");
  EnvConfig env = c.env;
  env.episodes.seed = c.seed;
  std::istringstream row(lines[1]);
  std::string cell;
  std::getline(row, cell, ',');  // the iteration
  double mean = 0.0;
  for (double rate : m.map.scenario.demand_levels_vph) {
    const double nc = evaluate(m.map, m.routes, env, rate, 1, PolicyRef{}, {}, nullptr, EpisodeSplit::Train).metrics.t_wait_s;
    const double tw = evaluate(m.map, m.routes, env, rate, 1, PolicyRef{&t.model(), student.params.data()}, {}, nullptr,
                               EpisodeSplit::Train).metrics.t_wait_s;
    const double cut = 100.0 * (nc - tw) / std::max(nc, 1.0);
    REQUIRE(std::getline(row, cell, ','));
    CHECK(std::stod(cell) == Approx(cut).margin(1e-3));
    mean += cut / 4.0;
  }
  REQUIRE(std::getline(row, cell, ','));
  CHECK(std::stod(cell) == Approx(mean).margin(1e-3));
  CHECK(t.best_student_gain_pts() == Approx(mean).margin(1e-3));
  c.teacher.select_by = "delay";
  CHECK_THROWS_WITH(validated(c), Catch::Contains("--teacher-select-by must be throughput or t_wait"));
  // run.json keeps the measure; a run written before it selected by throughput.
  c.teacher.select_by = "t_wait";
  nlohmann::json j = to_json(c);
  CHECK(train_config_from_json(j, "run.json").teacher.select_by == "t_wait");
  j["teacher"].erase("select_by");
  CHECK(train_config_from_json(j, "run.json").teacher.select_by == "throughput");
}

TEST_CASE("teacher options are checked: a rule without iterations, iterations without a rule, an unknown edge",
          "[unit][ppo]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  TrainConfig c = tiny();
  c.teacher.iterations = 2;
  CHECK_THROWS_WITH(validated(c), Catch::Contains("need --teacher"));
  c.teacher.rule.name = "av-stop";
  CHECK_THROWS_WITH(validated(c), Catch::Contains("--teacher must be none, av-hold, av-yield, av-merge, av-stagger or signal-yield"));
  // The virtual-signal rule teaches CVTSC only, the AV rules everything else.
  c.teacher.rule.name = "signal-yield";
  CHECK_THROWS_WITH(validated(c), Catch::Contains("it teaches --controller cvtsc"));
  c.env.virtual_signals = true;
  c.teacher.rule.name = "av-yield";
  CHECK_THROWS_WITH(validated(c), Catch::Contains("--controller cvtsc learns from signal-yield"));
  c.env.virtual_signals = false;
  c.teacher.rule.name = "av-hold";
  c.teacher.iterations = 0;  // the rule only labels, for diagnostics.csv
  CHECK_NOTHROW(validated(c));
  c.teacher.iterations = 1;
  c.teacher.rule.hold.hold_edge = "nowhere";
  CHECK_THROWS_WITH(Trainer(m.map, m.routes, c, fresh_dir("teacher_bad_edge"), false), Catch::Contains("--hold-edge"));
  CHECK_FALSE(std::filesystem::exists(test::scratch_path("teacher_bad_edge") + "/run.json"));
  c.teacher.rule.name = "av-yield";
  c.teacher.rule.yield.max_hold_s = 0.0;
  CHECK_THROWS_WITH(Trainer(m.map, m.routes, c, fresh_dir("teacher_bad_yield"), false),
                    Catch::Contains("--yield-max-hold"));
}

TEST_CASE("evaluation counts the AVs' actions per edge: they add up, and the hold rule holds on its edge only",
          "[scenario][ppo]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  EnvConfig env;
  env.av_share = 0.2;
  env.episodes.duration_s = 600.0;
  AvRuleSpec hold;  // edge 3 holds while edge 4 is dense
  hold.name = "av-hold";
  const Evaluation ev = evaluate(m.map, m.routes, env, 3000.0, 2, PolicyRef{}, MeterRef{}, &hold);
  std::array<long long, kActions> sum{};
  for (const auto& [edge, c] : ev.action_counts_by_edge)
    for (int a = 0; a < kActions; ++a) sum[a] += c[a];
  CHECK(sum == ev.action_counts);
  REQUIRE(ev.action_counts_by_edge.count("3") == 1);
  CHECK(ev.action_counts_by_edge.at("3")[kFirstSpeedAction] > 0);
  for (const auto& [edge, c] : ev.action_counts_by_edge)
    if (edge != "3") CHECK(c[kFirstSpeedAction] == 0);
}

TEST_CASE("run.json keeps the critic's heads; a run written before them has the actor's", "[unit][ppo]") {
  TrainConfig c;
  c.model.critic_heads = 1;
  nlohmann::json j = to_json(c);
  CHECK(train_config_from_json(j, "run.json").model.critic_heads == 1);
  j["model"].erase("critic_heads");
  const TrainConfig old = train_config_from_json(j, "run.json");
  CHECK(old.model.critic_heads == 0);
  CHECK(old.model.critic_head_count() == old.model.heads);
  j["model"]["critic_heads"] = 2.5;
  CHECK_THROWS_WITH(train_config_from_json(j, "run.json"), Catch::Contains("critic_heads"));
}

TEST_CASE("run.json keeps the speed actions' reference; a run written before it has the lane's limit", "[unit][ppo]") {
  TrainConfig c;
  REQUIRE(c.env.speed_reference == SpeedReference::Driver);  // the default of new runs
  nlohmann::json j = to_json(c);
  CHECK(j["env"]["speed_actions"] == "driver");
  CHECK(train_config_from_json(j, "run.json").env.speed_reference == SpeedReference::Driver);
  j["env"].erase("speed_actions");
  CHECK(train_config_from_json(j, "run.json").env.speed_reference == SpeedReference::Limit);
  j["env"]["speed_actions"] = "fast";
  CHECK_THROWS_WITH(train_config_from_json(j, "run.json"), Catch::Contains("speed_actions"));
}

TEST_CASE("run.json keeps the yield teacher's parameters; a run written before them has the defaults", "[unit][ppo]") {
  TrainConfig c;
  c.teacher.rule.name = "av-yield";
  c.teacher.iterations = 3;
  c.teacher.rule.yield = {45.0, 12.0, 2.0};
  c.teacher.rule.hold.follow = true;
  nlohmann::json j = to_json(c);
  const TrainConfig back = train_config_from_json(j, "run.json");
  CHECK(back.teacher.rule.name == "av-yield");
  CHECK(back.teacher.rule.yield.within_m == 45.0);
  CHECK(back.teacher.rule.yield.max_hold_s == 12.0);
  CHECK(back.teacher.rule.yield.waiting_s == 2.0);
  CHECK(back.teacher.rule.hold.follow);
  for (const char* key : {"yield_within_m", "yield_max_hold_s", "yield_waiting_s", "hold_follow"})
    j["teacher"].erase(key);
  const TrainConfig old = train_config_from_json(j, "run.json");
  CHECK(old.teacher.rule.yield.within_m == AvYieldParams{}.within_m);
  CHECK(old.teacher.rule.yield.max_hold_s == AvYieldParams{}.max_hold_s);
  CHECK_FALSE(old.teacher.rule.hold.follow);
}
