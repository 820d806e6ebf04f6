// Replay tags of a controlled environment.
#include "rl/replay_tags.hpp"

namespace fastsim::rl {

namespace {

// Tag order in the legend: the speed caps from stop to full speed, then the lane requests; the action
// indices put the lane requests first.
uint8_t action_tag(int action) {
  if (action >= kFirstSpeedAction) return static_cast<uint8_t>(kReplayTagFirstAction + action - kFirstSpeedAction);
  return static_cast<uint8_t>(kReplayTagFirstAction + 4 + (action == kActionLeft ? 0 : 1));
}

}  // namespace

std::vector<ReplayLegendEntry> replay_action_legend() {
  std::vector<ReplayLegendEntry> legend = replay_kind_legend();
  legend[kReplayTagAv].name = "AV, not activated";
  legend.push_back({"activated AV", "#12b5cb"});
  // Stop stands out (red): it is the hold that meters a bottleneck.
  legend.push_back({"activated AV: speed cap 0", "#d93025"});
  legend.push_back({"activated AV: cap 0.33", "#fa7b17"});
  legend.push_back({"activated AV: cap 0.66", "#f9ce1d"});
  legend.push_back({"activated AV: cap 1", "#1e8e3e"});
  legend.push_back({"activated AV: change left", "#a142f4"});
  legend.push_back({"activated AV: change right", "#f538a0"});
  return legend;
}

void ReplayTagger::record(const Env& env, const int32_t* actions, ReplayRecorder& recorder) {
  const World& w = env.world();
  if (w.time_s < last_time_s_ || last_action_.size() != w.trips.spec.size())
    last_action_.assign(w.trips.spec.size(), -1);  // a new episode
  last_time_s_ = w.time_s;
  tags_.resize(w.capacity);
  for (int i = 0; i < w.capacity; ++i)
    tags_[i] = w.alive[i] && w.type_of(i).is_av() ? kReplayTagAv : kReplayTagHuman;
  // With virtual signals the slots are movements, not AVs: no AV is activated.
  if (!env.config().virtual_signals)
    for (int s = 0; s < env.N(); ++s) {
      const int i = env.slot_vehicle(s);
      if (i < 0) continue;
      int8_t& last = last_action_[w.trip[i]];
      if (actions && actions[s] >= 0 && actions[s] < kActions) last = static_cast<int8_t>(actions[s]);
      tags_[i] = last < 0 ? kReplayTagActivated : action_tag(last);
    }
  recorder.record(w, tags_.data());
}

}  // namespace fastsim::rl
