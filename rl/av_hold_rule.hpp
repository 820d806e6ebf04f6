// A hand-written AV controller, no learning: how much room the AVs' own actions leave at a bottleneck.
// The activated AVs on one edge stop (speed action 0) while the road downstream is dense, and drive at
// full speed otherwise; density = the share of a downstream edge's lanes covered by vehicles at 7.5 m
// each, with hysteresis (on above `on`, off below `off`). With the AVs upstream of the lane drop's first
// merge holding while the 2-lane section fills, it is a crude inflow meter made of AVs.
#pragma once
#include <cstdint>
#include <string>

#include "rl/env.hpp"

namespace fastsim::rl {

struct AvHoldParams {
  std::string hold_edge = "3";     // the AVs that hold: activated AVs on this edge
  std::string density_edge = "4";  // the edge whose density switches the rule
  double on = 0.2, off = 0.14;     // density share thresholds, off <= on
};

class AvHoldRule {
 public:
  // Throws InputError naming the option if an edge is unknown or the thresholds are not 0 <= off <= on <= 1.
  AvHoldRule(const Map& map, const AvHoldParams& p);
  void reset() { holding_ = false; }
  // Writes actions[N] for the env's activated AVs (-1 for empty slots).
  void act(const Env& env, int32_t* actions);
  bool holding() const { return holding_; }

 private:
  const Map& map_;
  AvHoldParams p_;
  int hold_edge_ = -1, density_edge_ = -1;
  double density_length_m_ = 0.0;  // summed over the density edge's lanes
  bool holding_ = false;
};

}  // namespace fastsim::rl
