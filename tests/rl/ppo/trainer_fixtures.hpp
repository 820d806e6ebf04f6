// Shared by the trainer's tests: a tiny run configuration, the collapse guard's and the student
// selection's, and scratch directories.
#pragma once
#include <filesystem>
#include <fstream>
#include <string>

#include "rl/ppo/train_config.hpp"
#include "tests/test_helpers.hpp"

namespace fastsim::test {

inline rl::TrainConfig tiny() {
  rl::TrainConfig c;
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

inline std::string fresh_dir(const std::string& name) {
  const std::string d = scratch_path(name);
  std::filesystem::remove_all(d);
  return d;
}

inline int count_lines(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}


// Two-minute episodes: long enough for vehicles to cross the map (so that throughput means
// something), short enough for a test.
inline rl::TrainConfig guard_config(double full_speed_prob, double av_share) {
  rl::TrainConfig c = tiny();
  c.iterations = 4;
  c.steps = 60;
  c.env.episodes.duration_s = 120.0;
  c.env.av_share = av_share;
  c.init_full_speed_prob = full_speed_prob;
  c.collapse.margin_pct = 5.0;
  c.collapse.patience = 1;
  return c;
}

// DAgger of the hold rule on edge 3, the students evaluated on one training episode per rate.
inline void select_hold_students(rl::TrainConfig& c, int relabel_iterations) {
  c.teacher.rule.name = "av-hold";
  c.teacher.iterations = 2;
  c.teacher.relabel_iterations = relabel_iterations;
  c.teacher.select_episodes = 1;
  c.teacher.rule.hold.hold_edge = "3";
  c.teacher.rule.hold.density_edge = "3";
}

}  // namespace fastsim::test
