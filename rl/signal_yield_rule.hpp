// A hand-written CVTSC controller, no learning: the yield rule (rl/av_yield_rule.hpp) as virtual
// signals. A movement shows stop to its AVs while a vehicle waits to cross or join it (a minor-road
// vehicle at its stop line, or a left turn waiting inside the junction for the oncoming stream), for at
// most `max_hold_s`; then it shows go for as long before it may stop again, so that every stream keeps
// moving. Needs EnvConfig::virtual_signals (the env's slots are the movements); the room it leaves is
// what a CVTSC policy can learn from, and it is that policy's teacher.
#pragma once
#include <cstdint>
#include <vector>

#include "rl/av_rule.hpp"
#include "rl/av_yield_rule.hpp"

namespace fastsim::rl {

class SignalYieldRule : public AvRule {
 public:
  // Throws InputError naming the option if a parameter is out of range.
  explicit SignalYieldRule(const AvYieldParams& p);
  void reset() override;
  void act(const Env& env, int32_t* actions) override;

 private:
  AvYieldParams p_;
  std::vector<double> stopped_s_, going_s_;  // per movement: how long it has shown stop, and go since
};

}  // namespace fastsim::rl
