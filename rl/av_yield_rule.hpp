// A hand-written AV controller for priority junctions, no learning: how much room the AVs' courtesy
// leaves at an intersection. An activated AV on a priority approach stops before the junction while it
// sees a vehicle waiting to cross or join its stream (a minor-road vehicle at its stop line, or a left
// turn waiting inside the junction for the oncoming stream), so that the gap behind the AV lets it go.
// Each AV decides on what it observes (the waiting vehicle within its observation range), as a policy
// must, and yields for at most `max_hold_s` per approach so that the main road keeps moving.
#pragma once
#include <cstdint>
#include <vector>

#include "rl/av_rule.hpp"
#include "rl/env.hpp"

namespace fastsim::rl {

// Whether vehicle j has stood at least `waiting_s` (and still stands) at the stop line of a link that
// must yield to the links out of `lane`, or inside the junction before such a link.
bool waits_to_cross(const World& w, int j, int lane, double waiting_s);

struct AvYieldParams {
  double within_m = 60.0;   // only AVs at most this far from their stop line yield
  double max_hold_s = 10.0; // an AV yields at most this long, then drives on without yielding again
  double waiting_s = 1.0;   // a vehicle counts as waiting after standing this long
};

class AvYieldRule : public AvRule {
 public:
  // Throws InputError naming the option if a parameter is out of range.
  AvYieldRule(const Map& map, const AvYieldParams& p);
  void reset() override;
  void act(const Env& env, int32_t* actions) override;

  static constexpr double kStopLineReach_m = 10.0;  // a waiting vehicle this close to its link waits for it
  static constexpr double kStopMargin_m = 2.0;      // an AV yields only if it can stop this short of its line

 private:
  const Map& map_;
  AvYieldParams p_;
  // Per world slot: the trip the state belongs to (slots are recycled), seconds yielded, done yielding.
  std::vector<int> trip_;
  std::vector<double> held_s_;
  std::vector<uint8_t> done_;
};

}  // namespace fastsim::rl
