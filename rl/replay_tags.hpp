// The RL side of the replay (sim/io/replay_recorder.hpp): tags that tell humans, AVs the policy does
// not control, and activated AVs apart, the latter by the action they act on (a speed cap of 0, 0.33,
// 0.66 or 1 x the reference speed, or a lane-change request), with the legend that names them.
#pragma once
#include <cstdint>
#include <vector>

#include "rl/env.hpp"
#include "sim/io/replay_recorder.hpp"

namespace fastsim::rl {

// kind tags first (sim's), then one per activated-AV state
constexpr uint8_t kReplayTagActivated = 2;      // activated, no action taken yet
constexpr uint8_t kReplayTagFirstAction = 3;    // speed caps 0, 0.33, 0.66, 1, then change left, right
std::vector<ReplayLegendEntry> replay_action_legend();

// Records an env's frames with those tags. An activated AV shows the action it chose at this decision,
// or, when it kept its previous command (action -1), the last one it chose.
class ReplayTagger {
 public:
  // actions: the env's N slot actions about to be applied (nullptr: none, e.g. after the last step).
  void record(const Env& env, const int32_t* actions, ReplayRecorder& recorder);

 private:
  std::vector<int8_t> last_action_;  // per trip of the episode, -1 none
  std::vector<uint8_t> tags_;        // per world slot
  double last_time_s_ = -1.0;
};

}  // namespace fastsim::rl
