// The defaults of PPO alone (no teacher drives or is imitated), per map: what the measured runs chose
// (SPEC 7: the defaults of fastsim-train are what the search finds for PPO alone; docs/tuning.md, issue 40).
// fastsim-train and fastsim-bench's train rows apply them to every setting the user did not give.
#pragma once
#include <functional>
#include <optional>
#include <string>

#include "rl/ppo/train_config.hpp"

namespace fastsim::rl {

struct PpoAloneDefaults {
  // A first policy that leaves full speed (go) in 30 % of its decisions, actions that persist (a stop
  // lasts 10 s on average), and as policy.bin the best greedy checkpoint on 2 training episodes per rate,
  // since PPO's greedy policies swing from checkpoint to checkpoint.
  double init_full_speed_prob = 0.7;
  double persist = 0.9;
  int select_episodes = 2;
  int iterations = 800;          // 1.92 M env-steps with the default batch (2400 per iteration)
  std::optional<double> eta_a;   // none: SPEC 5's 1/300 per second
  int epochs = 3, minibatches = 4;
};

// The map's defaults; `virtual_signals`: the policy sets CVTSC's signals instead of driving AVs.
PpoAloneDefaults ppo_alone_defaults(const std::string& map, bool virtual_signals);

// One line per map for --help: its iterations, and what else differs from the general defaults.
std::string ppo_alone_defaults_help();

// Sets every PPO-alone default of c's map that `given` (an option name such as "--persist") says the
// user did not set. A run with a teacher (c.teacher.total() > 0) stays as the imitation recipes were
// measured: nothing changes.
void apply_ppo_alone_defaults(TrainConfig& c, const std::function<bool(const std::string&)>& given);

}  // namespace fastsim::rl
